#include "dyn_track.h"
#include "dyn_track_sampled_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { XC_PSI, XC_OMEGA, N_XC };

typedef dyn_track_loop track_ctx;

typedef dyn_track_ref_cache ref_cache;

static void cached_ref(void *ctx, double psi, double x_ref[4], double u_ff[2], double a_ref[2])
{
    ref_cache *rc = ctx;
    if (!rc->valid || psi != rc->psi || rc->half != rc->half_at) {
        if (rc->ref_half)
            rc->ref_half(rc->ctx, psi, rc->half, rc->x, rc->u, rc->a);
        else
            rc->ref(rc->ctx, psi, rc->x, rc->u, rc->a);
        rc->psi = psi;
        rc->half_at = rc->half;
        rc->valid = 1;
    }
    memcpy(x_ref, rc->x, sizeof rc->x);
    memcpy(u_ff, rc->u, sizeof rc->u);
    if (a_ref)
        memcpy(a_ref, rc->a, sizeof rc->a);
}

void dyn_tracker_defaults(dyn_tracker *tr, const dyn_model *design, const double z[2],
                          double omega_ref, double alpha)
{
    memset(tr, 0, sizeof *tr);
    tr->design = design;
    tr->z[0] = z[0];
    tr->z[1] = z[1];
    tr->omega_ref = omega_ref;
    /* The PD holds the plant on the reference, so the phase lead sees a frequency error only
     * through the plant's small lag: adapting by the lead alone is slow, and on a plant that
     * differs from the design it settles where the lag vanishes, not where the torque is
     * least. So the frequency mostly follows the effort's slope (the gait is optimal where
     * that slope is zero), a weak lead term kept. Far from the gait either drive is large:
     * hence the bound on the rate. A weaker PD lets a walking gait drift into an asymmetric
     * orbit or a leg stick (delta = 1). */
    tr->kp = 400.0;
    tr->kd = 55.0;
    tr->k_phase = 2.0;
    tr->k_freq = 5.0;
    tr->k_effort = 2.0;
    tr->freq_rate_max = 0.05 * omega_ref * omega_ref;
    tr->amp_floor = 0.05 * alpha;
}

/* The played-back gait at psi. Its torque jumps at psi = k pi (the step meets its mirror),
 * and a restart there (the controller's root, dyn_track_ref_root) lands within the root
 * finder's tolerance on either side: just below k pi the gait is taken from past the jump,
 * so that the first step after the restart never straddles it (BDF's error test fails). */
static void ref_at(const dyn_tracker *tr, double psi, double x_ref[4], double u_ff[2],
                   double a_ref[2])
{
    const double band = 1e-10; /* rad, well above the root's tolerance, below the saltation's
                                * 1e-9 offsets (dyn_monodromy.c) */
    double k = ceil(psi / M_PI);
    if (k * M_PI - psi < band)
        psi = k * M_PI + band;
    tr->ref(tr->ref_ctx, psi, x_ref, u_ff, a_ref);
}

/* The gait coordinate (eta, eta') of x, along the loop's J z. */
static void gait_coordinate(const track_ctx *c, const double x[4], double *eta, double *deta)
{
    dyn_gait_coordinate_along(c->Jz, c->zJz, x, eta, deta);
}

/* Feed-forward plus PD on the reference (x_ref, u_ff) played at rate omega_c / omega_ref. */
static void pd_torque(const dyn_tracker *tr, const double xr[4], const double uff[2], double rate,
                      const double x[4], double u[2])
{
    for (int i = 0; i < 2; i++)
        u[i] = uff[i] + tr->kp * (xr[i] - x[i]) + tr->kd * (rate * xr[2 + i] - x[2 + i]);
}

static void track_torque(const dyn_tracker *tr, const double x[4], double psi, double omega_c,
                         double u[2])
{
    double xr[4], uff[2];
    ref_at(tr, psi, xr, uff, NULL);
    pd_torque(tr, xr, uff, omega_c / tr->omega_ref, x, u);
}

/* d u / d omega_c of the torque that holds the design model on the reference played at
 * omega_c, J q'' + mu J q' + (K + G) q - Tc along q(omega_c t / omega_ref) (the contact
 * torque depends on the velocity's sign only): the way the frequency moves the effort. */
