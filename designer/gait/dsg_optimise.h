/* The optimal gait of one analysed gait (SPEC 4): the optimiser's problem and its solve. */
#ifndef DSG_OPTIMISE_H
#define DSG_OPTIMISE_H

#include "dsg_config.h"
#include "dsg_job.h"
#include "dsg_summary.h"
#include "ocp_solve.h"

/* The optimiser's problem for analysed gait g (row: its analysis): plant, contact, the
 * quasi-linear oscillation as guess. */
ocp_problem dsg_gait_problem(const dsg_gait *g, const dsg_row *row);

/* dsg_gait_problem of gait gi of cfg. */
ocp_problem dsg_ocp_problem(const dsg_config *cfg, int gi, const dsg_row *row);

/* From a solved neighbour a gait converges in a handful of iterations; a warm solve is
 * capped at this many (when its options allow more) rather than left to wander. */
enum { DSG_WARM_MAX_ITER = 100 };

/* Solves prob with opt from `warm` (NULL: cold), a warm solve capped at DSG_WARM_MAX_ITER
 * iterations; when that fails (an ocp_solve error, or a status other than ok) and opt's
 * stop flag and deadline allow, again cold from the natural oscillation with opt's own
 * max_iter: a neighbour's solution can be a poor start (far from this gait, or infeasible
 * for it). res holds the last solve, its iterations and solve_ms those of both. Returns the
 * last ocp_solve's return value; res is released by the caller (ocp_result_free) either way. */
int dsg_solve_with_fallback(const ocp_problem *prob, const ocp_options *opt, const ocp_warm *warm,
                            ocp_result *res, char *err, size_t errlen);

/* Optimal gait of the job's gait (analysed into row) by dsg_solve_with_fallback into res and
 * row. Returns DSG_STATUS_OK when it solved, else the row's status code (row->status says
 * why). `warm` may be NULL. res is released by the caller (ocp_result_free) either way. */
dsg_status dsg_optimise_gait(const dsg_job *job, const ocp_warm *warm, dsg_row *row,
                             ocp_result *res);

/* The torque the job's gait needs without its bound u_max: the optimum's peak |u| and its
 * RMS (N m) from one cold solve with the bound lifted (for the hint of a gait whose u_max
 * made the problem infeasible). Returns 0, or -1 (both NaN) when that solve failed too. */
int dsg_torque_needed(const dsg_job *job, const dsg_row *row, double *peak, double *rms);

#endif
