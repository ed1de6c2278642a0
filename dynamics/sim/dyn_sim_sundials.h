/* What the SUNDIALS entries of the integrator table (dyn_sim_bdf.c, dyn_sim_erk.c) share:
 * the context, the state vector and a work vector, SUNDIALS' error text, the counters summed
 * over re-initialisations (each resets the solver's own), the right-hand side and root
 * callbacks, and the one checking helper of the SUNDIALS examples. */
#ifndef DYN_SIM_SUNDIALS_H
#define DYN_SIM_SUNDIALS_H

#include <nvector/nvector_serial.h>
#include <stddef.h>
#include <sundials/sundials_matrix.h>

#include "dyn_sim_integrator.h"

/* The first member of an entry's memory, which is the solver's user data. */
typedef struct {
    dyn_sim_system sys;
    SUNContext sunctx;
    N_Vector y, tmp;
    long steps, fails, rhs, jac; /* counted before the last re-initialisation */
    char message[160];           /* SUNDIALS' text of the last error */
} dyn_sun_common;

/* 0 for a SUNDIALS return code >= 0; else -1 with "what failed with flag" in err. */
int dyn_sun_check(int flag, const char *what, char *err, size_t errlen);

/* SUNDIALS' error handler: the text goes into the dyn_sun_common ud, not to stderr (the
 * caller puts it in the gait's row). */
void dyn_sun_error(int code, const char *module, const char *function, char *msg, void *ud);

/* The system's field and roots as SUNDIALS callbacks (CVODE and ARKODE share the
 * signatures); ud is the entry's memory. */
int dyn_sun_rhs(realtype t, N_Vector y, N_Vector ydot, void *ud);
int dyn_sun_roots(realtype t, N_Vector y, realtype *g, void *ud);

/* The context and y = x0 with sys's size; prepare (may be NULL) adjusts y's operations
 * before tmp is cloned from it. Returns 0, or -1 with a message naming solver. */
int dyn_sun_common_init(dyn_sun_common *c, const dyn_sim_system *sys, const double *x0,
                        int (*prepare)(N_Vector y, char *err, size_t errlen), const char *solver,
                        char *err, size_t errlen);
void dyn_sun_common_free(dyn_sun_common *c);

/* v = x and x = v over the system's n states (every step: inline). */
static inline void dyn_sun_set(const dyn_sun_common *c, N_Vector v, const double *x)
{
    double *d = NV_DATA_S(v);
    for (int i = 0; i < c->sys.n; i++)
        d[i] = x[i];
}

static inline void dyn_sun_get(const dyn_sun_common *c, N_Vector v, double *x)
{
    const double *d = NV_DATA_S(v);
    for (int i = 0; i < c->sys.n; i++)
        x[i] = d[i];
}

/* Gives v (and the vectors later cloned from it) the serial kernels SUNDIALS calls most,
 * compiled with the project: linear sum, scale, weighted RMS norm, each the same arithmetic
 * case by case as nvector_serial.c; with lincomb also the linear combination, as the
 * unfused fallback computes it (the X[i > 0] never being z, as in ARKODE). */
void dyn_sun_serial_ops(N_Vector v, int lincomb);

/* A (dense, n x n) = J (row-major): the Jacobian callbacks' copy into SUNDIALS' matrix. */
void dyn_sun_dense_set(SUNMatrix A, int n, const double *J);

/* Totals: the solver's counters since its last re-initialisation added to those before. */
void dyn_sun_totals(const dyn_sun_common *c, long steps, long fails, long rhs, long jac,
                    long *t_steps, long *t_fails, long *t_rhs, long *t_jac);

#endif