static void effort_direction(const dyn_tracker *tr, const double xr[4], const double ar[2],
                             double omega_c, double g[2])
{
    double d[2], w = tr->omega_ref;
    for (int i = 0; i < 2; i++)
        d[i] = 2.0 * omega_c * ar[i] / (w * w) + tr->design->mu * xr[2 + i] / w;
    for (int i = 0; i < 2; i++)
        g[i] = tr->design->J[i][0] * d[0] + tr->design->J[i][1] * d[1];
}

/* Mean |du/d omega|^2 over the reference at its own frequency: the effort's Gauss-Newton
 * curvature in omega_c (over two). */
double dyn_track_effort_norm(const dyn_tracker *tr)
{
    enum { N = 256 };
    double s = 0.0, g[2], xr[4], uff[2], ar[2];
    for (int k = 0; k < N; k++) {
        ref_at(tr, 2.0 * M_PI * (k + 0.5) / N, xr, uff, ar);
        effort_direction(tr, xr, ar, tr->omega_ref, g);
        s += g[0] * g[0] + g[1] * g[1];
    }
    return s / N;
}

/* What the oscillator's field takes from the reference at (psi, omega_c), the same for
 * every state: its Jacobian's state columns reuse it. */
typedef struct {
    double xr[4], uff[2], ar[2];
    double omega_c, rate;  /* rate = omega_c / omega_ref */
    double rx, ry, nr;     /* the reference's phase-plane point and its radius */
    double g[2], g_ref[2]; /* effort directions at omega_c and omega_ref (k_effort > 0) */
} ref_point;

static void ref_point_at(const track_ctx *c, double psi, double omega_c, ref_point *p)
{
    const dyn_tracker *tr = c->tr;
    double eta_r, deta_r;
    ref_at(tr, psi, p->xr, p->uff, p->ar);
    p->omega_c = omega_c;
    p->rate = omega_c / tr->omega_ref;
    gait_coordinate(c, p->xr, &eta_r, &deta_r);
    p->rx = eta_r;
    p->ry = -deta_r / tr->omega_ref;
    double f2 = tr->amp_floor * tr->amp_floor;
    p->nr = sqrt(p->rx * p->rx + p->ry * p->ry + f2);
    if (tr->k_effort > 0.0) {
        effort_direction(tr, p->xr, p->ar, omega_c, p->g);
        effort_direction(tr, p->xr, p->ar, tr->omega_ref, p->g_ref);
    }
}

/* sin of the phase lead of the measured gait mode over the reference point p: the cross
 * product of the two phase-plane points (eta, -eta'/omega), normalised. */
static double phase_error(const track_ctx *c, const ref_point *p, const double x[4])
{
    double eta, deta, f2 = c->tr->amp_floor * c->tr->amp_floor;
    gait_coordinate(c, x, &eta, &deta);
    double mx = eta, my = -deta / p->omega_c;
    double nm = sqrt(mx * mx + my * my + f2);
    return (my * p->rx - mx * p->ry) / (nm * p->nr);
}

/* The frequency step that would null the effort's slope, from this instant's torque: u .
 * du/d omega over effort_norm, less the same of the reference itself (zero on average, the
 * gait being optimal in its period), so that on the gait the drive is zero at every
 * instant, not only on average over a cycle. */
static double effort_step(const track_ctx *c, const ref_point *p, const double x[4])
{
    double u[2];
    pd_torque(c->tr, p->xr, p->uff, p->rate, x, u);
    return (u[0] * p->g[0] + u[1] * p->g[1] - p->uff[0] * p->g_ref[0] - p->uff[1] * p->g_ref[1]) /
           c->effort_norm;
}

/* What drives omega_c: the phase lead e there (entrainment) and, against it, the effort
 * step. */
static double freq_drive(const track_ctx *c, const ref_point *p, double e, const double x[4])
{
    const dyn_tracker *tr = c->tr;
    double d = tr->k_freq * e;
    if (tr->k_effort > 0.0)
        d -= tr->k_effort * tr->omega_ref / (2.0 * M_PI) * effort_step(c, p, x);
    return d;
}

/* Phase slope from values at psi - h, psi and psi + h: central, or, where they straddle a
 * jump of the played-back feed-forward (psi a multiple of pi), the one-sided difference
 * that does not. */
