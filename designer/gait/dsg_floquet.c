#include "dsg_floquet.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "dsg_track.h"

const char *const dsg_floquet_cycle_names[DSG_FLOQUET_CYCLES] = {"ff", "nl", "track"};

/* A multiplier this close to the unit circle counts as on it. */
static const double UNIT_CIRCLE_TOL = 1e-6;
/* Largest residual |x(T) - x0| of a found orbit, relative to its largest plant state. */
static const double ORBIT_RESIDUAL_MAX = 1e-6;

/* The optimal gait's torque as a function of time, from t0 on: no feedback. */
static void feed_forward(void *ctx, double t, const double x[4], const double *xc, double u[2],
                         double du_dx[2][4], double *du_dxc)
{
    (void)x;
    (void)xc;
    (void)du_dxc;
    const dsg_floquet *fl = ctx;
    const ocp_result *g = fl->gait;
    double s = fmod(t + fl->t0, g->T_opt), xr[4];
    ocp_sample(g, s < 0.0 ? s + g->T_opt : s, xr, u);
    memset(du_dx, 0, 8 * sizeof(double));
}

/* The orbits' simulations with CVODE BDF: the open loop plays the collocation torque in
 * time, kinked at every node, and only with BDF does its period map pass the
 * finite-difference cross-check (test_floquet, README). */
static const dyn_sim_integrator *const ORBIT_INTEGRATOR = &dyn_sim_bdf;

/* Monodromy tolerances: tight enough that finite differences of one period agree. */
static dyn_monodromy_options options(void)
{
    return dyn_monodromy_options_default();
}

/* A loop's orbit setup: the gait's plant under a feedback, integrated by ORBIT_INTEGRATOR. */
static dyn_sim_setup orbit_setup(const dsg_job *job, const dsg_gait *g, dyn_feedback_fn fb,
                                 void *ctx, const dyn_monodromy_options *o)
{
    return (dyn_sim_setup){.model = &g->model,
                           .contact = &g->contact,
                           .feedback = fb,
                           .feedback_ctx = ctx,
                           .actuation = &g->actuation,
                           .integrator = ORBIT_INTEGRATOR,
                           .rtol = o->rtol,
                           .atol = o->atol,
                           .max_events = 100000,
                           .stop = job->stop};
}

/* Open loop: the cycle from an eighth of the period, away from every event (the gait starts
 * at a turning point on the contact boundary). x: scratch state. */
static int open_loop(const dsg_job *job, const dsg_gait *g, const ocp_result *res, dsg_floquet *fl,
                     double *x, char *err, size_t errlen)
{
    double T = res->T_opt, u[2];
    fl->t0 = T / 8.0;
    /* Its monodromy by the explicit pair, which restarts at full order at every mesh node
     * (the torque is smooth between nodes), where BDF would lose its order at each kink. */
    dyn_monodromy_options *o = &fl->options[DSG_FLOQUET_FF];
    o->explicit_rk = 1;
    o->node_dt = 0.5 * T / res->intervals;
    o->node_t0 = -fl->t0;
    fl->setup[DSG_FLOQUET_FF] = orbit_setup(job, g, feed_forward, fl, o);
    ocp_sample(res, fl->t0, x, u);
    int st =
        dyn_floquet_orbit(&fl->setup[DSG_FLOQUET_FF], x, T, 0, NULL, &fl->options[DSG_FLOQUET_FF],
                          &fl->cycle[DSG_FLOQUET_FF], err, errlen);
    fl->ran[DSG_FLOQUET_FF] = st == 0;
    return st;
}

/* The natural oscillation, its gain held where the amplitude loop left it. */
static int natural_loop(const dsg_job *job, const dsg_gait *g, const dsg_row *row, dsg_floquet *fl,
                        double *x, char *err, size_t errlen)
{
    dyn_sim_status ns = dyn_natural_steady(&g->model, &g->contact, row->mode_ql, row->omega_ql,
                                           &g->actuation, &fl->natural, x);
    if (ns != DYN_SIM_OK || !isfinite(row->omega_nl))
        return 0;
    fl->setup[DSG_FLOQUET_NL] =
        orbit_setup(job, g, dyn_natural_feedback, &fl->natural, &fl->options[DSG_FLOQUET_NL]);
    fl->ran[DSG_FLOQUET_NL] = 1;
    return dyn_floquet_orbit(&fl->setup[DSG_FLOQUET_NL], x, 2.0 * M_PI / row->omega_nl, 1, NULL,
                             &fl->options[DSG_FLOQUET_NL], &fl->cycle[DSG_FLOQUET_NL], err, errlen);
}

/* The entrainment loop's settling: periods at rtol TRACK_SETTLE_RTOL, then at the orbit's. */
#define TRACK_SETTLE_LOOSE 13.5
#define TRACK_SETTLE_TIGHT 7.0
#define TRACK_SETTLE_RTOL 1e-7

/* The entrainment loop, settled from the gait's start: state, phase, frequency. Returns 0,
 * 1 when its orbit could not be set up, -1 without a reference. */
