/* The entrainment-controller scenarios of SPEC 5.2 for one optimal gait: start, push and
 * model mismatch, and their summary figures. */
#ifndef DSG_TRACK_H
#define DSG_TRACK_H

#include "dsg_config.h"
#include "dsg_reference.h"
#include "dsg_summary.h"
#include "dyn_track.h"
#include "ocp_solve.h"

/* The entrainment controller of gait gi on the reference ref of its solved gait: the
 * default gains, or the config's, playing back ref by phase (ref must outlive tr). */
void dsg_tracker(const dsg_config *cfg, int gi, const dsg_row *row, const dsg_reference *ref,
                 dyn_tracker *tr);

/* Runs the scenarios on the solved gait res (gait gi) into row; start receives the start
 * scenario's run for the gait's files (released by the caller with dyn_track_run_free;
 * empty when it could not be set up). Returns 0, or 1 when the start scenario could not
 * run to its end. */
int dsg_track_gait(const dsg_config *cfg, int gi, const ocp_result *res, dsg_row *row,
                   dyn_track_run *start);

#endif
