/* Co-design (SPEC 9.1): a gait's robot parameters chosen with its gait at a demanded period,
 * alone (the gait's design: block) or shared by several gaits (the library's design:). */
#ifndef DSG_DESIGN_H
#define DSG_DESIGN_H

#include "dsg_config.h"
#include "dsg_job.h"
#include "dsg_sink.h"
#include "dsg_summary.h"
#include "ocp_solve.h"

/* The designed robot of one gait, for the rest of its pipeline (a job whose gait points
 * here): analysis, omega_nl, controller, resonance, files. The gait as it was when the
 * design failed before its robot. */
typedef struct {
    dsg_gait gait;
} dsg_designed;

/* The robot of gait g with the free parameters at `value` (one per entry of g->design.free):
 * its model and contact into out. Returns 0, or -1 with a message. */
int dsg_design_robot(const dsg_gait *g, const double *value, dsg_gait *out, char *err,
                     size_t errlen);

/* The design of the job's analysed gait (its design.active): the fixed-parameter solve at
 * the demanded period on the config's robot (effort_config), the design solve (own design,
 * by dsg_solve_with_fallback; warm may be NULL) or the fixed solve on the shared design's
 * robot, and the re-analysis on the designed robot. Fills the row's design columns, res
 * (the optimal gait on the designed robot, released by the caller either way) and out.
 * Returns DSG_STATUS_OK when done, else the row's status code (row->status says why). */
dsg_status dsg_design_gait(const dsg_job *job, const ocp_warm *warm, dsg_row *row, ocp_result *res,
                           dsg_designed *out);

/* The library's shared design (cfg->shared_design), solved before the gaits from their
 * analysed rows: the shared values go into the gaits' design (for dsg_design_gait), and
 * DIR/design.csv and DIR/design_gaits.csv are written (into sink instead, when not NULL). An
 * infeasible design sets its gaits' row status. Returns 0, 1 when the design failed, -1 with a
 * message when a file could not be written. */
int dsg_design_shared(dsg_config *cfg, dsg_row *rows, const char *dir, dsg_sink *sink, char *err,
                      size_t errlen);

/* The files a shared design writes: design.csv, design_gaits.csv (NULL-terminated). */
extern const char *const dsg_design_files[];

#endif
