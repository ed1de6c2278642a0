/* The simulation driver: the event loop over one integrator of the table, the contact
 * modes from dyn_sim_modes.c. */
#include "dyn_sim.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dyn_sim_integrator.h"
#include "dyn_sim_modes.h"
#include "dyn_sim_sampler_impl.h"

static const dyn_sim_integrator *const integrators[] = {&dyn_sim_bdf, &dyn_sim_erk};

/* ERKStep: between events the field is smooth and not stiff, and a one-step method restarts
 * at full order (the benchmark's simulation rows). */
const dyn_sim_integrator *dyn_sim_default_integrator(void)
{
    return &dyn_sim_erk;
}

const dyn_sim_integrator *dyn_sim_integrator_named(const char *name)
{
    for (size_t k = 0; k < sizeof integrators / sizeof integrators[0]; k++)
        if (strcmp(integrators[k]->name, name) == 0)
            return integrators[k];
    return NULL;
}

const char *dyn_sim_integrator_name(const dyn_sim_integrator *ig)
{
    return (ig ? ig : dyn_sim_default_integrator())->name;
}

static void cb_field(void *ctx, double t, const double *x, double *f)
{
    dyn_sim_modes_field(ctx, t, x, f, NULL);
}

static void cb_jac(void *ctx, double t, const double *x, double *J)
{
    double f[DYN_SIM_NX];
    dyn_sim_modes_field(ctx, t, x, f, J);
}

static void cb_roots(void *ctx, double t, const double *x, double *g)
{
    dyn_sim_modes_roots(ctx, t, x, g);
}

/* Stuck intervals: opened when a leg sticks, closed (logged, timed) when it leaves. */
static void track_stuck(const dyn_sim_modes *c, const int was[2], double t, double since[2],
                        dyn_sim_log *log, dyn_sim_stats *st)
{
    for (int i = 0; i < 2; i++) {
        if (!was[i] && c->stuck[i])
            since[i] = t;
        if (was[i] && !c->stuck[i]) {
            st->stuck_time[i] += t - since[i];
            if (log) {
                dyn_sim_append(&log->stuck, &log->n_stuck, &log->cap_stuck, i);
                dyn_sim_append(&log->stuck, &log->n_stuck, &log->cap_stuck, since[i]);
                dyn_sim_append(&log->stuck, &log->n_stuck, &log->cap_stuck, t);
            }
        }
    }
}

int dyn_sim_append(double **v, int *n, int *cap, double x)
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
    free(log->crossing_x);
    free(log->stuck);
    memset(log, 0, sizeof *log);
}

const char *dyn_sim_status_text(dyn_sim_status s)
{
    return s == DYN_SIM_OK        ? "ok"
           : s == DYN_SIM_SLIDING ? "sliding"
           : s == DYN_SIM_LIMIT   ? "sim:limit"
           : s == DYN_SIM_STOPPED ? "sim:stopped"
                                  : "sim:solver_error";
}

/* Sample index of time t on the grid of multiples of sample_dt (the first at or after t). */
static long sample_index(double t, double dt)
{
    return (long)ceil(t / dt * (1.0 - 1e-14));
}

/* Dense output at the sample times k sample_dt, from sample k up to the end t1 of the step
 * just taken, before sample k_end. */
static void emit_samples(const dyn_sim_modes *c, const dyn_sim_integrator *ig, void *mem, double t1,
                         long *k, long k_end)
{
    const dyn_sim_setup *s = c->s;
    if (!s->on_sample || !(s->sample_dt > 0.0))
        return;
    double v[DYN_SIM_NX];
    for (double ts = (double)*k * s->sample_dt; *k < k_end && ts <= t1 * (1.0 + 1e-14);
         ts = (double)++*k * s->sample_dt) {
        if (ig->dense(mem, fmin(ts, t1), v) < 0)
            return;
        double u[2], sw[2];
        dyn_sim_modes_torque(c, ts, v, u);
        dyn_sim_modes_switch(c, ts, v, sw);
        s->on_sample(s->feedback_ctx, ts, v, v + 4, u, sw);
    }
}

