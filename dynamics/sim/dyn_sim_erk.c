/* ARKODE ERKStep, an explicit Runge-Kutta pair with ARKODE's root finding and dense
 * output: the `erk` entry of the integrator table. Between events the field is smooth and
 * not stiff (the stiffest contact gives about 30 rad/s), so a one-step method restarts at
 * full order after every event, where BDF falls back to order 1. */
#include <arkode/arkode_erkstep.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdio.h>
#include <stdlib.h>

#include "dyn_sim.h"
#include "dyn_sim_integrator.h"
#include "dyn_sim_sundials.h"

/* Chosen by measurement (README): Dormand-Prince 7(4)5; Verner 8(5)6 takes more steps,
 * Fehlberg 13(7)8 fewer but its error estimate lets omega_nl and amp_nl drift by 1e-6. */
static const ARKODE_ERKTableID ERK_TABLE = ARKODE_DORMAND_PRINCE_7_4_5;
/* Cubic Hermite dense output: it locates the roots and the samples to the tolerance and
 * costs no extra RHS evaluation (ARKODE's default degree costs one per step with roots). */
static const int ERK_DENSE_DEGREE = 3;
/* ERKStep's bounds on the growth of the step (its defaults, set here so that a restart can
 * switch between them): 10000-fold after the first step, 25-fold after the others. */
static const double ERK_FIRST_GROWTH = 10000.0, ERK_GROWTH = 25.0;

typedef struct {
    dyn_sun_common c; /* first: the solver's user data */
    void *ark;
    double t_stop;
} erk_mem;

/* The vector operations ERKStep calls on every step, compiled with the project: Debian's
 * SUNDIALS 6.4.1 is built without optimisation, and on a 4- to 6-state system these calls
 * cost more than the field (callgrind, README). Same arithmetic in the same order as
 * N_VLinearCombination_Serial and the other serial kernels, but for the linear sum, which is
 * a x + b y throughout (without the serial kernel's c (x + y) for a = b). */
/* z = sum c_i X_i over n entries, in a local accumulator (it aliases nothing; X[0] may be
 * z, the others never are in ARKODE); inlined with n constant for the common sizes. */
static inline void lin_comb(int n, int nvec, const realtype *c, const N_Vector *X, realtype *zd)
{
    realtype acc[DYN_SIM_NX];
    const realtype *x0 = NV_DATA_S(X[0]);
    for (int j = 0; j < n; j++)
        acc[j] = c[0] * x0[j];
    for (int i = 1; i < nvec; i++) {
        const realtype *xd = NV_DATA_S(X[i]);
        realtype ci = c[i];
        for (int j = 0; j < n; j++)
            acc[j] += ci * xd[j];
    }
    for (int j = 0; j < n; j++)
        zd[j] = acc[j];
}

static int vec_linear_combination(int nvec, realtype *c, N_Vector *X, N_Vector z)
{
    int n = (int)NV_LENGTH_S(z);
    if (n == 4) /* the plant */
        lin_comb(4, nvec, c, X, NV_DATA_S(z));
    else if (n == 6) /* plant and tracker's oscillator */
        lin_comb(6, nvec, c, X, NV_DATA_S(z));
    else
        lin_comb(n, nvec, c, X, NV_DATA_S(z));
    return 0;
}

static void vec_linear_sum(realtype a, N_Vector x, realtype b, N_Vector y, N_Vector z)
{
    const realtype *xd = NV_DATA_S(x), *yd = NV_DATA_S(y);
    realtype *zd = NV_DATA_S(z);
    for (sunindextype j = 0; j < NV_LENGTH_S(z); j++)
        zd[j] = a * xd[j] + b * yd[j];
}

static inline void scale_n(int n, realtype c, const realtype *xd, realtype *zd)
{
    for (int j = 0; j < n; j++)
        zd[j] = c * xd[j];
}

/* Several a step (ARKODE copies the state and its slope): unrolled for the common sizes. */
static void vec_scale(realtype c, N_Vector x, N_Vector z)
{
    int n = (int)NV_LENGTH_S(z);
    if (n == 4)
        scale_n(4, c, NV_DATA_S(x), NV_DATA_S(z));
    else if (n == 6)
        scale_n(6, c, NV_DATA_S(x), NV_DATA_S(z));
    else
        scale_n(n, c, NV_DATA_S(x), NV_DATA_S(z));
}