static double phase_slope(double f_m, double f_0, double f_p, double h)
{
    double fwd = (f_p - f_0) / h, bwd = (f_0 - f_m) / h;
    if (fabs(fwd - bwd) <= 1e-2 * (fabs(fwd) + fabs(bwd)) + 1e-3)
        return 0.5 * (fwd + bwd);
    return fabs(fwd) < fabs(bwd) ? fwd : bwd;
}

static void track_feedback(void *ctx, double t, const double x[4], const double *xc, double u[2],
                           double du_dx[2][4], double *du_dxc)
{
    (void)t;
    const dyn_tracker *tr = ((const track_ctx *)ctx)->tr;
    track_torque(tr, x, xc[XC_PSI], xc[XC_OMEGA], u);
    for (int i = 0; i < 2; i++)
        for (int k = 0; k < 4; k++)
            du_dx[i][k] = (k == i) ? -tr->kp : (k == 2 + i) ? -tr->kd : 0.0;
    if (!du_dxc)
        return;
    /* The reference is smooth by pieces, and its torque jumps where the step meets its
     * mirror. */
    double h = 1e-6, up[2], um[2], xr[4], uff[2];
    track_torque(tr, x, xc[XC_PSI] + h, xc[XC_OMEGA], up);
    track_torque(tr, x, xc[XC_PSI] - h, xc[XC_OMEGA], um);
    ref_at(tr, xc[XC_PSI], xr, uff, NULL);
    for (int i = 0; i < 2; i++) {
        du_dxc[i * N_XC + XC_PSI] = phase_slope(um[i], u[i], up[i], h);
        du_dxc[i * N_XC + XC_OMEGA] = tr->kd * xr[2 + i] / tr->omega_ref;
    }
}

/* omega_c' = drive, bounded smoothly by freq_rate_max (slope 1 at zero drive), and its
 * slope in the drive. */
static double freq_rate(const dyn_tracker *tr, double drive, double *slope)
{
    double w = tr->freq_rate_max;
    if (!(w > 0.0)) {
        *slope = 1.0;
        return drive;
    }
    double th = tanh(drive / w);
    *slope = 1.0 - th * th;
    return w * th;
}

/* Central differences of the phase error e and of the drive d over (x, psi, omega_c) at
 * (x, xc), p the reference point there and d0 its drive; the drive jumps with the
 * feed-forward in psi (phase_slope). */
static void oscillator_slopes(const track_ctx *c, const double x[4], const double *xc,
                              const ref_point *p, double d0, double *de, double *dd)
{
    for (int k = 0; k < 4 + N_XC; k++) {
        double xp[4], xm[4], h = 1e-7;
        ref_point pp, pm;
        const ref_point *rp = p, *rm = p; /* the state's columns: the same reference */
        memcpy(xp, x, sizeof xp);
        memcpy(xm, x, sizeof xm);
        if (k < 4) {
            h *= 1.0 + fabs(x[k]);
            xp[k] += h;
            xm[k] -= h;
        } else if (k == 4 + XC_PSI) {
            ref_point_at(c, xc[XC_PSI] + h, xc[XC_OMEGA], &pp);
            ref_point_at(c, xc[XC_PSI] - h, xc[XC_OMEGA], &pm);
            rp = &pp;
            rm = &pm;
        } else {
            h *= fabs(xc[XC_OMEGA]);
            ref_point_at(c, xc[XC_PSI], xc[XC_OMEGA] + h, &pp);
            ref_point_at(c, xc[XC_PSI], xc[XC_OMEGA] - h, &pm);
            rp = &pp;
            rm = &pm;
        }
        double ep = phase_error(c, rp, xp), em = phase_error(c, rm, xm);
        double dp = freq_drive(c, rp, ep, xp), dm = freq_drive(c, rm, em, xm);
        de[k] = (ep - em) / (2.0 * h);
        dd[k] = k == 4 + XC_PSI ? phase_slope(dm, d0, dp, h) : (dp - dm) / (2.0 * h);
    }
}

/* Adaptive-frequency oscillator: psi' = omega_c + k_phase e, omega_c' = k_freq e - k_effort
 * (omega_ref / 2 pi) (effort step), rate bounded. */