/* The state at a crossing, padded to DYN_SIM_NX. */
static void log_crossing(dyn_sim_log *log, int n, double t, const double *x)
{
    dyn_sim_append(&log->crossings, &log->n_crossings, &log->cap_crossings, t);
    for (int i = 0; i < DYN_SIM_NX; i++)
        dyn_sim_append(&log->crossing_x, &log->n_crossing_x, &log->cap_crossing_x,
                       i < n ? x[i] : 0.0);
}

/* One simulation as it runs: the setup, the integrator, the modes and clocks, and what it
 * has found so far. */
typedef struct {
    const dyn_sim_setup *s;
    const dyn_sim_integrator *ig;
    void *mem;
    dyn_sim_modes c;
    dyn_sim_sampler sp;
    double t, t_end, x[DYN_SIM_NX];
    double bp[2]; /* breakpoints of the disturbance, in order */
    int n_bp, next_bp;
    double g_prev[DYN_N_ROOTS], since[2];
    long quick_events;
    double t_last_event;
    long next_sample, end_sample; /* of the recorded samples */
    dyn_sim_log *log;
    dyn_sim_stats *st;
    char *err;
    size_t errlen;
} sim_run;

/* The next time no step may pass: a breakpoint, a controller sample or the end. */
static double next_stop(const sim_run *r)
{
    double t = r->next_bp < r->n_bp ? fmin(r->bp[r->next_bp], r->t_end) : r->t_end;
    return fmin(t, dyn_sim_sampler_next(&r->sp));
}

/* The state, modes, clocks and integrator at the start. Returns 0 or -1 (nothing held). */
static int run_begin(sim_run *r, const double x0[4])
{
    const dyn_sim_setup *s = r->s;
    r->ig = s->integrator ? s->integrator : dyn_sim_default_integrator();
    memcpy(r->x, x0, 4 * sizeof *r->x);
    memcpy(r->x + 4, s->ctrl_x0, (size_t)s->n_ctrl * sizeof *r->x);
    dyn_sim_modes_init(&r->c, s);
    r->t = s->t0;
    if (s->dist_t1 > s->dist_t0 && s->dist_t0 >= r->t) {
        if (s->dist_t0 > r->t)
            r->bp[r->n_bp++] = s->dist_t0;
        else
            r->c.dist_on = 1;
        r->bp[r->n_bp++] = s->dist_t1;
    }
    if (dyn_sim_sampler_init(&r->sp, s, r->t, r->x, r->err, r->errlen))
        return -1;
    if (r->sp.on)
        dyn_sim_sampler_fire(&r->sp, r->t); /* the first sample, at the start */
    dyn_sim_modes_start(&r->c, r->t, r->x);
    dyn_sim_system sys = {.n = r->c.n,
                          .n_roots = DYN_N_ROOTS,
                          .ctx = &r->c,
                          .rhs = cb_field,
                          .jac = cb_jac,
                          .roots = cb_roots};
    r->mem = r->ig->alloc(&sys, r->t, r->x, next_stop(r), s->rtol, s->atol, r->err, r->errlen);
    if (!r->mem) {
        dyn_sim_sampler_free(&r->sp);
        return -1;
    }
    r->since[0] = r->since[1] = r->t;
    const int none[2] = {0, 0};
    track_stuck(&r->c, none, r->t, r->since, r->log, r->st);
    r->st->status = DYN_SIM_OK;
    r->t_last_event = -1.0;
    dyn_sim_modes_roots(&r->c, r->t, r->x, r->g_prev);
    /* Samples on the grid of multiples of sample_dt in [t0, t_end), also when resuming at
     * t0 > 0. */
    int sampled = s->on_sample && s->sample_dt > 0.0;
    r->next_sample = sampled ? sample_index(r->t, s->sample_dt) : 0;
    r->end_sample = sampled ? sample_index(r->t_end, s->sample_dt) : 0;
    if (sampled && r->next_sample < r->end_sample &&
        (double)r->next_sample * s->sample_dt <= r->t) {
        double u[2], sw[2];
        dyn_sim_modes_torque(&r->c, r->t, r->x, u);
        dyn_sim_modes_switch(&r->c, r->t, r->x, sw);
        s->on_sample(s->feedback_ctx, r->t, r->x, r->x + 4, u, sw);
        r->next_sample++;
    }
    return 0;
}

