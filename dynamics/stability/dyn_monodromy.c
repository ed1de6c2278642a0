/* Monodromy by CVODES forward sensitivities, or by ARKODE's explicit pair on the state and
 * its variational equations together, along the event-driven simulation: the contact
 * modes, field, Jacobian and root functions of dyn_sim_modes.c, one sensitivity per
 * initial state (s_k' = J s_k), each carried across an event by the saltation matrix. */
#include "dyn_monodromy.h"

#include <arkode/arkode_erkstep.h>
#include <cvodes/cvodes.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "dyn_lapack.h"
#include "dyn_sim_modes.h"
#include "dyn_sim_sundials.h"

void dyn_saltation(int n, const double *f_minus, const double *f_plus, const double *grad_g,
                   double *S)
{
    double d = 0.0;
    for (int k = 0; k < n; k++)
        d += grad_g[k] * f_minus[k];
    for (int r = 0; r < n; r++)
        for (int k = 0; k < n; k++)
            S[r * n + k] = (r == k ? 1.0 : 0.0) + (f_plus[r] - f_minus[r]) * grad_g[k] / d;
}

dyn_monodromy_options dyn_monodromy_options_default(void)
{
    return (dyn_monodromy_options){.saltation = 1,
                                   .rtol = 1e-10,
                                   .atol = 1e-12,
                                   .sens_tol = 1.0,
                                   .ctrl_root_jumps = 0,
                                   .section = 0,
                                   .explicit_rk = 0,
                                   .node_dt = 0.0,
                                   .node_t0 = 0.0};
}

typedef struct {
    dyn_sim_modes modes;
    double J[DYN_SIM_NX * DYN_SIM_NX];
    double rtol, atol, tol_s; /* the explicit pair's error weights */
} sens_ctx;

static int cb_rhs(realtype t, N_Vector y, N_Vector ydot, void *ud)
{
    sens_ctx *c = ud;
    dyn_sim_modes_field(&c->modes, t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot), NULL);
    return 0;
}

static int cb_jac(realtype t, N_Vector y, N_Vector fy, SUNMatrix Jm, void *ud, N_Vector t1,
                  N_Vector t2, N_Vector t3)
{
    (void)fy;
    (void)t1;
    (void)t2;
    (void)t3;
    sens_ctx *c = ud;
    int n = c->modes.n;
    double f[DYN_SIM_NX];
    dyn_sim_modes_field(&c->modes, t, N_VGetArrayPointer(y), f, c->J);
    dyn_sun_dense_set(Jm, n, c->J);
    return 0;
}

static int cb_roots(realtype t, N_Vector y, realtype *g, void *ud)
{
    sens_ctx *c = ud;
    dyn_sim_modes_roots(&c->modes, t, N_VGetArrayPointer(y), g);
    return 0;
}

/* ds = J s, the variational equation of one column (J n x n, row-major). */
static void jac_times(const double *J, int n, const double *s, double *ds)
{
    for (int r = 0; r < n; r++) {
        double v = 0.0;
        for (int j = 0; j < n; j++)
            v += J[r * n + j] * s[j];
        ds[r] = v;
    }
}

/* The variational equation s_k' = J(t, x) s_k, the initial states being the parameters. */
static int cb_sens(int ns, realtype t, N_Vector y, N_Vector ydot, N_Vector *yS, N_Vector *ySdot,
                   void *ud, N_Vector t1, N_Vector t2)
{
    (void)ydot;
    (void)t1;
    (void)t2;
    sens_ctx *c = ud;
    int n = c->modes.n;
    double f[DYN_SIM_NX];
    dyn_sim_modes_field(&c->modes, t, N_VGetArrayPointer(y), f, c->J);
    for (int k = 0; k < ns; k++) {
        jac_times(c->J, n, N_VGetArrayPointer(yS[k]), N_VGetArrayPointer(ySdot[k]));
    }
    return 0;
}

/* The simulator's explicit pair (dyn_sim_erk.c): Dormand-Prince 7(4)5, cubic Hermite dense
 * output for the roots. */
