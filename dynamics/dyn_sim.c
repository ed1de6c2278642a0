#include "dyn_sim.h"

#include <cvode/cvode.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

enum { REGION_FLIGHT, REGION_SPRING, REGION_SATURATED };
enum { ROOT_V = 0, ROOT_XC = 2, ROOT_XS = 6, ROOT_GAIT = 10, ROOT_CTRL = 11, N_ROOTS = 12 };
enum { NX_MAX = 4 + DYN_SIM_MAX_CTRL };

typedef struct {
    const dyn_sim_setup *s;
    const dyn_contact *k;
    int n;          /* 4 + n_ctrl */
    int contact[2]; /* c(q_i') held between events */
    int region[2];
    int has_sat; /* saturation boundary distinct from the contact boundary */
    int dist_on; /* disturbance torque applied, held between breakpoints */
} sim_ctx;

/* Exact contact torque (2) and d tau / dq with the mode held. */
static void held_torque(const sim_ctx *c, int i, double q, double *tau, double *dtau)
{
    const dyn_contact *k = c->k;
    *tau = *dtau = 0.0;
    if (k->type == DYN_GAIT_FREE || !c->contact[i] || c->region[i] == REGION_FLIGHT)
        return;
    double l = k->leg_length, sq = sin(q), cq = cos(q);
    if (c->region[i] == REGION_SATURATED) {
        *tau = l * sq * k->F_max;
        *dtau = l * cq * k->F_max;
        return;
    }
    double h = 2.0 * sin(0.5 * q) * sin(0.5 * q);
    double phi = k->gamma * l * (k->eps - h), dphi = -k->gamma * l * sq;
    *tau = l * sq * phi;
    *dtau = l * (cq * phi + sq * dphi);
}

/* Total applied torque: feedback plus the disturbance, with the feedback's Jacobians. */
static void applied(const sim_ctx *c, double t, const double *x, double u[2], double du[2][4],
                    double *du_c)
{
    const dyn_sim_setup *s = c->s;
    u[0] = u[1] = 0.0;
    memset(du, 0, 8 * sizeof(double));
    if (du_c)
        memset(du_c, 0, 2 * (size_t)s->n_ctrl * sizeof(double));
    if (s->feedback)
        s->feedback(s->feedback_ctx, t, x, x + 4, u, du, s->n_ctrl ? du_c : NULL);
    if (c->dist_on)
        for (int i = 0; i < 2; i++)
            u[i] += s->dist_u[i];
}

/* Right-hand side of plant and controller, and its Jacobian (n x n, row-major) if J. */
static void plant(const sim_ctx *c, double t, const double *x, double *f, double *J)
{
    const dyn_sim_setup *s = c->s;
    const dyn_model *m = s->model;
    int n = c->n, nc = s->n_ctrl;
    double u[2], du[2][4], du_c[2 * DYN_SIM_MAX_CTRL];
    applied(c, t, x, u, du, du_c);
    double tau[2], dtau[2];
    for (int i = 0; i < 2; i++)
        held_torque(c, i, x[i], &tau[i], &dtau[i]);
    dyn_model_field(m, x, tau, u, f);
    double cjac[DYN_SIM_MAX_CTRL * NX_MAX];
    if (nc)
        s->ctrl(s->feedback_ctx, t, x, x + 4, f + 4, J ? cjac : NULL);
    if (!J)
        return;
    /* The plant's own Jacobian, then the chain rule through the feedback u(x, xc). */
    const double zero[2] = {0.0, 0.0};
    double f_x[4][4], f_u[4][2];
    dyn_model_field_jac(m, dtau, zero, f_x, f_u);
    memset(J, 0, (size_t)(n * n) * sizeof(double));
    for (int r = 0; r < 4; r++) {
        for (int k = 0; k < n; k++) {
            double v = k < 4 ? f_x[r][k] : 0.0;
            for (int j = 0; j < 2; j++)
                v += f_u[r][j] * (k < 4 ? du[j][k] : du_c[j * nc + (k - 4)]);
            J[r * n + k] = v;
        }
    }
    for (int r = 0; r < nc; r++)
        memcpy(J + (4 + r) * n, cjac + r * n, (size_t)n * sizeof(double));
}

