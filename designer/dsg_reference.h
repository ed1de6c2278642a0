/* The optimal gait as the entrainment controller's reference (SPEC 5.2): the state and the
 * feed-forward torque the controller plays back by phase, built once from a solved gait. */
#ifndef DSG_REFERENCE_H
#define DSG_REFERENCE_H

#include <stddef.h>

#include "ocp_solve.h"

typedef struct {
    const ocp_result *gait; /* the solved gait; must outlive the reference */
} dsg_reference;

/* The reference of the solved gait res. Returns 0, or -1 with a message. */
int dsg_reference_init(dsg_reference *ref, const ocp_result *res, char *err, size_t errlen);

/* Releases what dsg_reference_init allocated (a zeroed reference is empty). */
void dsg_reference_free(dsg_reference *ref);

/* The gait at phase psi (rad, any real; period 2 pi, psi = 0 at the gait's start): state
 * (q1, q2, q1', q2') and feed-forward torque (N m). A dyn_ref_fn with ctx the reference. */
void dsg_reference_at(void *ctx, double psi, double x[4], double u[2]);

#endif
