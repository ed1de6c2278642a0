/* What to do about a failed gait: a hint per failure status, naming the stage that failed
 * and the config key that governs it, with the numbers the analysis suggests. */
#ifndef DSG_HINT_H
#define DSG_HINT_H

#include "dsg_config.h"
#include "dsg_summary.h"

/* The torque a gait needs without its bound (N m; NaN: not asked, or not found). */
typedef struct {
    double peak, rms;
} dsg_need;

/* row->hint from row's status and track status, for gait gi of cfg (the config's gait,
 * before any design); "" when the gait is ok. need: what dsg_torque_needed found. */
void dsg_row_hint(const dsg_config *cfg, int gi, const dsg_need *need, dsg_row *row);

/* Whether a failed solve asks for the torque it needs: an Ipopt failure other than its
 * iteration limit (a bound u_max below the gait's torque makes the problem infeasible). */
int dsg_hint_wants_torque(const dsg_row *row);

/* Empties (NaN) the columns of the optimum that a failed solve leaves meaningless. */
void dsg_row_blank_failed_solve(dsg_row *row);

#endif
