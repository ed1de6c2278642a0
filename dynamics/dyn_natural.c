#include "dyn_natural.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void dyn_natural_feedback(void *ctx, double t, const double x[4], const double *xc, double u[2],
                          double du_dx[2][4], double *du_dxc)
{
    (void)t;
    (void)xc;
    (void)du_dxc;
    const dyn_natural_fb *fb = ctx;
    double Jz[2], zJz = dyn_gait_direction(fb->model, fb->z, Jz);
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
    dyn_sim_append(&fb->turn_eta, &fb->n_turn_eta, &fb->cap_turn_eta, fabs(eta));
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
