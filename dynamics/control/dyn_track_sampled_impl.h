/* The sampled controller's closed loop (dyn_track_scenario.sampling), private to the
 * controller room: the plant holds the runtime's torque between samples, and the
 * oscillator's phase and frequency follow the drive the runtime holds, so that the
 * recorded phase is the robot's. */
#ifndef DYN_TRACK_SAMPLED_IMPL_H
#define DYN_TRACK_SAMPLED_IMPL_H

#include <stddef.h>

#include "dyn_track.h"

/* Turns s, the continuous loop of c, into the sampled one of sc->sampling, the runtime at
 * the scenario's phase and frequency. Returns 0, or -1 with a message. */
int dyn_track_sampled_setup(dyn_track_loop *c, const dyn_track_scenario *sc, dyn_sim_setup *s,
                            char *err, size_t errlen);

#endif
