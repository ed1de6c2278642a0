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

void dsg_tracker(const dsg_config *cfg, int gi, const dsg_row *row, const dsg_reference *ref,
                 dyn_tracker *tr)
{
    dyn_tracker_defaults(tr, &cfg->gaits[gi].model, row->mode_ql, ref->gait->omega_opt,
                         cfg->gaits[gi].contact.alpha);
    const dsg_control *k = &cfg->control;
    tr->kp = isnan(k->kp) ? tr->kp : k->kp;
    tr->kd = isnan(k->kd) ? tr->kd : k->kd;
    tr->k_phase = isnan(k->k_phase) ? tr->k_phase : k->k_phase;
    tr->k_freq = isnan(k->k_freq) ? tr->k_freq : k->k_freq;
    tr->k_effort = isnan(k->k_effort) ? tr->k_effort : k->k_effort;
    tr->ref = dsg_reference_at;
    tr->ref_half = dsg_reference_half_at;
    tr->ref_ctx = (void *)ref;
    tr->actuation = &cfg->gaits[gi].actuation;
}

/* Largest relative deviation of the last n periods from their mean. */
static double period_spread(const dyn_track_run *run, int n, double mean)
{
    double d = 0.0;
    for (int k = run->n_cycles - n; k >= 0 && k < run->n_cycles; k++)
        d = fmax(d, fabs(run->period[k] - mean) / mean);
    return d;
}

/* The scenarios of dsg_track_gait with the tracker tr of the solved gait res. */
static int track_scenarios(const dsg_config *cfg, int gi, const ocp_result *res,
                           const dyn_tracker *trp, dsg_row *row, dyn_track_run *start)
{
    const dsg_gait *g = &cfg->gaits[gi];
    const dyn_contact *c = &g->contact;
    double alpha = c->alpha, T = res->T_opt;
    dyn_tracker tr = *trp;
    char err[256];

    /* Start: from q = (0.1, -0.1) at rest, oscillator at omega_ql and at the phase of
     * that state (a forward extreme of leg 1, where the gait starts). */
    dyn_track_scenario sc = {.plant = &g->model,
                             .contact = c,
                             .x0 = {0.1, -0.1, 0.0, 0.0},
                             .psi0 = 0.0,
                             .omega0 = row->omega_ql,
                             .t_end = TRACK_CYCLES * T,
                             .sample_dt = T / SAMPLES_PER_CYCLE,
                             .integrator = cfg->sim_integrator,
                             .rtol = cfg->sim_rtol,
                             .max_stuck = 2.0 * T,
                             .stop = cfg->stop};
    dyn_track_run run;
    struct timespec w0, w1;
    clock_gettime(CLOCK_MONOTONIC, &w0);
    memset(start, 0, sizeof *start);
    int setup_failed = dyn_track_simulate(&tr, &sc, start, err, sizeof err);
    clock_gettime(CLOCK_MONOTONIC, &w1);
    row->track_sim_ms =
        1e3 * (double)(w1.tv_sec - w0.tv_sec) + 1e-6 * (double)(w1.tv_nsec - w0.tv_nsec);
    if (setup_failed) {
        snprintf(row->track_status, sizeof row->track_status, "sim:setup_failed");
        return 1;
    }
    row->track_rhs_evals = start->stats.rhs_evals;
    row->track_jac_evals = start->stats.jac_evals;
    row->track_events = start->stats.events;
    row->track_steps = start->stats.steps;
    row->track_sim_cycles = start->n_cycles;
    if (start->stats.status != DYN_SIM_OK) {
        dsg_sim_status(row->track_status, sizeof row->track_status, "", start->stats.status,
                       start->stats.message);
        return 1;
    }
    dyn_track_tail(start, TRACK_TAIL, &row->track_period, &row->track_err_rms,
                   &row->track_effort_rms);
    row->track_work_pos = dsg_energy_tracked(g, start, TRACK_TAIL);
    row->track_settle_cycles = dyn_track_settled_from(start, 0, SETTLE_ERR * alpha);
    if (row->track_settle_cycles < 0)
        snprintf(row->track_status, sizeof row->track_status, "unsettled");
    double t_push = start->n_cycles > PUSH_AT_CYCLE ? start->cycle_start[PUSH_AT_CYCLE] : NAN;

    /* Push: a torque impulse on leg 1 at the start of a settled cycle, resumed from the start
     * scenario's state there (the integrator restarts at the push in either case). */
    if (isfinite(t_push)) {
        dyn_track_scenario ps = sc;
        const double *xs = start->cycle_state[PUSH_AT_CYCLE];
        memcpy(ps.x0, xs, sizeof ps.x0);
        ps.psi0 = xs[4];
        ps.omega0 = xs[5];
        ps.t0 = t_push;
        ps.push_t0 = t_push;
        ps.push_t1 = t_push + PUSH_DURATION;
        ps.push_u[0] = PUSH_TORQUE;
        ps.t_end = t_push + PUSH_CYCLES * T;
        if (dyn_track_simulate(&tr, &ps, &run, err, sizeof err) == 0) {
            if (run.stats.status == DYN_SIM_OK) {
                double t_rec;
                dyn_track_recovery(&run, t_push, SETTLE_ERR * alpha, &t_rec,
                                   &row->track_push_err_peak);
                row->track_push_cycles = t_rec / T;
            } else {
                dsg_sim_status(row->track_status, sizeof row->track_status,
                               "push:", run.stats.status, run.stats.message);
            }
            dyn_track_run_free(&run);
        }
    }

    /* Mismatch: the plant's contact force +20 % and its damping doubled; the controller
     * (reference, feed-forward, gains) unchanged. */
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
    dyn_track_scenario ms = sc;
    ms.plant = &plant;
    ms.contact = &pc;
    if (ok == 0 && dyn_track_simulate(&tr, &ms, &run, err, sizeof err) == 0) {
        if (run.stats.status == DYN_SIM_OK) {
            dyn_track_tail(&run, TRACK_TAIL, &row->track_mis_period, &row->track_mis_err_rms,
                           &row->track_mis_effort_rms);
            if (!(period_spread(&run, TRACK_TAIL, row->track_mis_period) < STEADY_SPREAD))
                snprintf(row->track_status, sizeof row->track_status, "mismatch:unsteady");
        } else {
            dsg_sim_status(row->track_status, sizeof row->track_status,
                           "mismatch:", run.stats.status, run.stats.message);
        }
        dyn_track_run_free(&run);
    }
    return 0;
}

int dsg_track_gait(const dsg_config *cfg, int gi, const ocp_result *res, dsg_row *row,
                   dyn_track_run *start)
{
    snprintf(row->track_status, sizeof row->track_status, "ok");
    memset(start, 0, sizeof *start);
    dsg_reference ref;
    char err[256];
    if (dsg_reference_init(&ref, res, err, sizeof err)) {
        snprintf(row->track_status, sizeof row->track_status, "sim:setup_failed");
        return 1;
    }
    dyn_tracker tr;
    dsg_tracker(cfg, gi, row, &ref, &tr);
    int st = track_scenarios(cfg, gi, res, &tr, row, start);
    dsg_reference_free(&ref);
    return st;
}
