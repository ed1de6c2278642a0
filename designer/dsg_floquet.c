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

/* The orbits' simulations with CVODE BDF, the method of the monodromy's sensitivities
 * (CVODES): the open loop plays the collocation torque in time, kinked at every node, and
 * only with BDF does its period map pass the finite-difference cross-check (test_floquet,
 * README). */
static const dyn_sim_integrator *const ORBIT_INTEGRATOR = &dyn_sim_bdf;

/* The tracked loop's sensitivities over the state's tolerance (dyn_monodromy_options). */
static const double TRACK_SENS_TOL = 100.0;

/* Monodromy tolerances: tight enough that finite differences of one period agree. */
static dyn_monodromy_options options(void)
{
    return dyn_monodromy_options_default();
}

int dsg_floquet_gait(const dsg_config *cfg, int gi, const ocp_result *res, dsg_row *row,
                     dsg_floquet *fl)
{
    const dsg_gait *g = &cfg->gaits[gi];
    memset(fl, 0, sizeof *fl);
    fl->gait = res;
    dyn_monodromy_options o = options();
    char err[256];
    double T = res->T_opt;

    /* Open loop: the cycle from an eighth of the period, away from every event (the gait
     * starts at a turning point on the contact boundary). */
    fl->t0 = T / 8.0;
    fl->setup[DSG_FLOQUET_FF] = (dyn_sim_setup){.model = &g->model,
                                                .contact = &g->contact,
                                                .feedback = feed_forward,
                                                .feedback_ctx = fl,
                                                .actuation = &g->actuation,
                                                .integrator = ORBIT_INTEGRATOR,
                                                .rtol = o.rtol,
                                                .atol = o.atol,
                                                .max_events = 100000,
                                                .stop = cfg->stop};
    double x[DYN_SIM_NX] = {0}, u[2];
    ocp_sample(res, fl->t0, x, u);
    fl->options[DSG_FLOQUET_FF] = fl->options[DSG_FLOQUET_NL] = o;
    int st =
        dyn_floquet_orbit(&fl->setup[DSG_FLOQUET_FF], x, T, 0, NULL, &fl->options[DSG_FLOQUET_FF],
                          &fl->cycle[DSG_FLOQUET_FF], err, sizeof err);
    fl->ran[DSG_FLOQUET_FF] = st == 0;

    /* The natural oscillation, its gain held where the amplitude loop left it. */
    dyn_sim_status ns = dyn_natural_steady(&g->model, &g->contact, row->mode_ql, row->omega_ql,
                                           &g->actuation, &fl->natural, x);
    if (ns == DYN_SIM_OK && isfinite(row->omega_nl)) {
        fl->setup[DSG_FLOQUET_NL] = (dyn_sim_setup){.model = &g->model,
                                                    .contact = &g->contact,
                                                    .feedback = dyn_natural_feedback,
                                                    .feedback_ctx = &fl->natural,
                                                    .actuation = &g->actuation,
                                                    .integrator = ORBIT_INTEGRATOR,
                                                    .rtol = o.rtol,
                                                    .atol = o.atol,
                                                    .max_events = 100000,
                                                    .stop = cfg->stop};
        st |= dyn_floquet_orbit(&fl->setup[DSG_FLOQUET_NL], x, 2.0 * M_PI / row->omega_nl, 1, NULL,
                                &fl->options[DSG_FLOQUET_NL], &fl->cycle[DSG_FLOQUET_NL], err,
                                sizeof err);
        fl->ran[DSG_FLOQUET_NL] = 1;
    }

    /* The entrainment loop, settled from the gait's start: state, phase, frequency. */
    if (dsg_reference_init(&fl->reference, res, err, sizeof err)) {
        snprintf(row->status, sizeof row->status, "floquet:setup_failed");
        return 1;
    }
    dsg_tracker(cfg, gi, row, &fl->reference, &fl->tracker);
    dyn_sim_setup *ts = &fl->setup[DSG_FLOQUET_TRACK];
    dyn_track_setup(&fl->tracker, &g->model, &g->contact, &fl->loop, ts);
    ts->integrator = ORBIT_INTEGRATOR;
    ts->stop = cfg->stop;
    ts->rtol = o.rtol;
    ts->atol = o.atol;
    ts->ctrl_root = dyn_track_ref_root;
    ts->on_ctrl_root = dyn_track_ref_restart;
    ocp_sample(res, 0.0, x, u);
    ts->ctrl_x0[0] = 0.0;
    ts->ctrl_x0[1] = res->omega_opt;
    /* Settled by the cheaper explicit one-step method: the start only has to lie within
     * Newton's reach of the orbit. */
    dyn_sim_setup settle = *ts;
    settle.integrator = dyn_sim_default_integrator();
    dyn_sim_stats sst;
    if (dyn_simulate(&settle, x, 20.5 * T, NULL, &sst, err, sizeof err) == 0 &&
        sst.status == DYN_SIM_OK) {
        memcpy(x, sst.x_end, 4 * sizeof *x);
        memcpy(x + 4, sst.xc_end, 2 * sizeof *x);
        /* The phase within its cycle: finite differences in it stay small. */
        x[4] = fmod(x[4], 2.0 * M_PI);
        fl->shift[DSG_FLOQUET_TRACK][4] = 2.0 * M_PI;
        dyn_monodromy_options *ot = &fl->options[DSG_FLOQUET_TRACK];
        *ot = o;
        ot->ctrl_root_jumps = 1;
        /* Held to the state's tolerance the sensitivities, not the state, would set the
         * steps; looser, the monodromy stays within what test_floquet asks (README). */
        ot->sens_tol = TRACK_SENS_TOL;
        st |= dyn_floquet_orbit(ts, x, T, 1, fl->shift[DSG_FLOQUET_TRACK], ot,
                                &fl->cycle[DSG_FLOQUET_TRACK], err, sizeof err);
        fl->ran[DSG_FLOQUET_TRACK] = 1;
    }
    if (st) {
        snprintf(row->status, sizeof row->status, "floquet:setup_failed");
        return 1;
    }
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
        if (!(c->residual <= ORBIT_RESIDUAL_MAX * size)) {
            size_t len = strlen(row->floquet_no_orbit);
            snprintf(row->floquet_no_orbit + len, sizeof row->floquet_no_orbit - len, "%s%s",
                     len ? ";" : "", dsg_floquet_cycle_names[k]);
        }
        /* On or outside the unit circle: said in the row, never hidden. */
        if (c->max_modulus >= 1.0 - UNIT_CIRCLE_TOL) {
            size_t len = strlen(row->floquet_unstable);
            snprintf(row->floquet_unstable + len, sizeof row->floquet_unstable - len, "%s%s",
                     len ? ";" : "", dsg_floquet_cycle_names[k]);
        }
    }
    return 0;
}

void dsg_floquet_free(dsg_floquet *fl)
{
    dsg_reference_free(&fl->reference);
}
