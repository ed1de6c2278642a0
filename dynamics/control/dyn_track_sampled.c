#include "dyn_track_sampled_impl.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* xorshift64*: the noise's stream, reproducible from its seed alone. */
static double uniform(unsigned long long *s)
{
    *s ^= *s >> 12;
    *s ^= *s << 25;
    *s ^= *s >> 27;
    return (double)((*s * 2685821657736338717ULL) >> 11) * (1.0 / 9007199254740992.0);
}

/* A standard normal draw (Box-Muller). */
static double gaussian(unsigned long long *s)
{
    double u = uniform(s), v = uniform(s);
    return sqrt(-2.0 * log(u > 0.0 ? u : 1e-300)) * cos(2.0 * M_PI * v);
}

static void held_feedback(void *ctx, double t, const double x[4], const double *xc, double u[2],
                          double du_dx[2][4], double *du_dxc)
{
    (void)t;
    (void)x;
    (void)xc;
    const dyn_track_loop *c = ctx;
    u[0] = c->u_held[0];
    u[1] = c->u_held[1];
    memset(du_dx, 0, 2 * sizeof du_dx[0]);
    if (du_dxc)
        memset(du_dxc, 0, 4 * sizeof *du_dxc);
}

/* psi' = p + d (t - t_k), omega' = d: the runtime's rule between its samples. */
static void held_oscillator(void *ctx, double t, const double x[4], const double *xc, double *dxc,
                            double *jac)
{
    (void)x;
    (void)xc;
    const dyn_track_loop *c = ctx;
    dxc[0] = c->dpsi_held + c->domega_held * (t - c->t_held);
    dxc[1] = c->domega_held;
    if (jac)
        memset(jac, 0, 2 * 6 * sizeof *jac);
}

/* A sample: the measurement as a robot's sensors give it, the runtime's step, its torque
 * held on the joints (B u). */
static void sample_ctl(void *ctx, double t, const double xm[4])
{
    dyn_track_loop *c = ctx;
    const dyn_track_sampling *sm = c->sampling;
    double q[2], dq[2], u[2] = {0.0, 0.0};
    for (int i = 0; i < 2; i++) {
        q[i] = xm[i] + (sm->noise_angle > 0.0 ? sm->noise_angle * gaussian(&c->rng) : 0.0);
        dq[i] =
            xm[2 + i] + (sm->noise_velocity > 0.0 ? sm->noise_velocity * gaussian(&c->rng) : 0.0);
        if (sm->quantum > 0.0)
            q[i] = sm->quantum * nearbyint(q[i] / sm->quantum);
    }
    if (gaitctl_step(&c->ctl, 1.0 / sm->rate, q, dq, u) != GAITCTL_OK)
        u[0] = u[1] = 0.0;
    if (sm->gait->actuation == GAITCTL_HIP) {
        c->u_held[0] = u[0];
        c->u_held[1] = -u[0];
    } else {
        c->u_held[0] = u[0];
        c->u_held[1] = u[1];
    }
    c->t_held = t;
    c->dpsi_held = c->ctl.dpsi;
    c->domega_held = c->ctl.domega;
}

int dyn_track_sampled_setup(dyn_track_loop *c, const dyn_track_scenario *sc, dyn_sim_setup *s,
                            char *err, size_t errlen)
{
    const dyn_track_sampling *sm = sc->sampling;
    if (!(sm->rate > 0.0) || !isfinite(sm->rate) || gaitctl_init(&c->ctl, sm->gait) ||
        gaitctl_reset(&c->ctl, sc->psi0, sc->omega0)) {
        snprintf(err, errlen, "the sampled controller cannot run at %g Hz", sm->rate);
        return -1;
    }
    c->sampling = sm;
    c->rng = sm->seed ^ 0x9E3779B97F4A7C15ULL;
    if (!c->rng)
        c->rng = 1;
    s->feedback = held_feedback;
    s->ctrl = held_oscillator;
    s->ctrl_root = NULL;
    s->on_ctrl_root = NULL;
    s->ctl_dt = 1.0 / sm->rate;
    s->ctl_delay = sm->delay;
    s->on_ctl = sample_ctl;
    /* Each sample restarts the integrator: a few steps each on top of the loop's own. */
    s->max_steps += (long)(8.0 * (sc->t_end - sc->t0) * sm->rate);
    return 0;
}