static void vec_abs(N_Vector x, N_Vector z)
{
    for (sunindextype j = 0; j < NV_LENGTH_S(z); j++)
        NV_DATA_S(z)[j] = fabs(NV_DATA_S(x)[j]);
}

static void vec_inv(N_Vector x, N_Vector z)
{
    for (sunindextype j = 0; j < NV_LENGTH_S(z); j++)
        NV_DATA_S(z)[j] = 1.0 / NV_DATA_S(x)[j];
}

static void vec_add_const(N_Vector x, realtype b, N_Vector z)
{
    for (sunindextype j = 0; j < NV_LENGTH_S(z); j++)
        NV_DATA_S(z)[j] = NV_DATA_S(x)[j] + b;
}

static realtype vec_min(N_Vector x)
{
    realtype m = NV_DATA_S(x)[0];
    for (sunindextype j = 1; j < NV_LENGTH_S(x); j++)
        if (NV_DATA_S(x)[j] < m)
            m = NV_DATA_S(x)[j];
    return m;
}

static void use_compiled_ops(N_Vector v)
{
    dyn_sun_serial_ops(v, 0); /* its weighted RMS norm; the rest is set here */
    v->ops->nvlinearcombination = vec_linear_combination;
    v->ops->nvlinearsum = vec_linear_sum;
    v->ops->nvscale = vec_scale;
    v->ops->nvabs = vec_abs;
    v->ops->nvinv = vec_inv;
    v->ops->nvaddconst = vec_add_const;
    v->ops->nvmin = vec_min;
}

/* Fused vector operations: one pass over the stages instead of one per stage; the vectors
 * ERKStep clones from y inherit them, and the compiled ones. */
static int prepare_vector(N_Vector y, char *err, size_t errlen)
{
    if (dyn_sun_check(N_VEnableFusedOps_Serial(y, SUNTRUE), "N_VEnableFusedOps_Serial", err,
                      errlen))
        return -1;
    use_compiled_ops(y);
    return 0;
}

static void erk_free(void *mem)
{
    erk_mem *e = mem;
    if (!e)
        return;
    ERKStepFree(&e->ark);
    dyn_sun_common_free(&e->c);
    free(e);
}

static void *erk_alloc(const dyn_sim_system *sys, double t0, const double *x0, double t_stop,
                       double rtol, double atol, char *err, size_t errlen)
{
    erk_mem *e = calloc(1, sizeof *e);
    if (!e) {
        snprintf(err, errlen, "cannot allocate the ERKStep solver");
        return NULL;
    }
    e->t_stop = t_stop;
    if (dyn_sun_common_init(&e->c, sys, x0, prepare_vector, "ERKStep", err, errlen)) {
        erk_free(e);
        return NULL;
    }
    e->ark = ERKStepCreate(dyn_sun_rhs, t0, e->c.y, e->c.sunctx);
    if (!e->ark) {
        snprintf(err, errlen, "ERKStepCreate failed");
        erk_free(e);
        return NULL;
    }
    void *a = e->ark;
    if (dyn_sun_check(ERKStepSStolerances(a, rtol, atol), "ERKStepSStolerances", err, errlen) ||
        dyn_sun_check(ERKStepSetUserData(a, e), "ERKStepSetUserData", err, errlen) ||
        dyn_sun_check(ERKStepSetErrHandlerFn(a, dyn_sun_error, e), "ERKStepSetErrHandlerFn", err,
                      errlen) ||
        dyn_sun_check(ERKStepSetTableNum(a, ERK_TABLE), "ERKStepSetTableNum", err, errlen) ||
        dyn_sun_check(ERKStepSetInterpolantDegree(a, ERK_DENSE_DEGREE),
                      "ERKStepSetInterpolantDegree", err, errlen) ||
        dyn_sun_check(ERKStepRootInit(a, sys->n_roots, dyn_sun_roots), "ERKStepRootInit", err,
                      errlen) ||
        dyn_sun_check(ERKStepSetNoInactiveRootWarn(a), "ERKStepSetNoInactiveRootWarn", err,
                      errlen) ||
        dyn_sun_check(ERKStepSetStopTime(a, t_stop), "ERKStepSetStopTime", err, errlen) ||
        dyn_sun_check(ERKStepSetMaxGrowth(a, ERK_GROWTH), "ERKStepSetMaxGrowth", err, errlen) ||
        dyn_sun_check(ERKStepSetMaxFirstGrowth(a, ERK_FIRST_GROWTH), "ERKStepSetMaxFirstGrowth",
                      err, errlen) ||
        dyn_sun_check(ERKStepSetMaxNumSteps(a, 100000), "ERKStepSetMaxNumSteps", err, errlen)) {
        erk_free(e);
        return NULL;
    }
    return e;
}