static int cb_rhs(realtype t, N_Vector y, N_Vector ydot, void *ud)
{
    plant(ud, t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot), NULL);
    return 0;
}

static int cb_jac(realtype t, N_Vector y, N_Vector fy, SUNMatrix Jm, void *ud, N_Vector t1,
                  N_Vector t2, N_Vector t3)
{
    (void)fy;
    (void)t1;
    (void)t2;
    (void)t3;
    const sim_ctx *c = ud;
    int n = c->n;
    double f[NX_MAX], J[NX_MAX * NX_MAX];
    plant(c, t, N_VGetArrayPointer(y), f, J);
    for (int i = 0; i < n; i++)
        for (int k = 0; k < n; k++)
            SM_ELEMENT_D(Jm, i, k) = J[i * n + k];
    return 0;
}

static void roots(const sim_ctx *c, const double *x, double *g)
{
    const dyn_contact *k = c->k;
    int contact = k->type != DYN_GAIT_FREE;
    for (int i = 0; i < 2; i++) {
        g[ROOT_V + i] = x[2 + i];
        g[ROOT_XC + 2 * i] = contact ? x[i] - k->x_contact : 1.0;
        g[ROOT_XC + 2 * i + 1] = contact ? x[i] + k->x_contact : 1.0;
        g[ROOT_XS + 2 * i] = c->has_sat ? x[i] - k->x_sat : 1.0;
        g[ROOT_XS + 2 * i + 1] = c->has_sat ? x[i] + k->x_sat : 1.0;
    }
    g[ROOT_GAIT] = x[0] - x[1];
    g[ROOT_CTRL] = c->s->ctrl_root ? c->s->ctrl_root(c->s->feedback_ctx, x, x + 4) : 1.0;
}

static int cb_roots(realtype t, N_Vector y, realtype *g, void *ud)
{
    (void)t;
    roots(ud, N_VGetArrayPointer(y), g);
    return 0;
}

static int region_of(const sim_ctx *c, double q)
{
    const dyn_contact *k = c->k;
    double a = fabs(q);
    if (k->type == DYN_GAIT_FREE || a >= k->x_contact)
        return REGION_FLIGHT;
    if (k->x_sat > 0.0 && a < k->x_sat)
        return REGION_SATURATED;
    return REGION_SPRING;
}

/* Mode after an event: from the state, except that a leg on a boundary takes the side
 * its root function is crossing to. */
static void update_modes(sim_ctx *c, const double *x, const int *found)
{
    const dyn_contact *k = c->k;
    int inside = k->x_sat >= k->x_contact ? REGION_SATURATED : REGION_SPRING;
    for (int i = 0; i < 2; i++) {
        c->contact[i] = x[2 + i] < 0.0;
        c->region[i] = region_of(c, x[i]);
        if (!found)
            continue;
        if (found[ROOT_V + i])
            c->contact[i] = found[ROOT_V + i] < 0;
        if (found[ROOT_XC + 2 * i])
            c->region[i] = found[ROOT_XC + 2 * i] > 0 ? REGION_FLIGHT : inside;
        if (found[ROOT_XC + 2 * i + 1])
            c->region[i] = found[ROOT_XC + 2 * i + 1] > 0 ? inside : REGION_FLIGHT;
        if (found[ROOT_XS + 2 * i])
            c->region[i] = found[ROOT_XS + 2 * i] > 0 ? REGION_SPRING : REGION_SATURATED;
        if (found[ROOT_XS + 2 * i + 1])
            c->region[i] = found[ROOT_XS + 2 * i + 1] > 0 ? REGION_SATURATED : REGION_SPRING;
    }
}

/* Sliding mode of leg i at q_i' = 0: contact on pushes it forward, contact off back. */
static int sticks(sim_ctx *c, double t, const double *x, int i)
{
    int save = c->contact[i];
    double f[NX_MAX];
    c->contact[i] = 1;
    plant(c, t, x, f, NULL);
    double a_on = f[2 + i];
    c->contact[i] = 0;
    plant(c, t, x, f, NULL);
    double a_off = f[2 + i];
    c->contact[i] = save;
    return a_on > 0.0 && a_off < 0.0;
}

