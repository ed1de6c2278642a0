#include "dsg_track.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "dsg_energy.h"
#include "dsg_freq.h"

enum {
    TRACK_CYCLES = 40,  /* simulated cycles of the start and mismatch scenarios */
    TRACK_TAIL = 10,    /* cycles the steady figures average over */
    PUSH_AT_CYCLE = 25, /* push at the start of this cycle, well after settling */
    PUSH_CYCLES = 20,   /* cycles simulated after the push */
    SAMPLES_PER_CYCLE = 100
};
static const double PUSH_TORQUE = 20.0;   /* N m on leg 1 */
static const double PUSH_DURATION = 0.05; /* s */
static const double SETTLE_ERR = 0.02;    /* of alpha, tracking error counted as settled */
static const double STEADY_SPREAD = 1e-3; /* relative spread of periods of a steady gait */
/* The margins' ladders (SPEC 10.3): loop rates (Hz) without delay, delays (s) at 1 kHz. */
static const double MARGIN_RATES[] = {2000.0, 1000.0, 500.0, 250.0, 125.0, 62.5};
static const double MARGIN_DELAYS[] = {0.0, 0.5e-3, 1e-3, 2e-3, 4e-3, 8e-3, 16e-3};
static const double MARGIN_PERIOD = 2e-3; /* of T_opt: every period from the 10th cycle */
/* Simulated: the 10th cycle and five more, the error judged over the last five (each rung
 * is a full start scenario: its length is the margins' cost). */
enum { MARGIN_CYCLES = 16, MARGIN_TAIL = 5 };

dyn_track_scenario dsg_track_start_scenario(const dsg_job *job, const ocp_result *res,
                                            const dsg_row *row)
{
    const dsg_gait *g = job->gait;
    double T = res->T_opt;
    return (dyn_track_scenario){.plant = &g->model,
                                .contact = &g->contact,
                                .x0 = {0.1, -0.1, 0.0, 0.0},
                                .psi0 = 0.0,
                                .omega0 = row->omega_ql,
                                .t_end = TRACK_CYCLES * T,
                                .sample_dt = T / SAMPLES_PER_CYCLE,
                                .integrator = job->sim_integrator,
                                .rtol = job->sim_rtol,
                                .max_stuck = 2.0 * T,
                                .stop = job->stop};
}

/* Whether the start scenario settles with the controller sampled as sm: every period from
 * the 10th cycle within MARGIN_PERIOD of T_opt, and the tracking error RMS of the last five
 * cycles under SETTLE_ERR of alpha. */
static int settles(const dyn_tracker *tr, dyn_track_scenario sc, const dyn_track_sampling *sm,
                   double T, double alpha, double *worst, double *err_rms)
{
    sc.sampling = sm;
    sc.t_end = MARGIN_CYCLES * T;
    dyn_track_run run;
    char err[256];
    *worst = *err_rms = NAN;
    if (dyn_track_simulate(tr, &sc, &run, err, sizeof err))
        return 0;
    int ran = run.stats.status == DYN_SIM_OK && run.n_cycles >= MARGIN_CYCLES - 2;
    for (int k = 9; ran && k < run.n_cycles; k++)
        *worst = fmax(k == 9 ? 0.0 : *worst, fabs(run.period[k] - T) / T);
    double period, effort;
    dyn_track_tail(&run, MARGIN_TAIL, &period, err_rms, &effort);
    dyn_track_run_free(&run);
    return ran && *worst < MARGIN_PERIOD && *err_rms < SETTLE_ERR * alpha;
}

/* One ladder of the margins as it runs: the loop, its scenario and sampling, the rungs
 * (easiest first: rates falling, delays rising) and the record of the rungs run. */
typedef struct {
    const dyn_tracker *tr;
    const dyn_track_scenario *sc;
    dyn_track_sampling sm;
    double T, alpha;
    const double *rungs;
    int n, delays;
    dsg_margins *m;
} margin_ladder;

/* Whether rung k settles: run once, recorded in m (a delay of 0 at 1 kHz is the rate
 * ladder's 1 kHz rung when that one ran). */