/* The solver's counters since it was created (restarts keep them). */
static void erk_counts(const erk_mem *e, long *steps, long *fails, long *rhs)
{
    *steps = *fails = *rhs = 0;
    ERKStepGetNumSteps(e->ark, steps);
    ERKStepGetNumErrTestFails(e->ark, fails);
    ERKStepGetNumRhsEvals(e->ark, rhs);
}

/* After the first step since a restart (ARKODE's post-processing hook, called before it
 * sets the next step's growth bound): the usual bound again, and the hook off. */
static int first_step_done(realtype t, N_Vector y, void *ud)
{
    (void)t;
    (void)y;
    erk_mem *e = ud;
    return ERKStepSetMaxGrowth(e->ark, ERK_GROWTH) < 0 ||
           ERKStepSetPostprocessStepFn(e->ark, NULL) < 0;
}

/* ERKStepReset, not ERKStepReInit (which checks the Butcher table and its storage again at
 * every sample and event): the same steps, since the initial step is set as before (which
 * also clears the error history), and the first step may grow as a first one does (the
 * only other thing ReInit's zeroed counters change); the counters run on. */
static int erk_reinit(void *mem, double t, const double *x, char *err, size_t errlen)
{
    erk_mem *e = mem;
    /* The step size just before an event suits the motion just after it: starting there
     * saves ARKODE's estimate of a first step and the growth back from it. */
    double h = 0.0;
    ERKStepGetLastStep(e->ark, &h);
    dyn_sun_set(&e->c, e->c.y, x);
    void *a = e->ark;
    return dyn_sun_check(ERKStepReset(a, t, e->c.y), "ERKStepReset", err, errlen) ||
           dyn_sun_check(ERKStepSetInitStep(a, h), "ERKStepSetInitStep", err, errlen) ||
           dyn_sun_check(ERKStepSetStopTime(a, e->t_stop), "ERKStepSetStopTime", err, errlen) ||
           dyn_sun_check(ERKStepSetMaxGrowth(a, ERK_FIRST_GROWTH), "ERKStepSetMaxGrowth", err,
                         errlen) ||
           dyn_sun_check(ERKStepSetPostprocessStepFn(a, first_step_done),
                         "ERKStepSetPostprocessStepFn", err, errlen);
}

static int erk_set_stop(void *mem, double t_stop, char *err, size_t errlen)
{
    erk_mem *e = mem;
    e->t_stop = t_stop;
    return dyn_sun_check(ERKStepSetStopTime(e->ark, t_stop), "ERKStepSetStopTime", err, errlen);
}

static int erk_step(void *mem, double t_end, double *t, double *x, int *found)
{
    erk_mem *e = mem;
    int flag = ERKStepEvolve(e->ark, t_end, e->c.y, t, ARK_ONE_STEP);
    dyn_sun_get(&e->c, e->c.y, x);
    if (flag < 0)
        return flag;
    if (flag == ARK_ROOT_RETURN) {
        ERKStepGetRootInfo(e->ark, found);
        return DYN_STEP_ROOT;
    }
    return flag == ARK_TSTOP_RETURN ? DYN_STEP_STOP : DYN_STEP_TAKEN;
}

static int erk_dense(void *mem, double t, double *x)
{
    erk_mem *e = mem;
    if (ERKStepGetDky(e->ark, t, 0, e->c.tmp) < 0)
        return -1;
    dyn_sun_get(&e->c, e->c.tmp, x);
    return 0;
}

static const char *erk_message(void *mem)
{
    return ((const erk_mem *)mem)->c.message;
}

static void erk_counters(void *mem, long *steps, long *rejected, long *rhs_evals, long *jac_evals)
{
    const erk_mem *e = mem;
    long s, f, r;
    erk_counts(e, &s, &f, &r);
    dyn_sun_totals(&e->c, s, f, r, 0, steps, rejected, rhs_evals, jac_evals);
}

const dyn_sim_integrator dyn_sim_erk = {.name = "erk",
                                        .alloc = erk_alloc,
                                        .reinit = erk_reinit,
                                        .set_stop = erk_set_stop,
                                        .step = erk_step,
                                        .dense = erk_dense,
                                        .message = erk_message,
                                        .counters = erk_counters,
                                        .free = erk_free};