static const ARKODE_ERKTableID MONO_ERK_TABLE = ARKODE_DORMAND_PRINCE_7_4_5;
static const int MONO_ERK_DENSE_DEGREE = 3;
/* Error test failures allowed in one step: a walking gait's trial orbit can meet both legs'
 * turning points and a contact boundary within microseconds, where ARKODE's default 7
 * stop it (docs/whole_run_speed.md). */
static const int MONO_ERK_MAX_FAILS = 40;

/* The explicit pair's system: the state, then column k of the monodromy (s_k' = J s_k). */
static int cb_erk_rhs(realtype t, N_Vector z, N_Vector zdot, void *ud)
{
    sens_ctx *c = ud;
    int n = c->modes.n;
    const double *x = N_VGetArrayPointer(z);
    double *dx = N_VGetArrayPointer(zdot);
    dyn_sim_modes_field(&c->modes, t, x, dx, c->J);
    for (int k = 0; k < n; k++) {
        jac_times(c->J, n, x + n * (k + 1), dx + n * (k + 1));
    }
    return 0;
}

/* The explicit pair's error weights: the state's tolerances, the sensitivities' sens_tol
 * times looser (CVODES' CVodeSensSStolerances with the error control on). */
static int cb_erk_weights(N_Vector z, N_Vector w, void *ud)
{
    const sens_ctx *c = ud;
    int n = c->modes.n;
    const double *y = N_VGetArrayPointer(z);
    double *wd = N_VGetArrayPointer(w);
    for (int i = 0; i < n * (n + 1); i++) {
        double tol = c->rtol * fabs(y[i]) + c->atol;
        wd[i] = 1.0 / (i < n ? tol : c->tol_s * tol);
    }
    return 0;
}

static void apply(int n, const double *S, N_Vector *yS);

/* Gradient of contact root function r (each is linear in the state). */
static void root_gradient(int n, int r, double *grad)
{
    memset(grad, 0, (size_t)n * sizeof *grad);
    if (r < DYN_ROOT_XC)
        grad[2 + (r - DYN_ROOT_V)] = 1.0; /* q_i' */
    else if (r < DYN_ROOT_XS)
        grad[(r - DYN_ROOT_XC) / 2] = 1.0; /* q_i -+ x_contact */
    else
        grad[(r - DYN_ROOT_XS) / 2] = 1.0; /* q_i -+ x_sat */
}

/* Carries the sensitivities across an event: the modes switch, and for every contact root
 * found the field's jump enters through the saltation matrix (identity where the field is
 * continuous: the contact and saturation boundaries of (2)). */
static void cross_event(sens_ctx *c, double t, double *x, const int *found, int saltation,
                        N_Vector *yS)
{
    int n = c->modes.n;
    double f_minus[DYN_SIM_NX], f_plus[DYN_SIM_NX], grad[DYN_SIM_NX];
    double S[DYN_SIM_NX * DYN_SIM_NX];
    dyn_sim_modes_field(&c->modes, t, x, f_minus, NULL);
    /* A leg that sticks (SPEC 9.4) enters the Filippov field, which holds q_i' = 0: with it
     * as f+ the saltation of q_i' = 0 leaves every sensitivity tangent to that surface (and
     * its velocity reset moves x by the tolerance only). It leaves the mode where the
     * share c reaches 0 or 1, where the Filippov field is the one it leaves into: no jump
     * (q_i'' = 0 before, so the saltation below is skipped). */
    dyn_sim_modes_update(&c->modes, t, x, found);
    dyn_sim_modes_field(&c->modes, t, x, f_plus, NULL);
    if (!saltation)
        return;
    /* Simultaneous roots are crossed one after the other through the same jump; only the
     * first takes it (the field has jumped once). */
    for (int r = 0; r < DYN_ROOT_GAIT; r++) {
        if (!found[r])
            continue;
        root_gradient(n, r, grad);
        double d = 0.0;
        for (int k = 0; k < n; k++)
            d += grad[k] * f_minus[k];
        if (fabs(d) < 1e-300)
            continue;
        dyn_saltation(n, f_minus, f_plus, grad, S);
        apply(n, S, yS);
        memcpy(f_minus, f_plus, sizeof f_plus);
    }
}