static int rung_settles(const margin_ladder *L, int k)
{
    dsg_margins *m = L->m;
    for (int j = 0; j < m->n; j++) {
        const dsg_margin_rung *r = &m->rung[j];
        if ((r->delay == L->delays && r->value == L->rungs[k]) ||
            (L->delays && L->rungs[k] == 0.0 && !r->delay && r->value == L->sm.rate))
            return r->settled;
    }
    if (m->n >= DSG_MARGIN_RUNGS)
        return 0;
    dyn_track_sampling sm = L->sm;
    if (L->delays)
        sm.delay = L->rungs[k];
    else
        sm.rate = L->rungs[k];
    dsg_margin_rung *r = &m->rung[m->n++];
    r->delay = L->delays;
    r->value = L->rungs[k];
    r->settled = settles(L->tr, *L->sc, &sm, L->T, L->alpha, &r->worst_period, &r->err_rms);
    return r->settled;
}

/* The last rung before the first that fails (NaN: the first fails). A loop that settles at
 * a rung settles at every easier one, so the ladder is bisected: its answer in about log2
 * of its rungs' runs. hardest_first tries the last rung first (the built-in gaits all
 * settle at the slowest rate: one run). */
static double ladder(const margin_ladder *L, int hardest_first)
{
    int lo = -1, hi = L->n; /* rungs <= lo settle, rungs >= hi fail */
    if (hardest_first) {
        if (rung_settles(L, L->n - 1))
            return L->rungs[L->n - 1];
        hi = L->n - 1;
    }
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (rung_settles(L, mid))
            lo = mid;
        else
            hi = mid;
    }
    return lo >= 0 ? L->rungs[lo] : NAN;
}

/* ctl_rate_min and ctl_delay_max of the tracker tr (SPEC 10.3): no noise, the runtime's
 * gait g. */
static void track_margins(const dsg_job *job, const ocp_result *res, const dyn_tracker *tr,
                          const struct gaitctl_gait *g, dsg_row *row, dsg_margins *m)
{
    dyn_track_scenario sc = dsg_track_start_scenario(job, res, row);
    margin_ladder L = {.tr = tr,
                       .sc = &sc,
                       .sm = {.gait = g, .rate = 1000.0},
                       .T = res->T_opt,
                       .alpha = job->gait->contact.alpha,
                       .rungs = MARGIN_RATES,
                       .n = (int)(sizeof MARGIN_RATES / sizeof MARGIN_RATES[0]),
                       .m = m};
    row->ctl_rate_min = ladder(&L, 1);
    L.rungs = MARGIN_DELAYS;
    L.n = (int)(sizeof MARGIN_DELAYS / sizeof MARGIN_DELAYS[0]);
    L.delays = 1;
    row->ctl_delay_max = ladder(&L, 0);
}

void dsg_tracker(const dsg_gait *gait, const dsg_control *k, const dsg_row *row,
                 const dsg_reference *ref, dyn_tracker *tr)
{
    dyn_tracker_defaults(tr, &gait->model, row->mode_ql, ref->gait->omega_opt, gait->contact.alpha);
    tr->kp = isnan(k->kp) ? tr->kp : k->kp;
    tr->kd = isnan(k->kd) ? tr->kd : k->kd;
    tr->k_phase = isnan(k->k_phase) ? tr->k_phase : k->k_phase;
    tr->k_freq = isnan(k->k_freq) ? tr->k_freq : k->k_freq;
    tr->k_effort = isnan(k->k_effort) ? tr->k_effort : k->k_effort;
    tr->ref = dsg_reference_at;
    tr->ref_half = dsg_reference_half_at;
    tr->ref_ctx = (void *)ref;
    tr->actuation = &gait->actuation;
}

void dsg_track_runtime_gait(const dyn_tracker *tr, const dsg_reference *ref, struct gaitctl_gait *g)
{
    *g = (struct gaitctl_gait){.n = ref->n,
                               .coef = (const double(*)[GAITCTL_CHANNELS][4])ref->coef,
                               .omega_ref = tr->omega_ref,
                               .mu = tr->design->mu,
                               .kp = tr->kp,
                               .kd = tr->kd,
                               .k_phase = tr->k_phase,
                               .k_freq = tr->k_freq,
                               .k_effort = tr->k_effort,
                               .effort_norm = dyn_track_effort_norm(tr),
                               .freq_rate_max = tr->freq_rate_max,
                               .amp_floor = tr->amp_floor,
                               .actuation = GAITCTL_LEGS};
    /* The gait's actuation (SPEC 10.1): the runtime applies what the simulations apply. */
    const dyn_actuation *a = tr->actuation;
    if (a) {
        g->actuation = a->type == DYN_ACT_HIP ? GAITCTL_HIP : GAITCTL_LEGS;
        g->u_max = isfinite(a->u_max) ? a->u_max : 0.0;
    }
    g->zJz = dyn_gait_direction(tr->design, tr->z, g->Jz);
    for (int i = 0; i < 2; i++)
        for (int k = 0; k < 2; k++)
            g->J[i][k] = tr->design->J[i][k];
}