static int push(double **v, int *n, int *cap, double x)
{
    if (*n == *cap) {
        int nc = *cap ? 2 * *cap : 64;
        double *nv = realloc(*v, (size_t)nc * sizeof *nv);
        if (!nv)
            return -1;
        *v = nv;
        *cap = nc;
    }
    (*v)[(*n)++] = x;
    return 0;
}

void dyn_sim_log_free(dyn_sim_log *log)
{
    free(log->crossings);
    free(log->turn_q1);
    memset(log, 0, sizeof *log);
}

/* One checking helper for every SUNDIALS return code, as in the SUNDIALS examples. */
static int check(int flag, const char *what, char *err, size_t errlen)
{
    if (flag >= 0)
        return 0;
    snprintf(err, errlen, "%s failed with flag %d", what, flag);
    return -1;
}

/* CVodeReInit resets the counters: add them up before each re-initialisation. */
static void accumulate(void *mem, dyn_sim_stats *st)
{
    long steps = 0, rhs = 0, jac = 0;
    CVodeGetNumSteps(mem, &steps);
    CVodeGetNumRhsEvals(mem, &rhs);
    CVodeGetNumJacEvals(mem, &jac);
    st->steps += steps;
    st->rhs_evals += rhs;
    st->jac_evals += jac;
}

/* Dense output at the sample times in (t0, t1] of the step just taken (t0 < 0: include 0). */
static void emit_samples(const sim_ctx *c, void *mem, N_Vector tmp, double t1, double *next)
{
    const dyn_sim_setup *s = c->s;
    if (!s->on_sample || !(s->sample_dt > 0.0))
        return;
    double *v = N_VGetArrayPointer(tmp);
    while (*next <= t1 * (1.0 + 1e-14)) {
        if (CVodeGetDky(mem, fmin(*next, t1), 0, tmp) < 0)
            return;
        double u[2], du[2][4], du_c[2 * DYN_SIM_MAX_CTRL];
        applied(c, *next, v, u, du, du_c);
        s->on_sample(s->feedback_ctx, *next, v, v + 4, u);
        *next += s->sample_dt;
    }
}