/* Multiplies every sensitivity by S. */
static void apply(int n, const double *S, N_Vector *yS)
{
    double tmp[DYN_SIM_NX] = {0};
    for (int j = 0; j < n; j++) {
        double *v = N_VGetArrayPointer(yS[j]);
        for (int a = 0; a < n; a++) {
            double w = 0.0;
            for (int b = 0; b < n; b++)
                w += S[a * n + b] * v[b];
            tmp[a] = w;
        }
        memcpy(v, tmp, (size_t)n * sizeof *v);
    }
}

/* The controller's event where its field jumps (a feed-forward played by phase): the
 * field on either side from a state moved off the surface along its normal, whose
 * gradient is a central difference of the (smooth) root function. */
static void cross_ctrl_event(sens_ctx *c, double t, const double *x, int saltation, N_Vector *yS)
{
    const dyn_sim_setup *s = c->modes.s;
    int n = c->modes.n;
    if (!saltation || !s->ctrl_root)
        return;
    double grad[DYN_SIM_NX], xp[DYN_SIM_NX], xm[DYN_SIM_NX], g2 = 0.0;
    for (int k = 0; k < n; k++) {
        double h = 1e-7 * (1.0 + fabs(x[k]));
        memcpy(xp, x, (size_t)n * sizeof *x);
        memcpy(xm, x, (size_t)n * sizeof *x);
        xp[k] += h;
        xm[k] -= h;
        grad[k] = (s->ctrl_root(s->feedback_ctx, xp, xp + 4) -
                   s->ctrl_root(s->feedback_ctx, xm, xm + 4)) /
                  (2.0 * h);
        g2 += grad[k] * grad[k];
    }
    double f[DYN_SIM_NX], fm[DYN_SIM_NX], fp[DYN_SIM_NX], S[DYN_SIM_NX * DYN_SIM_NX];
    dyn_sim_modes_field(&c->modes, t, x, f, NULL);
    double d = 0.0;
    for (int k = 0; k < n; k++)
        d += grad[k] * f[k];
    /* Before and after: the side the flow comes from and the one it goes to. */
    double off = (d > 0.0 ? 1e-9 : -1e-9) / g2;
    for (int k = 0; k < n; k++) {
        xm[k] = x[k] - off * grad[k];
        xp[k] = x[k] + off * grad[k];
    }
    dyn_sim_modes_field(&c->modes, t, xm, fm, NULL);
    dyn_sim_modes_field(&c->modes, t, xp, fp, NULL);
    dyn_saltation(n, fm, fp, grad, S);
    apply(n, S, yS);
}

/* One monodromy as it runs: the loop, CVODES with its sensitivities (or the explicit pair),
 * the clocks and the counters summed over re-initialisations. */
typedef struct {
    sens_ctx c;
    const dyn_sim_setup *s;
    const dyn_monodromy_options *o;
    int n;
    double T, t_final, t;
    SUNContext ctx;
    N_Vector y, *yS;
    SUNMatrix A;
    SUNLinearSolver LS;
    void *cv;
    void *ark;  /* the explicit pair instead of cv */
    N_Vector z; /* its state and sensitivities; y and yS alias it */
    N_Vector alias[DYN_SIM_NX];
    double bp[2]; /* the disturbance window's ends */
    int n_bp, next_bp;
    double stuck_since[2];
    long steps, rhs, jac;
    int on_section, sens_read;
    char message[160]; /* SUNDIALS' text of its last error (its handler writes here) */
} mono;

static void mono_error(int code, const char *module, const char *function, char *msg, void *ud)
{
    (void)code;
    (void)module;
    mono *m = ud;
    snprintf(m->message, sizeof m->message, "%s: %s", function, msg);
}

/* CVODES on the loop from x0, the sensitivities at the identity. Returns 0, or -1 with a
 * message (what was allocated is released by mono_free). */
