/* The sample clock of a sampled controller (SPEC 10.3), private to the simulator: the
 * sample times t0 + k ctl_dt, the measurements taken ctl_delay earlier from the
 * integrator's dense output, held until their sample. */
#ifndef DYN_SIM_SAMPLER_IMPL_H
#define DYN_SIM_SAMPLER_IMPL_H

#include <stddef.h>

#include "dyn_sim.h"
#include "dyn_sim_integrator.h"

typedef struct {
    const dyn_sim_setup *s;
    int on;            /* ctl_dt > 0 and on_ctl set */
    double t0;         /* s, the clock's origin */
    long k;            /* next sample */
    long k_tap;        /* next measurement to take */
    int cap;           /* measurements pending at most */
    double (*meas)[4]; /* measurement of sample j at j % cap */
} dyn_sim_sampler;

/* The clock of setup s from (t0, x0): measurements before t0 are x0. Returns 0, or -1 with
 * a message (out of memory). */
int dyn_sim_sampler_init(dyn_sim_sampler *p, const dyn_sim_setup *s, double t0, const double *x0,
                         char *err, size_t errlen);

/* The next sample time (s), INFINITY when the clock is off. */
double dyn_sim_sampler_next(const dyn_sim_sampler *p);

/* Takes the measurements that fall in the step just taken, up to t1, from dense output. */
void dyn_sim_sampler_tap(dyn_sim_sampler *p, const dyn_sim_integrator *ig, void *mem, double t1);

/* The sample at t (the next sample time): on_ctl with its measurement. */
void dyn_sim_sampler_fire(dyn_sim_sampler *p, double t);

void dyn_sim_sampler_free(dyn_sim_sampler *p);

#endif