int dyn_simulate(const dyn_sim_setup *s, const double x0[4], double t_end, dyn_sim_log *log,
                 dyn_sim_stats *st, char *err, size_t errlen)
{
    memset(st, 0, sizeof *st);
    if (s->n_ctrl < 0 || s->n_ctrl > DYN_SIM_MAX_CTRL || (s->n_ctrl && !s->ctrl)) {
        snprintf(err, errlen, "bad controller state count %d", s->n_ctrl);
        return -1;
    }
    sim_ctx c = {.s = s, .k = s->contact, .n = 4 + s->n_ctrl};
    c.has_sat = c.k->type != DYN_GAIT_FREE && c.k->x_sat > 0.0 && c.k->x_sat < c.k->x_contact;
    update_modes(&c, x0, NULL);
    /* Breakpoints of the disturbance, in order. */
    double bp[2];
    int n_bp = 0, next_bp = 0;
    if (s->dist_t1 > s->dist_t0 && s->dist_t0 >= 0.0) {
        if (s->dist_t0 > 0.0)
            bp[n_bp++] = s->dist_t0;
        else
            c.dist_on = 1;
        bp[n_bp++] = s->dist_t1;
    }
    SUNContext sunctx = NULL;
    if (check(SUNContext_Create(NULL, &sunctx), "SUNContext_Create", err, errlen))
        return -1;
    N_Vector y = N_VNew_Serial(c.n, sunctx), tmp = N_VNew_Serial(c.n, sunctx);
    SUNMatrix A = SUNDenseMatrix(c.n, c.n, sunctx);
    SUNLinearSolver LS = y && A ? SUNLinSol_Dense(y, A, sunctx) : NULL;
    void *mem = CVodeCreate(CV_BDF, sunctx);
    int fail = !y || !tmp || !A || !LS || !mem;
    if (fail)
        snprintf(err, errlen, "cannot allocate the CVODE solver");
    double *yv = y ? N_VGetArrayPointer(y) : NULL;
    double t_stop = n_bp ? fmin(bp[0], t_end) : t_end;
    if (!fail) {
        memcpy(yv, x0, 4 * sizeof *yv);
        memcpy(yv + 4, s->ctrl_x0, (size_t)s->n_ctrl * sizeof *yv);
        fail = check(CVodeInit(mem, cb_rhs, 0.0, y), "CVodeInit", err, errlen) ||
               check(CVodeSStolerances(mem, s->rtol, s->atol), "CVodeSStolerances", err, errlen) ||
               check(CVodeSetUserData(mem, &c), "CVodeSetUserData", err, errlen) ||
               check(CVodeSetLinearSolver(mem, LS, A), "CVodeSetLinearSolver", err, errlen) ||
               check(CVodeSetJacFn(mem, cb_jac), "CVodeSetJacFn", err, errlen) ||
               check(CVodeRootInit(mem, N_ROOTS, cb_roots), "CVodeRootInit", err, errlen) ||
               check(CVodeSetNoInactiveRootWarn(mem), "CVodeSetNoInactiveRootWarn", err, errlen) ||
               check(CVodeSetStopTime(mem, t_stop), "CVodeSetStopTime", err, errlen) ||
               check(CVodeSetMaxNumSteps(mem, 100000), "CVodeSetMaxNumSteps", err, errlen);
    }
    double t = 0.0, g_prev[N_ROOTS], g_now[N_ROOTS], next_sample = 0.0;
    st->status = DYN_SIM_OK;
    long quick_events = 0;
    double t_last_event = -1.0;
    if (!fail) {
        roots(&c, yv, g_prev);
        if (s->on_sample && s->sample_dt > 0.0) {
            double u[2], du[2][4], du_c[2 * DYN_SIM_MAX_CTRL];
            applied(&c, 0.0, yv, u, du, du_c);
            s->on_sample(s->feedback_ctx, 0.0, yv, yv + 4, u);
            next_sample = s->sample_dt;
        }
    }
    long n_steps = 0, max_steps = s->max_steps > 0 ? s->max_steps : 5000000;
    while (!fail && t < t_end) {
        if (++n_steps > max_steps) {
            st->status = DYN_SIM_LIMIT;
            snprintf(err, errlen, "more than %ld steps by t = %g s", max_steps, t);
            break;
        }
        int flag = CVode(mem, t_end, y, &t, CV_ONE_STEP);
        if (flag < 0) {
            st->status = DYN_SIM_SOLVER_ERROR;
            snprintf(err, errlen, "CVode failed with flag %d at t = %g", flag, t);
            break;
        }
        emit_samples(&c, mem, tmp, t, &next_sample);
        roots(&c, yv, g_now);
        if (flag == CV_TSTOP_RETURN && next_bp < n_bp && t >= bp[next_bp]) {
            /* A breakpoint of the disturbance: switch it and start afresh. */
            c.dist_on = !c.dist_on;
            next_bp++;
            accumulate(mem, st);
            t_stop = next_bp < n_bp ? fmin(bp[next_bp], t_end) : t_end;
            if (check(CVodeReInit(mem, t, y), "CVodeReInit", err, errlen) ||
                check(CVodeSetStopTime(mem, t_stop), "CVodeSetStopTime", err, errlen)) {
                st->status = DYN_SIM_SOLVER_ERROR;
                break;
            }
            roots(&c, yv, g_prev);
            continue;
        }
        if (flag != CV_ROOT_RETURN) {
            /* A contact root that changed sign inside a step would be a straddled kink. */
            for (int r = 0; r < ROOT_GAIT; r++)
                if (g_prev[r] * g_now[r] < 0.0)
                    st->max_straddle = fmax(st->max_straddle, fabs(g_now[r]));
            memcpy(g_prev, g_now, sizeof g_now);
            continue;
        }
        int found[N_ROOTS];
        CVodeGetRootInfo(mem, found);
        st->events++;
        if (log && found[ROOT_GAIT] > 0)
            push(&log->crossings, &log->n_crossings, &log->cap_crossings, t);
        if (log && found[ROOT_V])
            push(&log->turn_q1, &log->n_turns, &log->cap_turns, yv[0]);
        int restart = 0;
        if (found[ROOT_CTRL] && s->on_ctrl_root) {
            s->on_ctrl_root(s->feedback_ctx, t, yv, yv + 4, found[ROOT_CTRL]);
            restart = 1; /* the feedback may have jumped */
        }
        int contact_event = 0;
        if (c.k->type != DYN_GAIT_FREE)
            for (int r = 0; r < ROOT_GAIT; r++)
                contact_event |= found[r] != 0;
        if (contact_event) {
            update_modes(&c, yv, found);
            for (int i = 0; i < 2; i++)
                if (found[ROOT_V + i] && sticks(&c, t, yv, i))
                    st->status = DYN_SIM_SLIDING;
            /* Events piling up at one instant are a sliding mode the test above missed. */
            quick_events = (t - t_last_event < 1e-9) ? quick_events + 1 : 0;
            t_last_event = t;
            if (quick_events > 50)
                st->status = DYN_SIM_SLIDING;
            restart = 1;
        }
        if (st->status != DYN_SIM_OK)
            break;
        if (s->max_events > 0 && st->events > s->max_events) {
            st->status = DYN_SIM_LIMIT;
            break;
        }
        if (!restart) {
            memcpy(g_prev, g_now, sizeof g_now);
            continue;
        }
        accumulate(mem, st);
        if (check(CVodeReInit(mem, t, y), "CVodeReInit", err, errlen)) {
            st->status = DYN_SIM_SOLVER_ERROR;
            break;
        }
        roots(&c, yv, g_prev);
    }
    st->t_end = t;
    if (yv) {
        memcpy(st->x_end, yv, 4 * sizeof *yv);
        memcpy(st->xc_end, yv + 4, (size_t)s->n_ctrl * sizeof *yv);
    }
    if (mem)
        accumulate(mem, st);
    CVodeFree(&mem);
    if (LS)
        SUNLinSolFree(LS);
    if (A)
        SUNMatDestroy(A);
    if (tmp)
        N_VDestroy(tmp);
    if (y)
        N_VDestroy(y);
    SUNContext_Free(&sunctx);
    return fail ? -1 : 0;
}