static void track_oscillator(void *ctx, double t, const double x[4], const double *xc, double *dxc,
                             double *jac)
{
    (void)t;
    const track_ctx *c = ctx;
    const dyn_tracker *tr = c->tr;
    ref_point p;
    ref_point_at(c, xc[XC_PSI], xc[XC_OMEGA], &p);
    double e = phase_error(c, &p, x);
    double slope, d0 = freq_drive(c, &p, e, x);
    dxc[XC_PSI] = xc[XC_OMEGA] + tr->k_phase * e;
    dxc[XC_OMEGA] = freq_rate(tr, d0, &slope);
    if (!jac)
        return;
    /* Rows over (x, psi, omega_c). */
    enum { NCOL = 4 + N_XC };
    double de[NCOL], dd[NCOL];
    oscillator_slopes(c, x, xc, &p, d0, de, dd);
    for (int k = 0; k < NCOL; k++) {
        jac[XC_PSI * NCOL + k] = tr->k_phase * de[k] + (k == 4 + XC_OMEGA ? 1.0 : 0.0);
        jac[XC_OMEGA * NCOL + k] = slope * dd[k];
    }
}

static void track_sample(void *ctx, double t, const double x[4], const double *xc,
                         const double u[2], const double sw[2])
{
    const track_ctx *c = ctx;
    dyn_track_run *run = c->run;
    if (run->n_samples == run->cap_samples)
        return;
    double xr[4], uff[2];
    ref_at(c->tr, xc[XC_PSI], xr, uff, NULL);
    double *row = run->samples + (size_t)run->n_samples * DYN_TRACK_COLS;
    row[0] = t;
    memcpy(row + 1, x, 4 * sizeof *x);
    row[5] = u[0];
    row[6] = u[1];
    for (int i = 0; i < 2; i++)
        row[7 + i] = dyn_contact_leg_force(c->contact, x[i], sw[i]);
    row[9] = fmod(xc[XC_PSI], 2.0 * M_PI);
    if (row[9] < 0.0)
        row[9] += 2.0 * M_PI;
    row[10] = xc[XC_OMEGA];
    double e0 = x[0] - xr[0], e1 = x[1] - xr[1];
    run->sq_err[run->n_samples] = e0 * e0 + e1 * e1;
    /* The effort of the actuators (for hip the motor's, SPEC 10.1). */
    run->sq_u[run->n_samples] =
        c->actuation ? dyn_actuation_sq(c->actuation, u) : u[0] * u[0] + u[1] * u[1];
    run->n_samples++;
}

void dyn_track_run_free(dyn_track_run *run)
{
    free(run->samples);
    free(run->sq_err);
    free(run->sq_u);
    free(run->cycle_start);
    free(run->period);
    free(run->err_rms);
    free(run->effort_rms);
    free(run->cycle_state);
    memset(run, 0, sizeof *run);
}

double dyn_track_ref_root(void *ctx, const double x[4], const double *xc)
{
    (void)ctx;
    (void)x;
    return sin(xc[XC_PSI]);
}

void dyn_track_ref_restart(void *ctx, double t, const double x[4], const double *xc, int dir)
{
    (void)t;
    (void)x;
    const track_ctx *c = ctx;
    if (!c->ref_half)
        return;
    /* sin(psi) crossing in direction dir at the multiple b pi: psi moves the way of
     * dir cos(psi), into half cycle b or b - 1. */
    double b = floor(xc[XC_PSI] / M_PI + 0.5);
    *c->ref_half = (long)b - (dir * cos(xc[XC_PSI]) < 0.0 ? 1 : 0);
}

/* The loop of tr on contact, reading the reference through its own cache (a pure memo of
 * ref; ref_half as the cache holds half cycles, from half0). */
static void loop_init(track_ctx *loop, const dyn_tracker *tr, const dyn_contact *contact,
                      dyn_ref_half_fn ref_half, long half0)
{
    *loop = (dyn_track_loop){
        .cached_tr = *tr,
        .cache = {.ref = tr->ref, .ref_half = ref_half, .ctx = tr->ref_ctx, .half = half0},
        .contact = contact,
        .effort_norm = dyn_track_effort_norm(tr),
        .actuation = tr->actuation};
    loop->cached_tr.ref = cached_ref;
    loop->cached_tr.ref_ctx = &loop->cache;
    loop->tr = &loop->cached_tr;
    loop->ref_half = ref_half ? &loop->cache.half : NULL;
    loop->zJz = dyn_gait_direction(tr->design, tr->z, loop->Jz);
}