static int mono_solver(mono *m, double *xs, char *err, size_t errlen)
{
    const dyn_monodromy_options *o = m->o;
    int n = m->n;
    if (dyn_sun_check(SUNContext_Create(NULL, &m->ctx), "SUNContext_Create", err, errlen))
        return -1;
    m->y = N_VNew_Serial(n, m->ctx);
    if (m->y)
        dyn_sun_serial_ops(m->y, 0); /* the sensitivities and CVODES' work vectors clone y */
    m->yS = m->y ? N_VCloneVectorArray(n, m->y) : NULL;
    m->A = SUNDenseMatrix(n, n, m->ctx);
    m->LS = m->y && m->A ? SUNLinSol_Dense(m->y, m->A, m->ctx) : NULL;
    m->cv = CVodeCreate(CV_BDF, m->ctx);
    if (!m->y || !m->yS || !m->A || !m->LS || !m->cv) {
        snprintf(err, errlen, "cannot allocate the CVODES solver");
        return -1;
    }
    /* The sensitivities (unit initial states, so of size one) may take a looser tolerance
     * than the state: the state's error sets the orbit's residual, theirs only the
     * monodromy. */
    double tol_s = o->sens_tol > 0.0 ? o->sens_tol : 1.0, atol_s[DYN_SIM_NX];
    for (int k = 0; k < n; k++)
        atol_s[k] = tol_s * o->atol;
    dyn_sim_modes_start(&m->c.modes, 0.0, xs);
    memcpy(N_VGetArrayPointer(m->y), xs, (size_t)n * sizeof *xs);
    for (int k = 0; k < n; k++) {
        N_VConst(0.0, m->yS[k]);
        N_VGetArrayPointer(m->yS[k])[k] = 1.0;
    }
    void *cv = m->cv;
    return dyn_sun_check(CVodeInit(cv, cb_rhs, 0.0, m->y), "CVodeInit", err, errlen) ||
                   dyn_sun_check(CVodeSetErrHandlerFn(cv, mono_error, m), "CVodeSetErrHandlerFn",
                                 err, errlen) ||
                   dyn_sun_check(CVodeSStolerances(cv, o->rtol, o->atol), "CVodeSStolerances", err,
                                 errlen) ||
                   dyn_sun_check(CVodeSetUserData(cv, &m->c), "CVodeSetUserData", err, errlen) ||
                   dyn_sun_check(CVodeSetLinearSolver(cv, m->LS, m->A), "CVodeSetLinearSolver", err,
                                 errlen) ||
                   dyn_sun_check(CVodeSetJacFn(cv, cb_jac), "CVodeSetJacFn", err, errlen) ||
                   dyn_sun_check(CVodeRootInit(cv, DYN_N_ROOTS, cb_roots), "CVodeRootInit", err,
                                 errlen) ||
                   dyn_sun_check(CVodeSetNoInactiveRootWarn(cv), "CVodeSetNoInactiveRootWarn", err,
                                 errlen) ||
                   dyn_sun_check(CVodeSetStopTime(cv, m->t_final), "CVodeSetStopTime", err,
                                 errlen) ||
                   dyn_sun_check(CVodeSetMaxNumSteps(cv, 100000), "CVodeSetMaxNumSteps", err,
                                 errlen) ||
                   dyn_sun_check(CVodeSensInit(cv, n, CV_STAGGERED, cb_sens, m->yS),
                                 "CVodeSensInit", err, errlen) ||
                   dyn_sun_check(CVodeSensSStolerances(cv, tol_s * o->rtol, atol_s),
                                 "CVodeSensSStolerances", err, errlen) ||
                   dyn_sun_check(CVodeSetSensErrCon(cv, SUNTRUE), "CVodeSetSensErrCon", err, errlen)
               ? -1
               : 0;
}

/* The explicit pair on z = (x, s_0, .., s_n-1) from xs, the sensitivities at the identity:
 * y and yS view z's parts. Returns 0, or -1 with a message. */
