/* The optimal gait of one analysed gait (SPEC 4): the optimiser's problem and its solve. */
#ifndef DSG_OPTIMISE_H
#define DSG_OPTIMISE_H

#include "dsg_config.h"
#include "dsg_summary.h"
#include "ocp_solve.h"

/* The optimiser's problem for analysed gait gi: plant, contact, the quasi-linear
 * oscillation as guess. */
ocp_problem dsg_ocp_problem(const dsg_config *cfg, int gi, const dsg_row *row);

/* Optimal gait of gait gi (after dsg_analyze_gait) into res and row. Returns 0 when it
 * solved, 1 when it failed (row->status says why). `warm` may be NULL. res is released by
 * the caller (ocp_result_free) either way. */
int dsg_optimise_gait(const dsg_config *cfg, int gi, const ocp_warm *warm, dsg_row *row,
                      ocp_result *res);

/* The torque gait gi needs without its bound u_max: the optimum's peak |u| and its RMS
 * (N m) from one cold solve with the bound lifted (for the hint of a gait whose u_max made
 * the problem infeasible). Returns 0, or -1 (both NaN) when that solve failed too. */
int dsg_torque_needed(const dsg_config *cfg, int gi, const dsg_row *row, double *peak, double *rms);

#endif
