#include "dyn_sim_sampler_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Time of measurement j: ctl_delay before sample j. */
static double tap_time(const dyn_sim_sampler *p, long j)
{
    return p->t0 + (double)j * p->s->ctl_dt - p->s->ctl_delay;
}

int dyn_sim_sampler_init(dyn_sim_sampler *p, const dyn_sim_setup *s, double t0, const double *x0,
                         char *err, size_t errlen)
{
    memset(p, 0, sizeof *p);
    p->s = s;
    p->on = s->ctl_dt > 0.0 && s->on_ctl;
    if (!p->on)
        return 0;
    if (!(s->ctl_delay >= 0.0) || !isfinite(s->ctl_delay)) {
        snprintf(err, errlen, "bad controller delay %g s", s->ctl_delay);
        return -1;
    }
    p->t0 = t0;
    p->cap = (int)ceil(s->ctl_delay / s->ctl_dt) + 2;
    p->meas = malloc((size_t)p->cap * sizeof *p->meas);
    if (!p->meas) {
        snprintf(err, errlen, "out of memory for %d pending measurements", p->cap);
        return -1;
    }
    /* A delay longer than the history so far measures the initial state. */
    while (p->k_tap < p->cap && tap_time(p, p->k_tap) <= t0) {
        memcpy(p->meas[p->k_tap % p->cap], x0, sizeof p->meas[0]);
        p->k_tap++;
    }
    return 0;
}

double dyn_sim_sampler_next(const dyn_sim_sampler *p)
{
    return p->on ? p->t0 + (double)p->k * p->s->ctl_dt : INFINITY;
}

void dyn_sim_sampler_tap(dyn_sim_sampler *p, const dyn_sim_integrator *ig, void *mem, double t1)
{
    if (!p->on)
        return;
    double v[DYN_SIM_NX];
    for (; p->k_tap < p->k + p->cap; p->k_tap++) {
        double ts = tap_time(p, p->k_tap);
        if (ts > t1)
            break;
        if (ig->dense(mem, ts, v) < 0)
            memset(v, 0, sizeof v);
        memcpy(p->meas[p->k_tap % p->cap], v, sizeof p->meas[0]);
    }
}

void dyn_sim_sampler_fire(dyn_sim_sampler *p, double t)
{
    p->s->on_ctl(p->s->feedback_ctx, t, p->meas[p->k % p->cap]);
    p->k++;
}

void dyn_sim_sampler_free(dyn_sim_sampler *p)
{
    free(p->meas);
    memset(p, 0, sizeof *p);
}
