/* Natural frequencies of SPEC 3: linear, and quasi-linear by the describing function of
 * the contact torque. */
#ifndef DYN_FREQ_H
#define DYN_FREQ_H

#include "dyn_contact.h"
#include "dyn_model.h"

/* Both modes of (K + G - N I) z = w^2 J z, ascending in w. */
typedef struct {
    double omega[2]; /* rad/s; NaN where w^2 <= 0 */
    double z[2][2];  /* z[k] is the shape of mode k, z[k][0] >= 0, max |z| = 1 */
    int gait;        /* index of the gait (anti-phase, z1 z2 < 0) mode */
} dyn_modes;

/* Solves the generalised symmetric eigenproblem with LAPACK dsygv for a contact gain
 * N (N m/rad) on each leg; N = 0 gives omega_lin. Returns 0, or -1 with a message. */
int dyn_modes_solve(const dyn_model *m, double N, dyn_modes *out, char *err, size_t errlen);

/* Describing function N_df of the exact contact torque (N m/rad) for q = alpha sin(th),
 * q' ~ cos(th): piecewise Gauss-Legendre between the kinks of the integrand. */
double dyn_describing_function(const dyn_contact *c);

/* Gauss-Legendre nodes and weights on [-1, 1] by Golub-Welsch (LAPACK dstev).
 * n <= 64. Returns 0, or -1 on failure. */
int dyn_gauss_legendre(int n, double *x, double *w);

#endif