static int mono_solver_erk(mono *m, double *xs, char *err, size_t errlen)
{
    int n = m->n;
    if (dyn_sun_check(SUNContext_Create(NULL, &m->ctx), "SUNContext_Create", err, errlen))
        return -1;
    m->z = N_VNew_Serial(n * (n + 1), m->ctx);
    if (m->z)
        dyn_sun_serial_ops(m->z, 1);
    double *zd = m->z ? N_VGetArrayPointer(m->z) : NULL;
    m->y = zd ? N_VMake_Serial(n, zd, m->ctx) : NULL;
    for (int k = 0; k < n && zd; k++)
        m->alias[k] = N_VMake_Serial(n, zd + n * (k + 1), m->ctx);
    m->yS = m->alias;
    if (!m->y || (n && !m->alias[n - 1])) {
        snprintf(err, errlen, "cannot allocate the ERKStep solver");
        return -1;
    }
    m->c.rtol = m->o->rtol;
    m->c.atol = m->o->atol;
    m->c.tol_s = m->o->sens_tol > 0.0 ? m->o->sens_tol : 1.0;
    dyn_sim_modes_start(&m->c.modes, 0.0, xs);
    N_VConst(0.0, m->z);
    memcpy(zd, xs, (size_t)n * sizeof *xs);
    for (int k = 0; k < n; k++)
        zd[n * (k + 1) + k] = 1.0;
    m->ark = ERKStepCreate(cb_erk_rhs, 0.0, m->z, m->ctx);
    void *a = m->ark;
    if (!a) {
        snprintf(err, errlen, "ERKStepCreate failed");
        return -1;
    }
    return dyn_sun_check(ERKStepSetErrHandlerFn(a, mono_error, m), "ERKStepSetErrHandlerFn", err,
                         errlen) ||
                   dyn_sun_check(ERKStepSetUserData(a, &m->c), "ERKStepSetUserData", err, errlen) ||
                   dyn_sun_check(ERKStepWFtolerances(a, cb_erk_weights), "ERKStepWFtolerances", err,
                                 errlen) ||
                   dyn_sun_check(ERKStepSetTableNum(a, MONO_ERK_TABLE), "ERKStepSetTableNum", err,
                                 errlen) ||
                   dyn_sun_check(ERKStepSetInterpolantDegree(a, MONO_ERK_DENSE_DEGREE),
                                 "ERKStepSetInterpolantDegree", err, errlen) ||
                   dyn_sun_check(ERKStepRootInit(a, DYN_N_ROOTS, cb_roots), "ERKStepRootInit", err,
                                 errlen) ||
                   dyn_sun_check(ERKStepSetNoInactiveRootWarn(a), "ERKStepSetNoInactiveRootWarn",
                                 err, errlen) ||
                   dyn_sun_check(ERKStepSetMaxNumSteps(a, 100000), "ERKStepSetMaxNumSteps", err,
                                 errlen) ||
                   dyn_sun_check(ERKStepSetMaxErrTestFails(a, MONO_ERK_MAX_FAILS),
                                 "ERKStepSetMaxErrTestFails", err, errlen)
               ? -1
               : 0;
}

/* The next stop after t: the disturbance's next breakpoint, the end, and for the explicit
 * pair the next mesh node. */
static double mono_next_stop(const mono *m)
{
    double t_stop =
        m->next_bp < m->n_bp && m->bp[m->next_bp] < m->t_final ? m->bp[m->next_bp] : m->t_final;
    double dt = m->o->node_dt, t0 = m->o->node_t0;
    if (m->ark && dt > 0.0) {
        double j = floor((m->t - t0) / dt) + 1.0;
        while (t0 + j * dt <= m->t + 1e-12 * dt)
            j += 1.0;
        t_stop = fmin(t_stop, t0 + j * dt);
    }
    return t_stop;
}

static int mono_set_stop(mono *m, char *err, size_t errlen)
{
    double t_stop = mono_next_stop(m);
    return m->ark ? dyn_sun_check(ERKStepSetStopTime(m->ark, t_stop), "ERKStepSetStopTime", err,
                                  errlen)
                  : dyn_sun_check(CVodeSetStopTime(m->cv, t_stop), "CVodeSetStopTime", err, errlen);
}