static int track_loop(const dsg_job *job, const ocp_result *res, const dsg_row *row,
                      dsg_floquet *fl, double *x, char *err, size_t errlen)
{
    const dsg_gait *g = job->gait;
    double T = res->T_opt, u[2];
    if (dsg_reference_init(&fl->reference, res, err, errlen))
        return -1;
    dsg_tracker(g, job->control, row, &fl->reference, &fl->tracker);
    dyn_sim_setup *ts = &fl->setup[DSG_FLOQUET_TRACK];
    dyn_track_setup(&fl->tracker, &g->model, &g->contact, &fl->loop, ts);
    dyn_monodromy_options o = options();
    ts->integrator = ORBIT_INTEGRATOR;
    ts->stop = job->stop;
    ts->rtol = o.rtol;
    ts->atol = o.atol;
    ts->ctrl_root = dyn_track_ref_root;
    ts->on_ctrl_root = dyn_track_ref_restart;
    ocp_sample(res, 0.0, x, u);
    ts->ctrl_x0[0] = 0.0;
    ts->ctrl_x0[1] = res->omega_opt;
    /* Settled by the cheaper explicit one-step method: the start only has to lie within
     * Newton's reach of the orbit. The transient at a loose tolerance: the loop contracts
     * (its multipliers about 0.3 a cycle), and the last cycles at the orbit's tolerance
     * take the loose run's error out (docs/whole_run_speed.md). */
    dyn_sim_setup settle = *ts;
    settle.integrator = dyn_sim_default_integrator();
    dyn_sim_stats sst;
    if (dyn_simulate_settle(&settle, x, TRACK_SETTLE_LOOSE * T, TRACK_SETTLE_RTOL,
                            TRACK_SETTLE_TIGHT * T, &sst, err, errlen) != 0 ||
        sst.status != DYN_SIM_OK)
        return 0;
    memcpy(x, sst.x_end, 4 * sizeof *x);
    memcpy(x + 4, sst.xc_end, 2 * sizeof *x);
    /* The phase within its cycle: finite differences in it stay small. */
    x[4] = fmod(x[4], 2.0 * M_PI);
    fl->shift[DSG_FLOQUET_TRACK][4] = 2.0 * M_PI;
    dyn_monodromy_options *ot = &fl->options[DSG_FLOQUET_TRACK];
    *ot = o;
    ot->ctrl_root_jumps = 1;
    /* By the explicit pair, which restarts at full order after each of the loop's events,
     * its sensitivities held to the state's tolerance: looser, they moved the multipliers
     * ten times more than BDF's did (docs/whole_run_speed.md). */
    ot->explicit_rk = 1;
    fl->ran[DSG_FLOQUET_TRACK] = 1;
    return dyn_floquet_orbit(ts, x, T, 1, fl->shift[DSG_FLOQUET_TRACK], ot,
                             &fl->cycle[DSG_FLOQUET_TRACK], err, errlen) != 0;
}

/* Appends cycle k's name to a ";"-separated list. */
static void append_name(char *buf, size_t len, int k)
{
    size_t at = strlen(buf);
    snprintf(buf + at, len - at, "%s%s", at ? ";" : "", dsg_floquet_cycle_names[k]);
}

/* The row's Floquet columns from the cycles that ran. */
static void floquet_row(const dsg_floquet *fl, dsg_row *row)
{
    double *col[DSG_FLOQUET_CYCLES] = {&row->floquet_ff_max, &row->floquet_nl_max,
                                       &row->floquet_track_max};
    row->floquet_unstable[0] = '\0';
    row->floquet_no_orbit[0] = '\0';
    for (int k = 0; k < DSG_FLOQUET_CYCLES; k++) {
        const dyn_floquet *c = &fl->cycle[k];
        if (!fl->ran[k] || c->status != DYN_SIM_OK)
            continue;
        *col[k] = c->max_modulus;
        /* An orbit Newton did not close: said in the row, its multipliers kept. */
        double size = 0.0;
        for (int j = 0; j < 4; j++)
            size = fmax(size, fabs(c->x0[j]));
        if (!(c->residual <= ORBIT_RESIDUAL_MAX * size))
            append_name(row->floquet_no_orbit, sizeof row->floquet_no_orbit, k);
        /* On or outside the unit circle: said in the row, never hidden. */
        if (c->max_modulus >= 1.0 - UNIT_CIRCLE_TOL)
            append_name(row->floquet_unstable, sizeof row->floquet_unstable, k);
    }
}

dsg_status dsg_floquet_gait(const dsg_job *job, const ocp_result *res, dsg_row *row,
                            dsg_floquet *fl)
{
    const dsg_gait *g = job->gait;
    memset(fl, 0, sizeof *fl);
    fl->gait = res;
    fl->options[DSG_FLOQUET_FF] = fl->options[DSG_FLOQUET_NL] = options();
    char err[256];
    double x[DYN_SIM_NX] = {0};
    int st = open_loop(job, g, res, fl, x, err, sizeof err);
    st |= natural_loop(job, g, row, fl, x, err, sizeof err);
    int tr = track_loop(job, res, row, fl, x, err, sizeof err);
    if (tr < 0 || st || tr) {
        dsg_row_set_status(row, DSG_STATUS_FLOQUET, "setup_failed");
        return row->code;
    }
    floquet_row(fl, row);
    return DSG_STATUS_OK;
}

void dsg_floquet_free(dsg_floquet *fl)
{
    dsg_reference_free(&fl->reference);
}