/* Largest relative deviation of the last n periods from their mean. */
static double period_spread(const dyn_track_run *run, int n, double mean)
{
    double d = 0.0;
    for (int k = run->n_cycles - n; k >= 0 && k < run->n_cycles; k++)
        d = fmax(d, fabs(run->period[k] - mean) / mean);
    return d;
}

int dsg_track_settles(const dsg_job *job, const ocp_result *res, const dsg_row *row, double rate,
                      double delay)
{
    dsg_reference ref;
    char err[256];
    if (dsg_reference_init(&ref, res, err, sizeof err))
        return -1;
    dyn_tracker tr;
    dsg_tracker(job->gait, job->control, row, &ref, &tr);
    struct gaitctl_gait g;
    dsg_track_runtime_gait(&tr, &ref, &g);
    dyn_track_sampling sm = {.gait = &g, .rate = rate, .delay = delay};
    double worst, err_rms;
    int ok = settles(&tr, dsg_track_start_scenario(job, res, row), &sm, res->T_opt,
                     job->gait->contact.alpha, &worst, &err_rms);
    dsg_reference_free(&ref);
    return ok;
}

/* Push: a torque impulse on leg 1 at the start of a settled cycle (t_push), resumed from the
 * start scenario's state there (the integrator restarts at the push in either case). */
static void push_scenario(const dyn_tracker *tr, const dyn_track_scenario *sc,
                          const dyn_track_run *start, double t_push, double T, double alpha,
                          dsg_row *row)
{
    dyn_track_scenario ps = *sc;
    const double *xs = start->cycle_state[PUSH_AT_CYCLE];
    memcpy(ps.x0, xs, sizeof ps.x0);
    ps.psi0 = xs[4];
    ps.omega0 = xs[5];
    ps.t0 = t_push;
    ps.push_t0 = t_push;
    ps.push_t1 = t_push + PUSH_DURATION;
    ps.push_u[0] = PUSH_TORQUE;
    ps.t_end = t_push + PUSH_CYCLES * T;
    dyn_track_run run;
    char err[256];
    if (dyn_track_simulate(tr, &ps, &run, err, sizeof err) != 0)
        return;
    if (run.stats.status == DYN_SIM_OK) {
        double t_rec;
        dyn_track_recovery(&run, t_push, SETTLE_ERR * alpha, &t_rec, &row->track_push_err_peak);
        row->track_push_cycles = t_rec / T;
    } else {
        dsg_sim_status(row->track_status, sizeof row->track_status,
                       dsg_status_text(DSG_STATUS_PUSH), run.stats.status, run.stats.message);
        row->track_code = DSG_STATUS_PUSH;
    }
    dyn_track_run_free(&run);
}

/* Mismatch: the plant's contact force +20 % and its damping doubled; the controller
 * (reference, feed-forward, gains) unchanged. */
static void mismatch_scenario(const dyn_tracker *tr, const dyn_track_scenario *sc,
                              const dsg_gait *g, dsg_row *row)
{
    const dyn_contact *c = &g->contact;
    double alpha = c->alpha;
    char err[256];
    dyn_model plant = g->model;
    plant.mu *= 2.0;
    dyn_contact pc = *c;
    int ok = 0;
    if (c->type == DYN_GAIT_WALKING)
        ok = dyn_contact_walking(alpha, 1.2 * c->F_max, c->gamma, c->leg_length, &pc, err,
                                 sizeof err);
    else if (c->type == DYN_GAIT_JOGGING)
        ok = dyn_contact_jogging(alpha, c->delta, 1.2 * c->gamma, c->leg_length, &pc, err,
                                 sizeof err);
    dyn_track_scenario ms = *sc;
    ms.plant = &plant;
    ms.contact = &pc;
    dyn_track_run run;
    if (ok != 0 || dyn_track_simulate(tr, &ms, &run, err, sizeof err) != 0)
        return;
    if (run.stats.status == DYN_SIM_OK) {
        dyn_track_tail(&run, TRACK_TAIL, &row->track_mis_period, &row->track_mis_err_rms,
                       &row->track_mis_effort_rms);
        if (!(period_spread(&run, TRACK_TAIL, row->track_mis_period) < STEADY_SPREAD))
            dsg_row_set_track_status(row, DSG_STATUS_MISMATCH, "unsteady");
    } else {
        dsg_sim_status(row->track_status, sizeof row->track_status,
                       dsg_status_text(DSG_STATUS_MISMATCH), run.stats.status, run.stats.message);
        row->track_code = DSG_STATUS_MISMATCH;
    }
    dyn_track_run_free(&run);
}