/* Restarts the integrator at the current state (the field may have jumped). */
static void restart(sim_run *r)
{
    if (r->ig->reinit(r->mem, r->t, r->x, r->err, r->errlen))
        r->st->status = DYN_SIM_SOLVER_ERROR;
    else
        dyn_sim_modes_roots(&r->c, r->t, r->x, r->g_prev);
}

/* After a step that ended on the stop time: a breakpoint of the disturbance (switch it) or a
 * controller sample (its torque held from here), and the next stop. 1 when it was one. */
static int on_stop(sim_run *r)
{
    int at_bp = r->next_bp < r->n_bp && r->t >= r->bp[r->next_bp];
    int at_sample = r->t >= dyn_sim_sampler_next(&r->sp);
    if (!at_bp && !at_sample)
        return 0;
    if (at_bp) {
        r->c.dist_on = !r->c.dist_on;
        r->next_bp++;
    }
    if (at_sample)
        dyn_sim_sampler_fire(&r->sp, r->t);
    if (r->ig->reinit(r->mem, r->t, r->x, r->err, r->errlen) ||
        r->ig->set_stop(r->mem, next_stop(r), r->err, r->errlen)) {
        r->st->status = DYN_SIM_SOLVER_ERROR;
        return 1;
    }
    dyn_sim_modes_roots(&r->c, r->t, r->x, r->g_prev);
    return 1;
}

/* A step that ended on roots: the crossing and turn logs, the controller's event, the
 * contact modes (chatter is sliding), the event limit; restarts when the field jumped. */
static void on_roots(sim_run *r, const int *found, const double *g_now)
{
    const dyn_sim_setup *s = r->s;
    dyn_sim_stats *st = r->st;
    st->events++;
    if (r->log && found[DYN_ROOT_GAIT] > 0)
        log_crossing(r->log, r->c.n, r->t, r->x);
    if (r->log && found[DYN_ROOT_V] && !r->c.stuck[0])
        dyn_sim_append(&r->log->turn_q1, &r->log->n_turns, &r->log->cap_turns, r->x[0]);
    int jumped = 0;
    if (found[DYN_ROOT_CTRL] && s->on_ctrl_root) {
        s->on_ctrl_root(s->feedback_ctx, r->t, r->x, r->x + 4, found[DYN_ROOT_CTRL]);
        jumped = 1; /* the feedback may have jumped */
    }
    if (dyn_sim_modes_contact_event(&r->c, found)) {
        const int was[2] = {r->c.stuck[0], r->c.stuck[1]};
        dyn_sim_modes_update(&r->c, r->t, r->x, found);
        track_stuck(&r->c, was, r->t, r->since, r->log, st);
        /* Events piling up at one instant: a mode that chatters. */
        r->quick_events = (r->t - r->t_last_event < 1e-9) ? r->quick_events + 1 : 0;
        r->t_last_event = r->t;
        if (r->quick_events > 50)
            st->status = DYN_SIM_SLIDING;
        jumped = 1;
    }
    if (st->status != DYN_SIM_OK)
        return;
    if (s->max_events > 0 && st->events > s->max_events) {
        st->status = DYN_SIM_LIMIT;
        return;
    }
    if (jumped)
        restart(r);
    else
        memcpy(r->g_prev, g_now, sizeof r->g_prev);
}

