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

void dyn_natural_loop(const dyn_model *m, const dyn_contact *c, const double mode[2],
                      const dyn_actuation *act, dyn_natural_fb *fb, dyn_sim_setup *s)
{
    *fb = (dyn_natural_fb){
        .model = m, .z = {1.0, mode[1] / mode[0]}, .alpha = c->alpha, .gain_p = 2.0, .gain_i = 0.3};
    *s = (dyn_sim_setup){.model = m,
                         .contact = c,
                         .feedback = dyn_natural_feedback,
                         .feedback_ctx = fb,
                         .actuation = act,
                         .ctrl_root = dyn_natural_root,
                         .on_ctrl_root = dyn_natural_turn,
                         .max_events = 200000};
}

/* Largest fraction of [a, b] one leg spends stuck, from a log's stuck intervals. */
static double stuck_fraction(const dyn_sim_log *log, double a, double b)
{
    double in[2] = {0.0, 0.0};
    for (int k = 0; k + 2 < log->n_stuck; k += 3) {
        int leg = (int)log->stuck[k];
        double t0 = fmax(log->stuck[k + 1], a), t1 = fmin(log->stuck[k + 2], b);
        if (t1 > t0)
            in[leg] += t1 - t0;
    }
    return fmax(in[0], in[1]) / (b - a);
}

/* omega_nl and amp_nl of the last `cycles` periods of a log; returns the spread. */
static double measure_tail(const dyn_sim_log *log, const dyn_natural_fb *fb, int cycles,
                           dyn_nl_result *r)
{
    int last = log->n_crossings - 1;
    double T = (log->crossings[last] - log->crossings[last - cycles]) / cycles;
    r->omega_nl = 2.0 * M_PI / T;
    r->stick_fraction = stuck_fraction(log, log->crossings[last - cycles], log->crossings[last]);
    /* Mean gait-mode amplitude over the turning points of the measured cycles. */
    double amp = 0.0;
    int k0 = fb->n_turn_eta > 2 * cycles ? fb->n_turn_eta - 2 * cycles : 0;
    for (int j = k0; j < fb->n_turn_eta; j++)
        amp += fb->turn_eta[j];
    r->amp_nl = fb->n_turn_eta > k0 ? amp / (fb->n_turn_eta - k0) : NAN;
    /* How far the measured cycles are from one periodic orbit. */
    double d = 0.0;
    for (int j = last - cycles; j < last; j++)
        d = fmax(d, fabs(log->crossings[j + 1] - log->crossings[j] - T) / T);
    for (int j = k0; j < fb->n_turn_eta; j++)
        d = fmax(d, fabs(fb->turn_eta[j] - r->amp_nl) / fb->alpha);
    return d;
}

static void add_stats(dyn_sim_stats *sum, const dyn_sim_stats *st)
{
    sum->stuck_time[0] += st->stuck_time[0];
    sum->stuck_time[1] += st->stuck_time[1];
    sum->status = st->status;
    memcpy(sum->message, st->message, sizeof sum->message);
    sum->steps += st->steps;
    sum->rejected += st->rejected;
    sum->rhs_evals += st->rhs_evals;
    sum->jac_evals += st->jac_evals;
    sum->events += st->events;
    sum->t_end += st->t_end;
    sum->max_straddle = fmax(sum->max_straddle, st->max_straddle);
    memcpy(sum->x_end, st->x_end, sizeof sum->x_end);
}

dyn_sim_status dyn_measure_omega_nl(const dyn_nl_setup *p, dyn_nl_result *r)
{
    const dyn_contact *c = p->contact;
    int cycles = p->cycles;
    memset(r, 0, sizeof *r);
    r->omega_nl = r->amp_nl = r->spread = r->stick_fraction = NAN;
    dyn_natural_fb fb;
    dyn_sim_setup s;
    dyn_natural_loop(p->model, c, p->mode, p->actuation, &fb, &s);
    s.integrator = p->integrator;
    s.rtol = p->rtol > 0.0 ? p->rtol : DYN_NL_RTOL;
    s.atol = 1e-2 * s.rtol;
    s.stop = p->stop;
    /* At rest at a turning point of the gait mode at full amplitude: the quasi-linear
     * oscillation (and the optimal gait) start there, and the orbit passes close by, so
     * only the amplitude regulation and the other mode's residue have to settle. */
    double x0[4] = {c->alpha * fb.z[0], c->alpha * fb.z[1], 0.0, 0.0};
    double T0 = 2.0 * M_PI / p->omega0;
    s.max_stuck = 2.0 * T0; /* a leg stuck through two whole cycles: no gait */
    /* Chunks of a couple more cycles than are measured, each tested for one periodic orbit.
     * Near the edge of stability (a walking gait with a large F_w) the in-phase mode,
     * damped only by mu, can take minutes to die out: up to 260 s in all. */
    double chunk = (cycles + 2) * T0, t_max = 260.0;
    dyn_sim_stats st;
    for (int k = 0, n_chunks = (int)ceil(t_max / chunk); k < n_chunks; k++) {
        dyn_sim_log log = {0};
        char err[200];
        fb.n_turn_eta = 0;
        if (dyn_simulate(&s, x0, chunk, &log, &st, err, sizeof err)) {
            free(fb.turn_eta);
            dyn_sim_log_free(&log);
            r->stats.status = DYN_SIM_SOLVER_ERROR;
            return DYN_SIM_SOLVER_ERROR;
        }
        add_stats(&r->stats, &st);
        memcpy(x0, st.x_end, sizeof x0);
        if (st.status != DYN_SIM_OK || log.n_crossings <= cycles) {
            dyn_sim_log_free(&log);
            break;
        }
        r->spread = measure_tail(&log, &fb, cycles, r);
        dyn_sim_log_free(&log);
        if (r->spread < 1e-3)
            break;
    }
    free(fb.turn_eta);
    if (r->stats.status == DYN_SIM_SLIDING)
        r->stick_fraction = fmax(r->stats.stuck_time[0], r->stats.stuck_time[1]) / r->stats.t_end;
    return r->stats.status;
}
