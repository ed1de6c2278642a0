/* Monodromy by CVODES forward sensitivities along the event-driven simulation: the
 * contact modes, field, Jacobian and root functions of dyn_sim_modes.c, one sensitivity
 * per initial state (s_k' = J s_k), each carried across an event by the saltation matrix. */
#include "dyn_monodromy.h"

#include <cvodes/cvodes.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "dyn_sim_modes.h"
#include "dyn_sim_sundials.h"

void dgeev_(const char *jobvl, const char *jobvr, const int *n, double *a, const int *lda,
            double *wr, double *wi, double *vl, const int *ldvl, double *vr, const int *ldvr,
            double *work, const int *lwork, int *info);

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
                                   .section = 0};
}

typedef struct {
    dyn_sim_modes modes;
    double J[DYN_SIM_NX * DYN_SIM_NX];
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
        const double *s = N_VGetArrayPointer(yS[k]);
        double *ds = N_VGetArrayPointer(ySdot[k]);
        for (int r = 0; r < n; r++) {
            double v = 0.0;
            for (int j = 0; j < n; j++)
                v += c->J[r * n + j] * s[j];
            ds[r] = v;
        }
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

int dyn_monodromy(const dyn_sim_setup *s, const double *x0, double T,
                  const dyn_monodromy_options *o, double *M, double *x_end, dyn_sim_stats *st,
                  char *err, size_t errlen)
{
    memset(st, 0, sizeof *st);
    if (s->n_ctrl < 0 || s->n_ctrl > DYN_SIM_MAX_CTRL || (s->n_ctrl && !s->ctrl) || !(T > 0.0)) {
        snprintf(err, errlen, "monodromy needs a valid loop and T > 0");
        return -1;
    }
    sens_ctx c;
    double xs[DYN_SIM_NX];
    memcpy(xs, x0, (size_t)(4 + s->n_ctrl) * sizeof *x0);
    dyn_sim_modes_init(&c.modes, s);
    int n = c.modes.n;
    double t_final = o->section ? 1.5 * T : T;
    SUNContext ctx = NULL;
    if (dyn_sun_check(SUNContext_Create(NULL, &ctx), "SUNContext_Create", err, errlen))
        return -1;
    N_Vector y = N_VNew_Serial(n, ctx);
    N_Vector *yS = y ? N_VCloneVectorArray(n, y) : NULL;
    SUNMatrix A = SUNDenseMatrix(n, n, ctx);
    SUNLinearSolver LS = y && A ? SUNLinSol_Dense(y, A, ctx) : NULL;
    void *cv = CVodeCreate(CV_BDF, ctx);
    int rc = 0;
    /* The sensitivities (unit initial states, so of size one) may take a looser tolerance
     * than the state: the state's error sets the orbit's residual, theirs only the
     * monodromy. */
    double tol_s = o->sens_tol > 0.0 ? o->sens_tol : 1.0, atol_s[DYN_SIM_NX];
    for (int k = 0; k < n; k++)
        atol_s[k] = tol_s * o->atol;
    if (!y || !yS || !A || !LS || !cv) {
        snprintf(err, errlen, "cannot allocate the CVODES solver");
        rc = -1;
    }
    if (!rc) {
        dyn_sim_modes_start(&c.modes, 0.0, xs);
        memcpy(N_VGetArrayPointer(y), xs, (size_t)n * sizeof *xs);
        for (int k = 0; k < n; k++) {
            N_VConst(0.0, yS[k]);
            N_VGetArrayPointer(yS[k])[k] = 1.0;
        }
        rc =
            dyn_sun_check(CVodeInit(cv, cb_rhs, 0.0, y), "CVodeInit", err, errlen) ||
            dyn_sun_check(CVodeSStolerances(cv, o->rtol, o->atol), "CVodeSStolerances", err,
                          errlen) ||
            dyn_sun_check(CVodeSetUserData(cv, &c), "CVodeSetUserData", err, errlen) ||
            dyn_sun_check(CVodeSetLinearSolver(cv, LS, A), "CVodeSetLinearSolver", err, errlen) ||
            dyn_sun_check(CVodeSetJacFn(cv, cb_jac), "CVodeSetJacFn", err, errlen) ||
            dyn_sun_check(CVodeRootInit(cv, DYN_N_ROOTS, cb_roots), "CVodeRootInit", err, errlen) ||
            dyn_sun_check(CVodeSetNoInactiveRootWarn(cv), "CVodeSetNoInactiveRootWarn", err,
                          errlen) ||
            dyn_sun_check(CVodeSetStopTime(cv, t_final), "CVodeSetStopTime", err, errlen) ||
            dyn_sun_check(CVodeSetMaxNumSteps(cv, 100000), "CVodeSetMaxNumSteps", err, errlen) ||
            dyn_sun_check(CVodeSensInit(cv, n, CV_STAGGERED, cb_sens, yS), "CVodeSensInit", err,
                          errlen) ||
            dyn_sun_check(CVodeSensSStolerances(cv, tol_s * o->rtol, atol_s),
                          "CVodeSensSStolerances", err, errlen) ||
            dyn_sun_check(CVodeSetSensErrCon(cv, SUNTRUE), "CVodeSetSensErrCon", err, errlen);
    }
    /* The disturbance window's ends: the field jumps in time there (no saltation, the
     * surface t = const does not depend on the state). */
    double bp[2];
    int n_bp = 0, next_bp = 0;
    if (s->dist_t1 > s->dist_t0 && s->dist_t0 >= 0.0) {
        if (s->dist_t0 > 0.0)
            bp[n_bp++] = s->dist_t0;
        else
            c.modes.dist_on = 1;
        bp[n_bp++] = s->dist_t1;
    }
    if (!rc && n_bp && bp[0] < t_final)
        rc = dyn_sun_check(CVodeSetStopTime(cv, bp[0]), "CVodeSetStopTime", err, errlen);
    double t = 0.0, stuck_since[2] = {0.0, 0.0};
    long steps = 0, rhs = 0, jac = 0;
    st->status = DYN_SIM_OK;
    int on_section = 0, sens_read = 0;
    while (!rc && t < t_final && !on_section) {
        if (s->stop && *s->stop) { /* a signal: checked at every event, tens of ms apart */
            st->status = DYN_SIM_STOPPED;
            break;
        }
        int flag = CVode(cv, t_final, y, &t, CV_NORMAL);
        if (flag < 0) {
            st->status = DYN_SIM_SOLVER_ERROR;
            snprintf(err, errlen, "CVODES failed with flag %d at t = %g", flag, t);
            break;
        }
        int found[DYN_N_ROOTS] = {0}, jump = 0;
        if (flag == CV_TSTOP_RETURN && next_bp < n_bp && t >= bp[next_bp] && t < t_final) {
            c.modes.dist_on = !c.modes.dist_on;
            next_bp++;
            double t_stop = next_bp < n_bp && bp[next_bp] < t_final ? bp[next_bp] : t_final;
            if (dyn_sun_check(CVodeSetStopTime(cv, t_stop), "CVodeSetStopTime", err, errlen)) {
                st->status = DYN_SIM_SOLVER_ERROR;
                break;
            }
            jump = 1;
        } else if (flag != CV_ROOT_RETURN) {
            break;
        } else {
            CVodeGetRootInfo(cv, found);
            st->events++;
            jump = dyn_sim_modes_contact_event(&c.modes, found) ||
                   (found[DYN_ROOT_CTRL] && o->ctrl_root_jumps);
            on_section = o->section && found[DYN_ROOT_GAIT] > 0 && t > 0.5 * T;
        }
        if (!jump)
            continue; /* the gait crossing: nothing jumps */
        if (CVodeGetSens(cv, &t, yS) < 0) {
            st->status = DYN_SIM_SOLVER_ERROR;
            break;
        }
        sens_read = on_section; /* the jump below is the last change */
        double *x = N_VGetArrayPointer(y);
        if (found[DYN_ROOT_CTRL] && o->ctrl_root_jumps)
            cross_ctrl_event(&c, t, x, o->saltation, yS);
        const int was[2] = {c.modes.stuck[0], c.modes.stuck[1]};
        cross_event(&c, t, x, found, o->saltation, yS);
        for (int i = 0; i < 2; i++) {
            if (!was[i] && c.modes.stuck[i])
                stuck_since[i] = t;
            else if (was[i] && !c.modes.stuck[i])
                st->stuck_time[i] += t - stuck_since[i];
        }
        if (on_section)
            break;
        long s1 = 0, r1 = 0, j1 = 0;
        CVodeGetNumSteps(cv, &s1);
        CVodeGetNumRhsEvals(cv, &r1);
        CVodeGetNumJacEvals(cv, &j1);
        steps += s1;
        rhs += r1;
        jac += j1;
        if (dyn_sun_check(CVodeReInit(cv, t, y), "CVodeReInit", err, errlen) ||
            dyn_sun_check(CVodeSensReInit(cv, CV_STAGGERED, yS), "CVodeSensReInit", err, errlen)) {
            st->status = DYN_SIM_SOLVER_ERROR;
            break;
        }
    }
    if (!rc && st->status == DYN_SIM_OK && o->section && !on_section)
        st->status = DYN_SIM_LIMIT; /* no return to the section by 1.5 T */
    if (!rc && st->status == DYN_SIM_OK && !sens_read && CVodeGetSens(cv, &t, yS) < 0)
        st->status = DYN_SIM_SOLVER_ERROR;
    if (!rc) {
        const double *x = N_VGetArrayPointer(y);
        for (int k = 0; k < n; k++) {
            const double *sk = N_VGetArrayPointer(yS[k]);
            for (int r = 0; r < n; r++)
                M[r * n + k] = sk[r];
        }
        if (x_end)
            memcpy(x_end, x, (size_t)n * sizeof *x);
        long s1 = 0, r1 = 0, j1 = 0;
        CVodeGetNumSteps(cv, &s1);
        CVodeGetNumRhsEvals(cv, &r1);
        CVodeGetNumJacEvals(cv, &j1);
        st->steps = steps + s1;
        st->rhs_evals = rhs + r1;
        st->jac_evals = jac + j1;
        st->t_end = t;
        for (int i = 0; i < 2; i++)
            if (c.modes.stuck[i])
                st->stuck_time[i] += t - stuck_since[i];
        memcpy(st->x_end, x, 4 * sizeof *x);
        memcpy(st->xc_end, x + 4, (size_t)s->n_ctrl * sizeof *x);
    }
    if (cv)
        CVodeFree(&cv);
    if (LS)
        SUNLinSolFree(LS);
    if (A)
        SUNMatDestroy(A);
    if (yS)
        N_VDestroyVectorArray(yS, n);
    if (y)
        N_VDestroy(y);
    SUNContext_Free(&ctx);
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