void dyn_track_setup(const dyn_tracker *tr, const dyn_model *plant, const dyn_contact *contact,
                     dyn_track_loop *loop, dyn_sim_setup *s)
{
    loop_init(loop, tr, contact, NULL, 0);
    *s = (dyn_sim_setup){.model = plant,
                         .contact = contact,
                         .feedback = track_feedback,
                         .feedback_ctx = loop,
                         .actuation = tr->actuation,
                         .n_ctrl = N_XC,
                         .ctrl = track_oscillator,
                         .rtol = 1e-8,
                         .atol = 1e-10,
                         .max_events = 1000000};
}

/* The run's sample arrays, sized up front: the sampler never allocates. */
static int run_alloc(const dyn_track_scenario *sc, dyn_track_run *run, char *err, size_t errlen)
{
    memset(run, 0, sizeof *run);
    if (!(sc->sample_dt > 0.0) || !(sc->t_end > sc->t0)) {
        snprintf(err, errlen, "tracking needs a positive duration and sample spacing");
        return -1;
    }
    run->cap_samples = (int)((sc->t_end - sc->t0) / sc->sample_dt) + 3;
    run->samples = malloc((size_t)run->cap_samples * DYN_TRACK_COLS * sizeof *run->samples);
    run->sq_err = malloc((size_t)run->cap_samples * sizeof *run->sq_err);
    run->sq_u = malloc((size_t)run->cap_samples * sizeof *run->sq_u);
    if (!run->samples || !run->sq_err || !run->sq_u) {
        dyn_track_run_free(run);
        snprintf(err, errlen, "out of memory for %d tracking samples", run->cap_samples);
        return -1;
    }
    return 0;
}

/* The closed loop of scenario sc as a simulation setup (c: its callbacks' context). */
static dyn_sim_setup scenario_setup(const dyn_track_scenario *sc, track_ctx *c, int held_half)
{
    double rtol = sc->rtol > 0.0 ? sc->rtol : DYN_TRACK_RTOL;
    return (dyn_sim_setup){
        .model = sc->plant,
        .contact = sc->contact,
        .feedback = track_feedback,
        .feedback_ctx = c,
        .n_ctrl = N_XC,
        .ctrl = track_oscillator,
        .ctrl_x0 = {sc->psi0, sc->omega0},
        /* A reference by half cycles: held between the events at its jumps. */
        .ctrl_root = held_half ? dyn_track_ref_root : NULL,
        .on_ctrl_root = held_half ? dyn_track_ref_restart : NULL,
        .actuation = c->actuation,
        .dist_t0 = sc->push_t0,
        .dist_t1 = sc->push_t1,
        .dist_u = {sc->push_u[0], sc->push_u[1]},
        .sample_dt = sc->sample_dt,
        .on_sample = track_sample,
        .integrator = sc->integrator,
        .stop = sc->stop,
        .t0 = sc->t0,
        .max_stuck = sc->max_stuck,
        .rtol = rtol,
        .atol = 1e-2 * rtol,
        .max_events = 1000000,
        /* About 1 100 steps a cycle on the built-in gaits (bench): twenty times that is a
         * motion that chatters, not a gait. */
        .max_steps = 20000L * (long)((sc->t_end - sc->t0) / (100.0 * sc->sample_dt) + 1.0)};
}

/* The cycles between increasing crossings of q1 - q2 (the log's) with their period, RMS
 * error and RMS torque; samples are uniform in time, so their mean is the time average. */