/* The monodromy's set-up: the modes, the solver, the disturbance's breakpoints (the field
 * jumps in time there; no saltation, the surface t = const does not depend on the state). */
static int mono_create(mono *m, const dyn_sim_setup *s, const double *x0, double T,
                       const dyn_monodromy_options *o, char *err, size_t errlen)
{
    *m = (mono){.s = s, .o = o, .T = T, .t_final = o->section ? 1.5 * T : T};
    double xs[DYN_SIM_NX];
    memcpy(xs, x0, (size_t)(4 + s->n_ctrl) * sizeof *x0);
    dyn_sim_modes_init(&m->c.modes, s);
    m->n = m->c.modes.n;
    int rc = o->explicit_rk ? mono_solver_erk(m, xs, err, errlen) : mono_solver(m, xs, err, errlen);
    if (s->dist_t1 > s->dist_t0 && s->dist_t0 >= 0.0) {
        if (s->dist_t0 > 0.0)
            m->bp[m->n_bp++] = s->dist_t0;
        else
            m->c.modes.dist_on = 1;
        m->bp[m->n_bp++] = s->dist_t1;
    }
    if (!rc && (m->ark || (m->n_bp && m->bp[0] < m->t_final)))
        rc = mono_set_stop(m, err, errlen);
    return rc;
}

/* The solver's counters since its last re-initialisation, added to the totals. */
static void mono_count(mono *m)
{
    long s1 = 0, r1 = 0, j1 = 0;
    if (m->ark) {
        ERKStepGetNumSteps(m->ark, &s1);
        ERKStepGetNumRhsEvals(m->ark, &r1);
    } else {
        CVodeGetNumSteps(m->cv, &s1);
        CVodeGetNumRhsEvals(m->cv, &r1);
        CVodeGetNumJacEvals(m->cv, &j1);
    }
    m->steps += s1;
    m->rhs += r1;
    m->jac += j1;
}

/* The explicit pair restarted at t from the step size it had (as dyn_sim_erk.c does). */
static int mono_restart_erk(mono *m, char *err, size_t errlen)
{
    double h = 0.0;
    ERKStepGetLastStep(m->ark, &h);
    return dyn_sun_check(ERKStepReInit(m->ark, cb_erk_rhs, m->t, m->z), "ERKStepReInit", err,
                         errlen) ||
           dyn_sun_check(ERKStepSetInitStep(m->ark, h), "ERKStepSetInitStep", err, errlen) ||
           mono_set_stop(m, err, errlen);
}

/* Where the field jumped (found: the roots, all 0 at a breakpoint): the sensitivities
 * carried across, the stuck time kept, the solver restarted. Returns 0 to go on, 1 when the
 * loop ends (the section, or an error in st). */
static int mono_jump(mono *m, const int *found, dyn_sim_stats *st, char *err, size_t errlen)
{
    if (!m->ark && CVodeGetSens(m->cv, &m->t, m->yS) < 0) {
        st->status = DYN_SIM_SOLVER_ERROR;
        return 1;
    }
    m->sens_read = m->on_section; /* the jump below is the last change */
    double *x = N_VGetArrayPointer(m->y), t = m->t;
    if (found[DYN_ROOT_CTRL] && m->o->ctrl_root_jumps)
        cross_ctrl_event(&m->c, t, x, m->o->saltation, m->yS);
    const int was[2] = {m->c.modes.stuck[0], m->c.modes.stuck[1]};
    cross_event(&m->c, t, x, found, m->o->saltation, m->yS);
    for (int i = 0; i < 2; i++) {
        if (!was[i] && m->c.modes.stuck[i])
            m->stuck_since[i] = t;
        else if (was[i] && !m->c.modes.stuck[i])
            st->stuck_time[i] += t - m->stuck_since[i];
    }
    if (m->on_section)
        return 1;
    mono_count(m);
    if (m->ark ? mono_restart_erk(m, err, errlen)
               : dyn_sun_check(CVodeReInit(m->cv, t, m->y), "CVodeReInit", err, errlen) ||
                     dyn_sun_check(CVodeSensReInit(m->cv, CV_STAGGERED, m->yS), "CVodeSensReInit",
                                   err, errlen)) {
        st->status = DYN_SIM_SOLVER_ERROR;
        return 1;
    }
    return 0;
}

