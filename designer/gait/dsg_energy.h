/* The energy of a gait (SPEC 10.2): positive actuator work, mean power, cost of transport
 * and, with a motor model, electrical energy, from the optimal cycle and from the tracked
 * one, both through the one quadrature of dyn_energy. */
#ifndef DSG_ENERGY_H
#define DSG_ENERGY_H

#include "dsg_config.h"
#include "dsg_job.h"
#include "dsg_summary.h"
#include "dyn_track.h"
#include "ocp_solve.h"

/* Samples per collocation interval of the optimal cycle fed to the quadrature. */
enum { DSG_ENERGY_SAMPLES = 64 };

/* The actuators' figures of the job's gait's solved cycle res into row: u_peak, u_at_bound,
 * work_pos, power_mean, cot, and energy_elec, cot_elec with a motor. */
void dsg_energy_optimal(const dsg_job *job, const ocp_result *res, dsg_row *row);

/* The positive actuator work per cycle of a solved cycle (J), NaN when unsolved. */
double dsg_energy_work_pos(dyn_actuation_type type, const ocp_result *res);

/* track_work_pos: the positive work per cycle over the last n cycles of a tracked run (J),
 * NaN when it has fewer. */
double dsg_energy_tracked(const dsg_gait *g, const dyn_track_run *run, int n);

#endif
