/* CVODE BDF with the dense direct solver and the analytic Jacobian: the `bdf` entry of
 * the integrator table. */
#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <stdio.h>
#include <stdlib.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "dyn_sim.h"
#include "dyn_sim_integrator.h"
#include "dyn_sim_sundials.h"

typedef struct {
    dyn_sun_common c; /* first: the solver's user data */
    SUNMatrix A;
    SUNLinearSolver LS;
    void *cv;
    double *jbuf; /* n x n, the system's Jacobian before it goes into A */
} bdf_mem;

static int cb_jac(realtype t, N_Vector y, N_Vector fy, SUNMatrix Jm, void *ud, N_Vector t1,
                  N_Vector t2, N_Vector t3)
{
    (void)fy;
    (void)t1;
    (void)t2;
    (void)t3;
    const bdf_mem *b = ud;
    int n = b->c.sys.n;
    b->c.sys.jac(b->c.sys.ctx, t, NV_DATA_S(y), b->jbuf);
    dyn_sun_dense_set(Jm, n, b->jbuf);
    return 0;
}

static void bdf_free(void *mem)
{
    bdf_mem *b = mem;
    if (!b)
        return;
    CVodeFree(&b->cv);
    if (b->LS)
        SUNLinSolFree(b->LS);
    if (b->A)
        SUNMatDestroy(b->A);
    dyn_sun_common_free(&b->c);
    free(b->jbuf);
    free(b);
}

/* CVODE's vectors with the serial kernels compiled (same arithmetic). */
static int prepare_vector(N_Vector y, char *err, size_t errlen)
{
    (void)err;
    (void)errlen;
    dyn_sun_serial_ops(y, 0);
    return 0;
}

static void *bdf_alloc(const dyn_sim_system *sys, double t0, const double *x0, double t_stop,
                       double rtol, double atol, char *err, size_t errlen)
{
    bdf_mem *b = calloc(1, sizeof *b);
    if (!b) {
        snprintf(err, errlen, "cannot allocate the CVODE solver");
        return NULL;
    }
    int n = sys->n;
    if (dyn_sun_common_init(&b->c, sys, x0, prepare_vector, "CVODE", err, errlen)) {
        bdf_free(b);
        return NULL;
    }
    SUNContext ctx = b->c.sunctx;
    b->A = SUNDenseMatrix(n, n, ctx);
    b->LS = b->A ? SUNLinSol_Dense(b->c.y, b->A, ctx) : NULL;
    b->cv = CVodeCreate(CV_BDF, ctx);
    b->jbuf = malloc((size_t)(n * n) * sizeof *b->jbuf);
    if (!b->A || !b->LS || !b->cv || !b->jbuf) {
        snprintf(err, errlen, "cannot allocate the CVODE solver");
        bdf_free(b);
        return NULL;
    }
    void *cv = b->cv;
    if (dyn_sun_check(CVodeInit(cv, dyn_sun_rhs, t0, b->c.y), "CVodeInit", err, errlen) ||
        dyn_sun_check(CVodeSStolerances(cv, rtol, atol), "CVodeSStolerances", err, errlen) ||
        dyn_sun_check(CVodeSetUserData(cv, b), "CVodeSetUserData", err, errlen) ||
        dyn_sun_check(CVodeSetErrHandlerFn(cv, dyn_sun_error, b), "CVodeSetErrHandlerFn", err,
                      errlen) ||
        dyn_sun_check(CVodeSetLinearSolver(cv, b->LS, b->A), "CVodeSetLinearSolver", err, errlen) ||
        dyn_sun_check(CVodeSetJacFn(cv, cb_jac), "CVodeSetJacFn", err, errlen) ||
        dyn_sun_check(CVodeRootInit(cv, sys->n_roots, dyn_sun_roots), "CVodeRootInit", err,
                      errlen) ||
        dyn_sun_check(CVodeSetNoInactiveRootWarn(cv), "CVodeSetNoInactiveRootWarn", err, errlen) ||
        dyn_sun_check(CVodeSetStopTime(cv, t_stop), "CVodeSetStopTime", err, errlen) ||
        dyn_sun_check(CVodeSetMaxNumSteps(cv, 100000), "CVodeSetMaxNumSteps", err, errlen)) {
        bdf_free(b);
        return NULL;
    }
    return b;
}

/* The solver's counters since its last re-initialisation. */
static void bdf_counts(const bdf_mem *b, long *steps, long *fails, long *rhs, long *jac)
{
    *steps = *fails = *rhs = *jac = 0;
    CVodeGetNumSteps(b->cv, steps);
    CVodeGetNumErrTestFails(b->cv, fails);
    CVodeGetNumRhsEvals(b->cv, rhs);
    CVodeGetNumJacEvals(b->cv, jac);
}

static int bdf_reinit(void *mem, double t, const double *x, char *err, size_t errlen)
{
    bdf_mem *b = mem;
    dyn_sun_common *c = &b->c;
    long s, f, r, j;
    bdf_counts(b, &s, &f, &r, &j);
    dyn_sun_totals(c, s, f, r, j, &c->steps, &c->fails, &c->rhs, &c->jac);
    dyn_sun_set(c, c->y, x);
    return dyn_sun_check(CVodeReInit(b->cv, t, c->y), "CVodeReInit", err, errlen);
}

static int bdf_set_stop(void *mem, double t_stop, char *err, size_t errlen)
{
    bdf_mem *b = mem;
    return dyn_sun_check(CVodeSetStopTime(b->cv, t_stop), "CVodeSetStopTime", err, errlen);
}

static int bdf_step(void *mem, double t_end, double *t, double *x, int *found)
{
    bdf_mem *b = mem;
    int flag = CVode(b->cv, t_end, b->c.y, t, CV_ONE_STEP);
    dyn_sun_get(&b->c, b->c.y, x);
    if (flag < 0)
        return flag;
    if (flag == CV_ROOT_RETURN) {
        CVodeGetRootInfo(b->cv, found);
        return DYN_STEP_ROOT;
    }
    return flag == CV_TSTOP_RETURN ? DYN_STEP_STOP : DYN_STEP_TAKEN;
}

static int bdf_dense(void *mem, double t, double *x)
{
    bdf_mem *b = mem;
    if (CVodeGetDky(b->cv, t, 0, b->c.tmp) < 0)
        return -1;
    dyn_sun_get(&b->c, b->c.tmp, x);
    return 0;
}

static const char *bdf_message(void *mem)
{
    return ((const bdf_mem *)mem)->c.message;
}

static void bdf_counters(void *mem, long *steps, long *rejected, long *rhs_evals, long *jac_evals)
{
    const bdf_mem *b = mem;
    long s, f, r, j;
    bdf_counts(b, &s, &f, &r, &j);
    dyn_sun_totals(&b->c, s, f, r, j, steps, rejected, rhs_evals, jac_evals);
}

const dyn_sim_integrator dyn_sim_bdf = {.name = "bdf",
                                        .alloc = bdf_alloc,
                                        .reinit = bdf_reinit,
                                        .set_stop = bdf_set_stop,
                                        .step = bdf_step,
                                        .dense = bdf_dense,
                                        .message = bdf_message,
                                        .counters = bdf_counters,
                                        .free = bdf_free};