/* The period (or up to the section's return), event by event. */
static void mono_loop(mono *m, dyn_sim_stats *st, char *err, size_t errlen)
{
    const dyn_sim_setup *s = m->s;
    st->status = DYN_SIM_OK;
    while (m->t < m->t_final && !m->on_section) {
        if (s->stop && *s->stop) { /* a signal: checked at every event, tens of ms apart */
            st->status = DYN_SIM_STOPPED;
            return;
        }
        int flag = m->ark ? ERKStepEvolve(m->ark, m->t_final, m->z, &m->t, ARK_NORMAL)
                          : CVode(m->cv, m->t_final, m->y, &m->t, CV_NORMAL);
        if (flag < 0) {
            st->status = DYN_SIM_SOLVER_ERROR;
            snprintf(st->message, sizeof st->message, "%s", m->message);
            snprintf(err, errlen, "%s failed with flag %d at t = %g", m->ark ? "ERKStep" : "CVODES",
                     flag, m->t);
            return;
        }
        int found[DYN_N_ROOTS] = {0}, jump = 0;
        /* ARKODE's return flags have CVODE's values. */
        int at_bp = m->next_bp < m->n_bp && m->t >= m->bp[m->next_bp];
        if (flag == CV_TSTOP_RETURN && m->t < m->t_final && (at_bp || m->ark)) {
            if (at_bp) {
                m->c.modes.dist_on = !m->c.modes.dist_on;
                m->next_bp++;
            }
            if (mono_set_stop(m, err, errlen)) {
                st->status = DYN_SIM_SOLVER_ERROR;
                return;
            }
            jump = at_bp; /* at a mesh node the field is continuous */
        } else if (flag != CV_ROOT_RETURN) {
            return;
        } else {
            if (m->ark)
                ERKStepGetRootInfo(m->ark, found);
            else
                CVodeGetRootInfo(m->cv, found);
            st->events++;
            jump = dyn_sim_modes_contact_event(&m->c.modes, found) ||
                   (found[DYN_ROOT_CTRL] && m->o->ctrl_root_jumps);
            m->on_section = m->o->section && found[DYN_ROOT_GAIT] > 0 && m->t > 0.5 * m->T;
        }
        if (jump && mono_jump(m, found, st, err, errlen))
            return; /* a gait crossing alone: nothing jumps */
    }
}

/* M (column k: the sensitivity to initial state k), the end state and the counters. */
static void mono_harvest(mono *m, double *M, double *x_end, dyn_sim_stats *st)
{
    int n = m->n;
    const double *x = N_VGetArrayPointer(m->y);
    for (int k = 0; k < n; k++) {
        const double *sk = N_VGetArrayPointer(m->yS[k]);
        for (int r = 0; r < n; r++)
            M[r * n + k] = sk[r];
    }
    if (x_end)
        memcpy(x_end, x, (size_t)n * sizeof *x);
    mono_count(m);
    st->steps = m->steps;
    st->rhs_evals = m->rhs;
    st->jac_evals = m->jac;
    st->t_end = m->t;
    for (int i = 0; i < 2; i++)
        if (m->c.modes.stuck[i])
            st->stuck_time[i] += m->t - m->stuck_since[i];
    memcpy(st->x_end, x, 4 * sizeof *x);
    memcpy(st->xc_end, x + 4, (size_t)m->s->n_ctrl * sizeof *x);
}

static void mono_free(mono *m)
{
    if (m->cv)
        CVodeFree(&m->cv);
    if (m->ark)
        ERKStepFree(&m->ark);
    for (int k = 0; k < DYN_SIM_NX; k++)
        if (m->alias[k])
            N_VDestroy(m->alias[k]);
    if (m->z) {
        if (m->y)
            N_VDestroy(m->y);
        N_VDestroy(m->z);
        m->y = NULL;
        m->yS = NULL;
    }
    if (m->LS)
        SUNLinSolFree(m->LS);
    if (m->A)
        SUNMatDestroy(m->A);
    if (m->yS)
        N_VDestroyVectorArray(m->yS, m->n);
    if (m->y)
        N_VDestroy(m->y);
    if (m->ctx)
        SUNContext_Free(&m->ctx);
}

