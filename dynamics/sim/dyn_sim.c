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
        double u[2];
        dyn_sim_modes_torque(c, ts, v, u);
        s->on_sample(s->feedback_ctx, ts, v, v + 4, u);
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

int dyn_simulate(const dyn_sim_setup *s, const double x0[4], double t_end, dyn_sim_log *log,
                 dyn_sim_stats *st, char *err, size_t errlen)
{
    memset(st, 0, sizeof *st);
    if (s->n_ctrl < 0 || s->n_ctrl > DYN_SIM_MAX_CTRL || (s->n_ctrl && !s->ctrl)) {
        snprintf(err, errlen, "bad controller state count %d", s->n_ctrl);
        return -1;
    }
    const dyn_sim_integrator *ig = s->integrator ? s->integrator : dyn_sim_default_integrator();
    double x[DYN_SIM_NX];
    memcpy(x, x0, 4 * sizeof *x);
    memcpy(x + 4, s->ctrl_x0, (size_t)s->n_ctrl * sizeof *x);
    dyn_sim_modes c;
    dyn_sim_modes_init(&c, s);
    /* Breakpoints of the disturbance, in order. */
    double bp[2];
    int n_bp = 0, next_bp = 0;
    double t = s->t0;
    if (s->dist_t1 > s->dist_t0 && s->dist_t0 >= t) {
        if (s->dist_t0 > t)
            bp[n_bp++] = s->dist_t0;
        else
            c.dist_on = 1;
        bp[n_bp++] = s->dist_t1;
    }
    dyn_sim_sampler sp;
    if (dyn_sim_sampler_init(&sp, s, t, x, err, errlen))
        return -1;
    if (sp.on)
        dyn_sim_sampler_fire(&sp, t); /* the first sample, at the start */
    dyn_sim_modes_start(&c, t, x);
    dyn_sim_system sys = {.n = c.n,
                          .n_roots = DYN_N_ROOTS,
                          .ctx = &c,
                          .rhs = cb_field,
                          .jac = cb_jac,
                          .roots = cb_roots};
    double t_stop = fmin(n_bp ? fmin(bp[0], t_end) : t_end, dyn_sim_sampler_next(&sp));
    void *mem = ig->alloc(&sys, t, x, t_stop, s->rtol, s->atol, err, errlen);
    if (!mem) {
        dyn_sim_sampler_free(&sp);
        return -1;
    }
    double g_prev[DYN_N_ROOTS], g_now[DYN_N_ROOTS], since[2] = {t, t};
    const int none[2] = {0, 0};
    track_stuck(&c, none, t, since, log, st);
    st->status = DYN_SIM_OK;
    long quick_events = 0;
    double t_last_event = -1.0;
    dyn_sim_modes_roots(&c, t, x, g_prev);
    /* Samples on the grid of multiples of sample_dt in [t0, t_end), also when resuming at
     * t0 > 0. */
    int sampled = s->on_sample && s->sample_dt > 0.0;
    long next_sample = sampled ? sample_index(t, s->sample_dt) : 0;
    long end_sample = sampled ? sample_index(t_end, s->sample_dt) : 0;
    if (sampled && next_sample < end_sample && (double)next_sample * s->sample_dt <= t) {
        double u[2];
        dyn_sim_modes_torque(&c, t, x, u);
        s->on_sample(s->feedback_ctx, t, x, x + 4, u);
        next_sample++;
    }
    long n_steps = 0, max_steps = s->max_steps > 0 ? s->max_steps : 5000000;
    while (t < t_end) {
        if (s->stop && *s->stop) {
            st->status = DYN_SIM_STOPPED;
            break;
        }
        if (++n_steps > max_steps) {
            st->status = DYN_SIM_LIMIT;
            snprintf(err, errlen, "more than %ld steps by t = %g s", max_steps, t);
            break;
        }
        int found[DYN_N_ROOTS];
        int flag = ig->step(mem, t_end, &t, x, found);
        if (flag < 0) {
            st->status = DYN_SIM_SOLVER_ERROR;
            snprintf(st->message, sizeof st->message, "%s", ig->message(mem));
            snprintf(err, errlen, "%s step failed with flag %d at t = %g", ig->name, flag, t);
            break;
        }
        emit_samples(&c, ig, mem, t, &next_sample, end_sample);
        dyn_sim_sampler_tap(&sp, ig, mem, t);
        dyn_sim_modes_roots(&c, t, x, g_now);
        for (int i = 0; i < 2; i++) {
            if (c.stuck[i] && s->max_stuck > 0.0 && t - since[i] > s->max_stuck) {
                st->status = DYN_SIM_SLIDING;
                snprintf(err, errlen, "leg %d stuck since t = %g s", i + 1, since[i]);
            }
        }
        if (st->status != DYN_SIM_OK)
            break;
        int at_bp = flag == DYN_STEP_STOP && next_bp < n_bp && t >= bp[next_bp];
        int at_sample = flag == DYN_STEP_STOP && t >= dyn_sim_sampler_next(&sp);
        if (at_bp || at_sample) {
            /* A breakpoint of the disturbance (switch it) or a controller sample (its torque
             * held from here): start afresh. */
            if (at_bp) {
                c.dist_on = !c.dist_on;
                next_bp++;
            }
            if (at_sample)
                dyn_sim_sampler_fire(&sp, t);
            t_stop =
                fmin(next_bp < n_bp ? fmin(bp[next_bp], t_end) : t_end, dyn_sim_sampler_next(&sp));
            if (ig->reinit(mem, t, x, err, errlen) || ig->set_stop(mem, t_stop, err, errlen)) {
                st->status = DYN_SIM_SOLVER_ERROR;
                break;
            }
            dyn_sim_modes_roots(&c, t, x, g_prev);
            continue;
        }
        if (flag != DYN_STEP_ROOT) {
            /* A contact root that changed sign inside a step would be a straddled kink. */
            for (int r = 0; r < DYN_ROOT_GAIT; r++)
                if (g_prev[r] * g_now[r] < 0.0)
                    st->max_straddle = fmax(st->max_straddle, fabs(g_now[r]));
            memcpy(g_prev, g_now, sizeof g_now);
            continue;
        }
        st->events++;
        if (log && found[DYN_ROOT_GAIT] > 0)
            log_crossing(log, c.n, t, x);
        if (log && found[DYN_ROOT_V] && !c.stuck[0])
            dyn_sim_append(&log->turn_q1, &log->n_turns, &log->cap_turns, x[0]);
        int restart = 0;
        if (found[DYN_ROOT_CTRL] && s->on_ctrl_root) {
            s->on_ctrl_root(s->feedback_ctx, t, x, x + 4, found[DYN_ROOT_CTRL]);
            restart = 1; /* the feedback may have jumped */
        }
        if (dyn_sim_modes_contact_event(&c, found)) {
            const int was[2] = {c.stuck[0], c.stuck[1]};
            dyn_sim_modes_update(&c, t, x, found);
            track_stuck(&c, was, t, since, log, st);
            /* Events piling up at one instant: a mode that chatters. */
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
        if (ig->reinit(mem, t, x, err, errlen)) {
            st->status = DYN_SIM_SOLVER_ERROR;
            break;
        }
        dyn_sim_modes_roots(&c, t, x, g_prev);
    }
    const int at_end[2] = {c.stuck[0], c.stuck[1]};
    c.stuck[0] = c.stuck[1] = 0;
    track_stuck(&c, at_end, t, since, log, st);
    st->t_end = t;
    memcpy(st->x_end, x, 4 * sizeof *x);
    memcpy(st->xc_end, x + 4, (size_t)s->n_ctrl * sizeof *x);
    ig->counters(mem, &st->steps, &st->rejected, &st->rhs_evals, &st->jac_evals);
    ig->free(mem);
    dyn_sim_sampler_free(&sp);
    return 0;
}