/* The gait-mode coordinate is eta = z' J q / (z' J z); J z is also the direction of a
 * torque along the mode. Returns z' J z. */
static double gait_direction(const dyn_model *m, const double z[2], double Jz[2])
{
    Jz[0] = m->J[0][0] * z[0] + m->J[0][1] * z[1];
    Jz[1] = m->J[1][0] * z[0] + m->J[1][1] * z[1];
    return z[0] * Jz[0] + z[1] * Jz[1];
}

void dyn_gait_coordinate(const dyn_model *m, const double z[2], const double x[4], double *eta,
                         double *deta)
{
    double Jz[2], zJz = gait_direction(m, z, Jz);
    *eta = (Jz[0] * x[0] + Jz[1] * x[1]) / zJz;
    *deta = (Jz[0] * x[2] + Jz[1] * x[3]) / zJz;
}

void dyn_natural_feedback(void *ctx, double t, const double x[4], const double *xc, double u[2],
                          double du_dx[2][4], double *du_dxc)
{
    (void)t;
    (void)xc;
    (void)du_dxc;
    const dyn_natural_fb *fb = ctx;
    double Jz[2], zJz = gait_direction(fb->model, fb->z, Jz);
    double w[2] = {Jz[0] / zJz, Jz[1] / zJz};
    double deta = w[0] * x[2] + w[1] * x[3], g = fb->model->mu + fb->kappa;
    for (int i = 0; i < 2; i++) {
        u[i] = Jz[i] * g * deta;
        for (int k = 0; k < 2; k++) {
            du_dx[i][k] = 0.0;
            du_dx[i][2 + k] = Jz[i] * g * w[k];
        }
    }
}

double dyn_natural_root(void *ctx, const double x[4], const double *xc)
{
    (void)xc;
    const dyn_natural_fb *fb = ctx;
    double eta, deta;
    dyn_gait_coordinate(fb->model, fb->z, x, &eta, &deta);
    return deta;
}

void dyn_natural_turn(void *ctx, double t, const double x[4], const double *xc, int dir)
{
    (void)t;
    (void)xc;
    (void)dir;
    dyn_natural_fb *fb = ctx;
    double eta, deta;
    dyn_gait_coordinate(fb->model, fb->z, x, &eta, &deta);
    double e = (fb->alpha - fabs(eta)) / fb->alpha;
    fb->kappa_i += fb->gain_i * e;
    fb->kappa = fb->kappa_i + fb->gain_p * e;
    push(&fb->turn_eta, &fb->n_turn_eta, &fb->cap_turn_eta, fabs(eta));
}

