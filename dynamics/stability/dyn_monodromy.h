/* The monodromy matrix of a closed loop over one period (SPEC 9.3): the derivative of the
 * state at T with respect to the state at 0, along the event-driven simulation of the
 * exact model. By CVODES forward sensitivities (or the variational equations beside the
 * state in ARKODE's explicit pair) with the saltation matrix at every event where the
 * field jumps, and, as a cross-check, by central finite differences of dyn_simulate. */
#ifndef DYN_MONODROMY_H
#define DYN_MONODROMY_H

#include <stddef.h>

#include "dyn_sim.h"

/* Saltation matrix of an event g(x) = 0 where the field jumps from f_minus to f_plus
 * (n states, S n x n row-major): S = I + (f+ - f-) grad_g^T / (grad_g . f-). */
void dyn_saltation(int n, const double *f_minus, const double *f_plus, const double *grad_g,
                   double *S);

typedef struct {
    int saltation; /* 1: apply the saltation matrices (0 leaves them out, to show they matter) */
    double rtol, atol;
    double sens_tol;     /* the sensitivities' tolerances over the state's (rtol and atol; 0: 1) */
    int ctrl_root_jumps; /* 1: the field jumps where the controller's root crosses zero */
    int section;     /* 1: end on the section q1 = q2 (the first rising gait crossing after T / 2,
                      * at the latest 1.5 T) instead of at T; stats->t_end says when */
    int explicit_rk; /* 1: state and sensitivities by ARKODE's explicit Runge-Kutta pair of
                      * the simulator (dyn_sim_erk.c), 0: CVODES BDF */
    double node_dt, node_t0; /* > 0: the explicit steps land on t = node_t0 + j node_dt, where
                              * the field is kinked (the collocation torque's mesh nodes) */
} dyn_monodromy_options;

/* Defaults: saltation on, rtol 1e-10, atol 1e-12 (the sensitivities too), end at T,
 * CVODES. */
dyn_monodromy_options dyn_monodromy_options_default(void);

/* Monodromy M (n x n, n = 4 + s->n_ctrl, row-major) of setup s over [0, T] from x0 (n
 * states: plant then controller), by CVODES forward sensitivities or the explicit pair
 * (o->explicit_rk). The ends of the
 * disturbance window are restarts (a field that jumps in time); on_ctrl_root is never
 * called (the loop must not change at its events); x_end receives the
 * state at the end (may be NULL) and stats the counters and each leg's stuck time (a leg may stick:
 * the saltation into the Filippov field, none out of it). Returns 0 (stats->status says
 * whether the simulation ran through), or -1 with a message when the solver cannot be set
 * up. */
int dyn_monodromy(const dyn_sim_setup *s, const double *x0, double T,
                  const dyn_monodromy_options *o, double *M, double *x_end, dyn_sim_stats *stats,
                  char *err, size_t errlen);

/* The same by central differences of dyn_simulate with relative step h (column k from
 * x0 +- h (1 + |x0_k|) e_k). Returns 0, or -1 with a message. */
int dyn_monodromy_fd(const dyn_sim_setup *s, const double *x0, double T, double h, double *M,
                     char *err, size_t errlen);

/* Eigenvalues (re, im) of an n x n row-major matrix by LAPACK dgeev. Returns 0 or -1. */
int dyn_eigenvalues(int n, const double *A, double *re, double *im);

#endif
