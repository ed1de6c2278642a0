/* The optimal gait as the entrainment controller's reference (SPEC 5.2): the state and the
 * feed-forward torque the controller plays back by phase, built once from a solved gait.
 *
 * Over each step the reference is the cubic spline (C2) through the collocation solution
 * at its nodes and interval midpoints, the states clamped to the collocation derivative at
 * the step's ends, the torques with not-a-knot ends; the second step is the first with the
 * legs swapped, as in the collocation (the torque jumps where the steps meet, psi a multiple
 * of pi). The collocation interpolant itself is only C1 in the state and C0 in the torque at
 * its nodes: every node is a kink of the closed loop's field, which an explicit integrator
 * pays for in rejected steps. */
#ifndef DSG_REFERENCE_H
#define DSG_REFERENCE_H

#include <stddef.h>

#include "ocp_solve.h"

enum { DSG_REF_CHANNELS = 6 }; /* q1, q2, q1', q2', u1, u2 */

typedef struct {
    const ocp_result *gait; /* the solved gait; must outlive the reference */
    int n;                  /* spline intervals over one step (twice the mesh intervals) */
    /* Per interval and channel: y = c0 + w (c1 + w (c2 + w c3)), w in [0, 1] across it. */
    double (*coef)[DSG_REF_CHANNELS][4];
} dsg_reference;

/* The reference of the solved gait res. Returns 0, or -1 with a message. */
int dsg_reference_init(dsg_reference *ref, const ocp_result *res, char *err, size_t errlen);

/* Releases what dsg_reference_init allocated (a zeroed reference is empty). */
void dsg_reference_free(dsg_reference *ref);

/* The gait at phase psi (rad, any real; period 2 pi, psi = 0 at the gait's start): state
 * (q1, q2, q1', q2'), feed-forward torque (N m) and, unless a is NULL, the accelerations
 * (q1'', q2'', the velocity splines' slope). A dyn_ref_fn with ctx the reference. */
void dsg_reference_at(void *ctx, double psi, double x[4], double u[2], double a[2]);

/* The same on half cycle k (psi in [k pi, (k + 1) pi], continued beyond): a dyn_ref_half_fn. */
void dsg_reference_half_at(void *ctx, double psi, long k, double x[4], double u[2], double a[2]);

/* The same from the collocation method's own interpolant (ocp_sample), for comparison. */
void dsg_reference_collocation_at(void *ctx, double psi, double x[4], double u[2], double a[2]);

#endif