int dyn_monodromy(const dyn_sim_setup *s, const double *x0, double T,
                  const dyn_monodromy_options *o, double *M, double *x_end, dyn_sim_stats *st,
                  char *err, size_t errlen)
{
    memset(st, 0, sizeof *st);
    if (s->n_ctrl < 0 || s->n_ctrl > DYN_SIM_MAX_CTRL || (s->n_ctrl && !s->ctrl) || !(T > 0.0)) {
        snprintf(err, errlen, "monodromy needs a valid loop and T > 0");
        return -1;
    }
    mono m;
    int rc = mono_create(&m, s, x0, T, o, err, errlen);
    if (!rc) {
        mono_loop(&m, st, err, errlen);
        if (st->status == DYN_SIM_OK && o->section && !m.on_section)
            st->status = DYN_SIM_LIMIT; /* no return to the section by 1.5 T */
        if (st->status == DYN_SIM_OK && !m.sens_read && !m.ark &&
            CVodeGetSens(m.cv, &m.t, m.yS) < 0)
            st->status = DYN_SIM_SOLVER_ERROR;
        mono_harvest(&m, M, x_end, st);
    }
    mono_free(&m);
    return rc;
}

/* The state (plant and controller) at T from x0 by the simulator itself. */
static int end_state(const dyn_sim_setup *s, const double *x0, double T, double *x_end, char *err,
                     size_t errlen)
{
    dyn_sim_setup c = *s;
    memcpy(c.ctrl_x0, x0 + 4, (size_t)s->n_ctrl * sizeof *x0);
    dyn_sim_stats st;
    if (dyn_simulate(&c, x0, T, NULL, &st, err, errlen))
        return -1;
    if (st.status != DYN_SIM_OK) {
        snprintf(err, errlen, "simulation ended with %s", dyn_sim_status_text(st.status));
        return -1;
    }
    memcpy(x_end, st.x_end, 4 * sizeof *x_end);
    memcpy(x_end + 4, st.xc_end, (size_t)s->n_ctrl * sizeof *x_end);
    return 0;
}

int dyn_monodromy_fd(const dyn_sim_setup *s, const double *x0, double T, double h, double *M,
                     char *err, size_t errlen)
{
    int n = 4 + s->n_ctrl;
    for (int k = 0; k < n; k++) {
        double xp[DYN_SIM_NX], xm[DYN_SIM_NX], ep[DYN_SIM_NX], em[DYN_SIM_NX];
        memcpy(xp, x0, (size_t)n * sizeof *x0);
        memcpy(xm, x0, (size_t)n * sizeof *x0);
        double d = h * (1.0 + fabs(x0[k]));
        xp[k] += d;
        xm[k] -= d;
        if (end_state(s, xp, T, ep, err, errlen) || end_state(s, xm, T, em, err, errlen))
            return -1;
        for (int r = 0; r < n; r++)
            M[r * n + k] = (ep[r] - em[r]) / (2.0 * d);
    }
    return 0;
}

int dyn_eigenvalues(int n, const double *A, double *re, double *im)
{
    double a[DYN_SIM_NX * DYN_SIM_NX], work[16 * DYN_SIM_NX], vl[1], vr[1];
    if (n < 1 || n > DYN_SIM_NX)
        return -1;
    /* dgeev takes column-major storage: the transpose has the same eigenvalues. */
    memcpy(a, A, (size_t)(n * n) * sizeof *a);
    int lwork = 16 * DYN_SIM_NX, one = 1, info = 0;
    dgeev_("N", "N", &n, a, &n, re, im, vl, &one, vr, &one, work, &lwork, &info);
    return info == 0 ? 0 : -1;
}