/* The scenarios of dsg_track_gait with the tracker tr of the solved gait res, sampled as sm
 * (NULL: the continuous controller). */
static int track_scenarios(const dsg_job *job, const ocp_result *res, const dyn_tracker *trp,
                           const dyn_track_sampling *sm, dsg_row *row, dyn_track_run *start)
{
    const dsg_gait *g = job->gait;
    double alpha = g->contact.alpha, T = res->T_opt;
    dyn_tracker tr = *trp;
    char err[256];
    dyn_track_scenario sc = dsg_track_start_scenario(job, res, row);
    sc.sampling = sm;
    struct timespec w0, w1;
    clock_gettime(CLOCK_MONOTONIC, &w0);
    memset(start, 0, sizeof *start);
    int setup_failed = dyn_track_simulate(&tr, &sc, start, err, sizeof err);
    clock_gettime(CLOCK_MONOTONIC, &w1);
    row->track_sim_ms =
        1e3 * (double)(w1.tv_sec - w0.tv_sec) + 1e-6 * (double)(w1.tv_nsec - w0.tv_nsec);
    if (setup_failed) {
        dsg_row_set_track_status(row, DSG_STATUS_SIM, "setup_failed");
        return 1;
    }
    row->track_rhs_evals = start->stats.rhs_evals;
    row->track_jac_evals = start->stats.jac_evals;
    row->track_events = start->stats.events;
    row->track_steps = start->stats.steps;
    row->track_sim_cycles = start->n_cycles;
    if (start->stats.status != DYN_SIM_OK) {
        row->track_code = dsg_sim_status(row->track_status, sizeof row->track_status, "",
                                         start->stats.status, start->stats.message);
        return 1;
    }
    dyn_track_tail(start, TRACK_TAIL, &row->track_period, &row->track_err_rms,
                   &row->track_effort_rms);
    row->track_work_pos = dsg_energy_tracked(g, start, TRACK_TAIL);
    row->track_settle_cycles = dyn_track_settled_from(start, 0, SETTLE_ERR * alpha);
    if (row->track_settle_cycles < 0)
        dsg_row_set_track_status(row, DSG_STATUS_UNSETTLED, NULL);
    if (start->n_cycles > PUSH_AT_CYCLE)
        push_scenario(&tr, &sc, start, start->cycle_start[PUSH_AT_CYCLE], T, alpha, row);
    mismatch_scenario(&tr, &sc, g, row);
    return 0;
}

dsg_status dsg_track_gait(const dsg_job *job, const ocp_result *res, dsg_row *row,
                          dyn_track_run *start, dsg_margins *margins)
{
    margins->n = 0;
    dsg_row_set_track_status(row, DSG_STATUS_OK, NULL);
    memset(start, 0, sizeof *start);
    dsg_reference ref;
    char err[256];
    if (dsg_reference_init(&ref, res, err, sizeof err)) {
        dsg_row_set_track_status(row, DSG_STATUS_SIM, "setup_failed");
        return row->track_code;
    }
    dyn_tracker tr;
    dsg_tracker(job->gait, job->control, row, &ref, &tr);
    struct gaitctl_gait g;
    dsg_track_runtime_gait(&tr, &ref, &g);
    const dsg_control *k = job->control;
    dyn_track_sampling sm = {.gait = &g,
                             .rate = k->rate,
                             .delay = k->delay,
                             .noise_angle = k->noise_angle,
                             .noise_velocity = k->noise_velocity,
                             .quantum = k->quantum,
                             .seed = (unsigned long long)k->seed};
    int st = track_scenarios(job, res, &tr, k->rate > 0.0 ? &sm : NULL, row, start);
    if (st == 0 && job->margins && !(job->stop && *job->stop))
        track_margins(job, res, &tr, &g, row, margins);
    dsg_reference_free(&ref);
    return st ? row->track_code : DSG_STATUS_OK;
}
