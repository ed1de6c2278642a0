/* The pipeline of one gait: optimal gait (SPEC 4), omega_nl (SPEC 5.1), the controller's
 * scenarios (SPEC 5.2), then the gait's files (dsg_outputs.h). */
#ifndef DSG_GAIT_H
#define DSG_GAIT_H

#include "dsg_config.h"
#include "dsg_sink.h"
#include "dsg_summary.h"
#include "ocp_solve.h"

/* The whole pipeline for one analysed gait (row from dsg_analyze_gait), its files into dir,
 * or into sink when it is not NULL (then dir is not used and no image is drawn). `warm`
 * (may be NULL) starts the optimiser from a neighbour's solution; `warm_out` (may be NULL)
 * receives this one's when it solved. Returns 0 when done, 1 when it failed. */
int dsg_run_gait(const dsg_config *cfg, int gi, const char *dir, dsg_sink *sink,
                 const ocp_warm *warm, dsg_row *row, ocp_warm *warm_out);

#endif