/* One step of the loop and what it ended on. Returns 0 to go on, 1 when the run ends. */
static int run_step(sim_run *r, long *n_steps, long max_steps)
{
    const dyn_sim_setup *s = r->s;
    dyn_sim_stats *st = r->st;
    if (s->stop && *s->stop) {
        st->status = DYN_SIM_STOPPED;
        return 1;
    }
    if (++*n_steps > max_steps) {
        st->status = DYN_SIM_LIMIT;
        snprintf(r->err, r->errlen, "more than %ld steps by t = %g s", max_steps, r->t);
        return 1;
    }
    int found[DYN_N_ROOTS];
    int flag = r->ig->step(r->mem, r->t_end, &r->t, r->x, found);
    if (flag < 0) {
        st->status = DYN_SIM_SOLVER_ERROR;
        snprintf(st->message, sizeof st->message, "%s", r->ig->message(r->mem));
        snprintf(r->err, r->errlen, "%s step failed with flag %d at t = %g", r->ig->name, flag,
                 r->t);
        return 1;
    }
    emit_samples(&r->c, r->ig, r->mem, r->t, &r->next_sample, r->end_sample);
    dyn_sim_sampler_tap(&r->sp, r->ig, r->mem, r->t);
    double g_now[DYN_N_ROOTS];
    dyn_sim_modes_roots(&r->c, r->t, r->x, g_now);
    for (int i = 0; i < 2; i++) {
        if (r->c.stuck[i] && s->max_stuck > 0.0 && r->t - r->since[i] > s->max_stuck) {
            st->status = DYN_SIM_SLIDING;
            snprintf(r->err, r->errlen, "leg %d stuck since t = %g s", i + 1, r->since[i]);
        }
    }
    if (st->status != DYN_SIM_OK)
        return 1;
    if (flag == DYN_STEP_STOP && on_stop(r))
        return st->status != DYN_SIM_OK;
    if (flag != DYN_STEP_ROOT) {
        /* A contact root that changed sign inside a step would be a straddled kink. */
        for (int k = 0; k < DYN_ROOT_GAIT; k++)
            if (r->g_prev[k] * g_now[k] < 0.0)
                st->max_straddle = fmax(st->max_straddle, fabs(g_now[k]));
        memcpy(r->g_prev, g_now, sizeof g_now);
        return 0;
    }
    on_roots(r, found, g_now);
    return st->status != DYN_SIM_OK;
}

/* Closes what is open at the end: stuck intervals, the final state, the counters. */
static void run_end(sim_run *r)
{
    const int at_end[2] = {r->c.stuck[0], r->c.stuck[1]};
    r->c.stuck[0] = r->c.stuck[1] = 0;
    track_stuck(&r->c, at_end, r->t, r->since, r->log, r->st);
    r->st->t_end = r->t;
    memcpy(r->st->x_end, r->x, 4 * sizeof *r->x);
    memcpy(r->st->xc_end, r->x + 4, (size_t)r->s->n_ctrl * sizeof *r->x);
    r->ig->counters(r->mem, &r->st->steps, &r->st->rejected, &r->st->rhs_evals, &r->st->jac_evals);
    r->ig->free(r->mem);
    dyn_sim_sampler_free(&r->sp);
}

int dyn_simulate(const dyn_sim_setup *s, const double x0[4], double t_end, dyn_sim_log *log,
                 dyn_sim_stats *st, char *err, size_t errlen)
{
    memset(st, 0, sizeof *st);
    if (s->n_ctrl < 0 || s->n_ctrl > DYN_SIM_MAX_CTRL || (s->n_ctrl && !s->ctrl)) {
        snprintf(err, errlen, "bad controller state count %d", s->n_ctrl);
        return -1;
    }
    sim_run r = {.s = s, .t_end = t_end, .log = log, .st = st, .err = err, .errlen = errlen};
    if (run_begin(&r, x0))
        return -1;
    long n_steps = 0, max_steps = s->max_steps > 0 ? s->max_steps : 5000000;
    while (r.t < t_end && !run_step(&r, &n_steps, max_steps))
        ;
    run_end(&r);
    return 0;
}

int dyn_simulate_settle(const dyn_sim_setup *s, const double x0[4], double t_loose,
                        double rtol_loose, double t_tight, dyn_sim_stats *st, char *err,
                        size_t errlen)
{
    dyn_sim_setup run = *s;
    run.rtol = rtol_loose;
    run.atol = 1e-2 * rtol_loose;
    int rc = dyn_simulate(&run, x0, t_loose, NULL, st, err, errlen);
    if (rc || st->status != DYN_SIM_OK)
        return rc;
    double x[4];
    memcpy(x, st->x_end, sizeof x);
    run.rtol = s->rtol;
    run.atol = s->atol;
    memcpy(run.ctrl_x0, st->xc_end, (size_t)s->n_ctrl * sizeof *x);
    return dyn_simulate(&run, x, t_tight, NULL, st, err, errlen);
}
