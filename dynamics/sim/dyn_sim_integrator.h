/* The integrator behind the event-driven simulation (GSL's gsl_odeiv2_step_type is the
 * model): a system of n states with root functions, and one table of functions per
 * integrator. The driver (dyn_sim.c) calls only these; each integrator is one file. */
#ifndef DYN_SIM_INTEGRATOR_H
#define DYN_SIM_INTEGRATOR_H

#include <stddef.h>

/* x' = rhs(t, x) with root functions g(t, x); jac fills the n x n Jacobian (row-major)
 * for integrators that need one. */
typedef struct {
    int n, n_roots;
    void *ctx; /* passed to the three functions */
    void (*rhs)(void *ctx, double t, const double *x, double *f);
    void (*jac)(void *ctx, double t, const double *x, double *J);
    void (*roots)(void *ctx, double t, const double *x, double *g);
} dyn_sim_system;

/* What one step ended on. */
enum { DYN_STEP_TAKEN, DYN_STEP_ROOT, DYN_STEP_STOP };

struct dyn_sim_integrator {
    const char *name; /* as in the config (`sim.integrator`) */
    /* Sets up the integrator on sys from x0 at t0, stopping at t_stop. Returns its memory,
     * or NULL with a message. Everything it needs is allocated here. */
    void *(*alloc)(const dyn_sim_system *sys, double t0, const double *x0, double t_stop,
                   double rtol, double atol, char *err, size_t errlen);
    /* Restarts from (t, x) after an event: the field may have jumped. Returns 0 or -1. */
    int (*reinit)(void *mem, double t, const double *x, char *err, size_t errlen);
    /* Moves the stop time (a breakpoint no step may pass). Returns 0 or -1. */
    int (*set_stop)(void *mem, double t_stop, char *err, size_t errlen);
    /* One step towards t_end: the new time and state, and on DYN_STEP_ROOT the root
     * functions found (+1 rising, -1 falling, 0). Returns DYN_STEP_* or the integrator's
     * negative flag. */
    int (*step)(void *mem, double t_end, double *t, double *x, int *found);
    /* Dense output within the last step. Returns 0 or -1. */
    int (*dense)(void *mem, double t, double *x);
    /* The integrator's own text of its last error ("" if none): SUNDIALS' error handler
     * writes it here instead of stderr. */
    const char *(*message)(void *mem);
    /* Counters since alloc, over all re-initialisations: steps taken, steps rejected by the
     * error test, RHS and Jacobian evaluations. */
    void (*counters)(void *mem, long *steps, long *rejected, long *rhs_evals, long *jac_evals);
    void (*free)(void *mem);
};

#endif