dyn_sim_status dyn_measure_omega_nl(const dyn_model *m, const dyn_contact *c, const double mode[2],
                                    double omega0, int cycles, double *omega_nl, double *amp_nl,
                                    double *spread, dyn_sim_stats *stats)
{
    *omega_nl = *amp_nl = *spread = NAN;
    dyn_natural_fb fb = {.model = m,
                         .z = {1.0, mode[1] / mode[0]},
                         .alpha = c->alpha,
                         .gain_p = 2.0,
                         .gain_i = 0.3,
                         .kappa = 1.0};
    dyn_sim_setup s = {.model = m,
                       .contact = c,
                       .feedback = dyn_natural_feedback,
                       .feedback_ctx = &fb,
                       .ctrl_root = dyn_natural_root,
                       .on_ctrl_root = dyn_natural_turn,
                       .rtol = 1e-10,
                       .atol = 1e-12,
                       .max_events = 200000};
    /* From half the amplitude, beyond a jogging contact patch (a leg at rest inside it can
     * stick: a sliding mode); growth to alpha takes about ln(2) / (gain / 2) s. */
    double x0[4] = {0.5 * c->alpha * fb.z[0], 0.5 * c->alpha * fb.z[1], 0.0, 0.0};
    double T0 = 2.0 * M_PI / omega0;
    /* Then on in chunks until the measured cycles are one periodic orbit: near the edge of
     * stability (a walking gait with a large F_w) the in-phase mode, damped only by mu,
     * can take minutes to die out. */
    double chunk = fmax(20.0, (cycles + 2) * T0), t_first = 40.0 + (cycles + 2) * T0;
    long steps = 0, rhs = 0, jac = 0, events = 0;
    double t_total = 0.0, straddle = 0.0;
    for (int k = 0; k < 12; k++) {
        dyn_sim_log log = {0};
        char err[200];
        fb.n_turn_eta = 0;
        if (dyn_simulate(&s, x0, k ? chunk : t_first, &log, stats, err, sizeof err)) {
            free(fb.turn_eta);
            dyn_sim_log_free(&log);
            return DYN_SIM_SOLVER_ERROR;
        }
        steps += stats->steps;
        rhs += stats->rhs_evals;
        jac += stats->jac_evals;
        events += stats->events;
        t_total += stats->t_end;
        straddle = fmax(straddle, stats->max_straddle);
        memcpy(x0, stats->x_end, sizeof x0);
        if (stats->status != DYN_SIM_OK || log.n_crossings <= cycles) {
            dyn_sim_log_free(&log);
            break;
        }
        int last = log.n_crossings - 1;
        double T = (log.crossings[last] - log.crossings[last - cycles]) / cycles;
        *omega_nl = 2.0 * M_PI / T;
        /* Mean gait-mode amplitude over the turning points of the measured cycles. */
        double amp = 0.0;
        int k0 = fb.n_turn_eta > 2 * cycles ? fb.n_turn_eta - 2 * cycles : 0;
        for (int j = k0; j < fb.n_turn_eta; j++)
            amp += fb.turn_eta[j];
        *amp_nl = fb.n_turn_eta > k0 ? amp / (fb.n_turn_eta - k0) : NAN;
        /* How far the measured cycles are from one periodic orbit. */
        double d = 0.0;
        for (int j = last - cycles; j < last; j++)
            d = fmax(d, fabs(log.crossings[j + 1] - log.crossings[j] - T) / T);
        for (int j = k0; j < fb.n_turn_eta; j++)
            d = fmax(d, fabs(fb.turn_eta[j] - *amp_nl) / c->alpha);
        *spread = d;
        dyn_sim_log_free(&log);
        if (d < 1e-3)
            break;
    }
    stats->steps = steps;
    stats->rhs_evals = rhs;
    stats->jac_evals = jac;
    stats->events = events;
    stats->t_end = t_total;
    stats->max_straddle = straddle;
    free(fb.turn_eta);
    return stats->status;
}
