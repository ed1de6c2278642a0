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

typedef struct {
    dyn_sim_system sys;
    SUNContext sunctx;
    N_Vector y, tmp;
    SUNMatrix A;
    SUNLinearSolver LS;
    void *cv;
    double *jbuf;                /* n x n, the system's Jacobian before it goes into A */
    long steps, fails, rhs, jac; /* counted before each re-initialisation (which resets CVODE's) */
    char message[160];           /* SUNDIALS' text of the last error */
} bdf_mem;

/* One checking helper for every SUNDIALS return code, as in the SUNDIALS examples. */
static int check(int flag, const char *what, char *err, size_t errlen)
{
    if (flag >= 0)
        return 0;
    snprintf(err, errlen, "%s failed with flag %d", what, flag);
    return -1;
}

/* SUNDIALS' error text goes into the memory, not to stderr: the caller puts it in the
 * gait's row. */
static void cb_error(int code, const char *module, const char *function, char *msg, void *ud)
{
    (void)code;
    (void)module;
    bdf_mem *m = ud;
    snprintf(m->message, sizeof m->message, "%s: %s", function, msg);
}

static int cb_rhs(realtype t, N_Vector y, N_Vector ydot, void *ud)
{
    const bdf_mem *b = ud;
    b->sys.rhs(b->sys.ctx, t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
    return 0;
}

static int cb_jac(realtype t, N_Vector y, N_Vector fy, SUNMatrix Jm, void *ud, N_Vector t1,
                  N_Vector t2, N_Vector t3)
{
    (void)fy;
    (void)t1;
    (void)t2;
    (void)t3;
    const bdf_mem *b = ud;
    int n = b->sys.n;
    b->sys.jac(b->sys.ctx, t, N_VGetArrayPointer(y), b->jbuf);
    for (int i = 0; i < n; i++)
        for (int k = 0; k < n; k++)
            SM_ELEMENT_D(Jm, i, k) = b->jbuf[i * n + k];
    return 0;
}

static int cb_roots(realtype t, N_Vector y, realtype *g, void *ud)
{
    const bdf_mem *b = ud;
    b->sys.roots(b->sys.ctx, t, N_VGetArrayPointer(y), g);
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
    if (b->tmp)
        N_VDestroy(b->tmp);
    if (b->y)
        N_VDestroy(b->y);
    SUNContext_Free(&b->sunctx);
    free(b->jbuf);
    free(b);
}

static void *bdf_alloc(const dyn_sim_system *sys, double t0, const double *x0, double t_stop,
                       double rtol, double atol, char *err, size_t errlen)
{
    bdf_mem *b = calloc(1, sizeof *b);
    if (!b) {
        snprintf(err, errlen, "cannot allocate the CVODE solver");
        return NULL;
    }
    b->sys = *sys;
    int n = sys->n;
    if (check(SUNContext_Create(NULL, &b->sunctx), "SUNContext_Create", err, errlen)) {
        free(b);
        return NULL;
    }
    b->y = N_VNew_Serial(n, b->sunctx);
    b->tmp = N_VNew_Serial(n, b->sunctx);
    b->A = SUNDenseMatrix(n, n, b->sunctx);
    b->LS = b->y && b->A ? SUNLinSol_Dense(b->y, b->A, b->sunctx) : NULL;
    b->cv = CVodeCreate(CV_BDF, b->sunctx);
    b->jbuf = malloc((size_t)(n * n) * sizeof *b->jbuf);
    if (!b->y || !b->tmp || !b->A || !b->LS || !b->cv || !b->jbuf) {
        snprintf(err, errlen, "cannot allocate the CVODE solver");
        bdf_free(b);
        return NULL;
    }
    double *yv = N_VGetArrayPointer(b->y);
    for (int i = 0; i < n; i++)
        yv[i] = x0[i];
    void *cv = b->cv;
    if (check(CVodeInit(cv, cb_rhs, t0, b->y), "CVodeInit", err, errlen) ||
        check(CVodeSStolerances(cv, rtol, atol), "CVodeSStolerances", err, errlen) ||
        check(CVodeSetUserData(cv, b), "CVodeSetUserData", err, errlen) ||
        check(CVodeSetErrHandlerFn(cv, cb_error, b), "CVodeSetErrHandlerFn", err, errlen) ||
        check(CVodeSetLinearSolver(cv, b->LS, b->A), "CVodeSetLinearSolver", err, errlen) ||
        check(CVodeSetJacFn(cv, cb_jac), "CVodeSetJacFn", err, errlen) ||
        check(CVodeRootInit(cv, sys->n_roots, cb_roots), "CVodeRootInit", err, errlen) ||
        check(CVodeSetNoInactiveRootWarn(cv), "CVodeSetNoInactiveRootWarn", err, errlen) ||
        check(CVodeSetStopTime(cv, t_stop), "CVodeSetStopTime", err, errlen) ||
        check(CVodeSetMaxNumSteps(cv, 100000), "CVodeSetMaxNumSteps", err, errlen)) {
        bdf_free(b);
        return NULL;
    }
    return b;
}

static void bdf_accumulate(bdf_mem *b)
{
    long steps = 0, fails = 0, rhs = 0, jac = 0;
    CVodeGetNumSteps(b->cv, &steps);
    CVodeGetNumErrTestFails(b->cv, &fails);
    CVodeGetNumRhsEvals(b->cv, &rhs);
    CVodeGetNumJacEvals(b->cv, &jac);
    b->steps += steps;
    b->fails += fails;
    b->rhs += rhs;
    b->jac += jac;
}

static int bdf_reinit(void *mem, double t, const double *x, char *err, size_t errlen)
{
    bdf_mem *b = mem;
    bdf_accumulate(b);
    double *yv = N_VGetArrayPointer(b->y);
    for (int i = 0; i < b->sys.n; i++)
        yv[i] = x[i];
    return check(CVodeReInit(b->cv, t, b->y), "CVodeReInit", err, errlen);
}

static int bdf_set_stop(void *mem, double t_stop, char *err, size_t errlen)
{
    bdf_mem *b = mem;
    return check(CVodeSetStopTime(b->cv, t_stop), "CVodeSetStopTime", err, errlen);
}

static int bdf_step(void *mem, double t_end, double *t, double *x, int *found)
{
    bdf_mem *b = mem;
    int flag = CVode(b->cv, t_end, b->y, t, CV_ONE_STEP);
    const double *yv = N_VGetArrayPointer(b->y);
    for (int i = 0; i < b->sys.n; i++)
        x[i] = yv[i];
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
    if (CVodeGetDky(b->cv, t, 0, b->tmp) < 0)
        return -1;
    const double *v = N_VGetArrayPointer(b->tmp);
    for (int i = 0; i < b->sys.n; i++)
        x[i] = v[i];
    return 0;
}

static const char *bdf_message(void *mem)
{
    return ((const bdf_mem *)mem)->message;
}

static void bdf_counters(void *mem, long *steps, long *rejected, long *rhs_evals, long *jac_evals)
{
    bdf_mem *b = mem;
    long s = 0, f = 0, r = 0, j = 0;
    CVodeGetNumSteps(b->cv, &s);
    CVodeGetNumErrTestFails(b->cv, &f);
    CVodeGetNumRhsEvals(b->cv, &r);
    CVodeGetNumJacEvals(b->cv, &j);
    *steps = b->steps + s;
    *rejected = b->fails + f;
    *rhs_evals = b->rhs + r;
    *jac_evals = b->jac + j;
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
