/* The natural frequencies of one gait: linear and quasi-linear from the modes (SPEC 3),
 * omega_nl from the simulated natural oscillation (SPEC 5.1). */
#ifndef DSG_FREQ_H
#define DSG_FREQ_H

#include "dsg_config.h"
#include "dsg_job.h"
#include "dsg_summary.h"

/* Starts row for gait gi (dsg_row_init) and fills its natural-frequency analysis. Returns
 * 0, or -1 (row->status says why). */
int dsg_analyze_gait(const dsg_config *cfg, int gi, dsg_row *row);

/* The same for gait g alone (dsg_row_init_gait): a designed robot's. */
int dsg_analyze_one(const dsg_gait *g, dsg_row *row);

/* omega_nl and amp_nl of the job's gait by simulating the natural-oscillation feedback
 * (SPEC 5.1) with the exact contact. Returns DSG_STATUS_OK, or the code of the reason in
 * row->status. */
dsg_status dsg_natural_gait(const dsg_job *job, dsg_row *row);

/* A simulation's status as a row says it: prefix, then "sim:solver_error: <the integrator's
 * own text>" or dyn_sim_status_text, made one CSV field (',' to ';'). Returns the code of s
 * (dsg_status_of_sim). */
dsg_status dsg_sim_status(char *buf, size_t len, const char *prefix, dyn_sim_status s,
                          const char *message);

#endif