static int harvest_cycles(const dyn_sim_log *log, dyn_track_run *run, char *err, size_t errlen)
{
    int nc = log->n_crossings > 1 ? log->n_crossings - 1 : 0;
    run->cycle_start = malloc((size_t)(nc + 1) * sizeof(double));
    run->period = malloc((size_t)(nc + 1) * sizeof(double));
    run->err_rms = malloc((size_t)(nc + 1) * sizeof(double));
    run->effort_rms = malloc((size_t)(nc + 1) * sizeof(double));
    run->cycle_state = malloc((size_t)(nc + 1) * sizeof *run->cycle_state);
    if (!run->cycle_start || !run->period || !run->err_rms || !run->effort_rms ||
        !run->cycle_state) {
        snprintf(err, errlen, "out of memory for %d cycles", nc);
        return -1;
    }
    int j = 0;
    for (int k = 0; k < nc; k++) {
        double a = log->crossings[k], b = log->crossings[k + 1], se = 0.0, su = 0.0;
        int n = 0;
        while (j < run->n_samples && run->samples[(size_t)j * DYN_TRACK_COLS] < a)
            j++;
        for (; j < run->n_samples && run->samples[(size_t)j * DYN_TRACK_COLS] < b; j++, n++) {
            se += run->sq_err[j];
            su += run->sq_u[j];
        }
        run->cycle_start[k] = a;
        memcpy(run->cycle_state[k], log->crossing_x + (size_t)k * DYN_SIM_NX,
               sizeof run->cycle_state[k]);
        run->period[k] = b - a;
        run->err_rms[k] = n ? sqrt(se / n) : NAN;
        run->effort_rms[k] = n ? sqrt(su / n) : NAN;
    }
    run->n_cycles = nc;
    return 0;
}

int dyn_track_simulate(const dyn_tracker *tr, const dyn_track_scenario *sc, dyn_track_run *run,
                       char *err, size_t errlen)
{
    if (run_alloc(sc, run, err, errlen))
        return -1;
    /* Sampled, the phase is the runtime's, which holds no half cycle. */
    dyn_ref_half_fn ref_half = sc->sampling ? NULL : tr->ref_half;
    track_ctx c;
    loop_init(&c, tr, sc->contact, ref_half, (long)floor(sc->psi0 / M_PI));
    c.run = run;
    dyn_sim_setup s = scenario_setup(sc, &c, ref_half != NULL);
    if (sc->sampling && dyn_track_sampled_setup(&c, sc, &s, err, errlen)) {
        dyn_track_run_free(run);
        return -1;
    }
    dyn_sim_log log = {0};
    int st = dyn_simulate(&s, sc->x0, sc->t_end, &log, &run->stats, err, errlen);
    if (st == 0)
        st = harvest_cycles(&log, run, err, errlen);
    dyn_sim_log_free(&log);
    if (st)
        dyn_track_run_free(run);
    return st;
}

int dyn_track_settled_from(const dyn_track_run *run, int from, double err_tol)
{
    int k = run->n_cycles - 1;
    if (k < from || !(run->err_rms[k] < err_tol))
        return -1;
    while (k - 1 >= from && run->err_rms[k - 1] < err_tol)
        k--;
    return k;
}

void dyn_track_tail(const dyn_track_run *run, int n, double *period, double *err_rms,
                    double *effort_rms)
{
    *period = *err_rms = *effort_rms = NAN;
    if (n <= 0 || run->n_cycles < n)
        return;
    double p = 0.0, e = 0.0, u = 0.0;
    for (int k = run->n_cycles - n; k < run->n_cycles; k++) {
        p += run->period[k];
        /* Cycles differ little in length: weight their mean squares by duration. */
        e += run->err_rms[k] * run->err_rms[k] * run->period[k];
        u += run->effort_rms[k] * run->effort_rms[k] * run->period[k];
    }
    *period = p / n;
    *err_rms = sqrt(e / p);
    *effort_rms = sqrt(u / p);
}

void dyn_track_recovery(const dyn_track_run *run, double t_from, double err_tol, double *t_recover,
                        double *err_peak)
{
    double peak2 = 0.0, last_over = t_from, tol2 = err_tol * err_tol;
    int over_at_end = 0;
    for (int k = 0; k < run->n_samples; k++) {
        double t = run->samples[(size_t)k * DYN_TRACK_COLS];
        if (t < t_from)
            continue;
        peak2 = fmax(peak2, run->sq_err[k]);
        over_at_end = run->sq_err[k] >= tol2;
        if (over_at_end)
            last_over = t;
    }
    *err_peak = sqrt(peak2);
    *t_recover = over_at_end ? NAN : last_over - t_from;
}
