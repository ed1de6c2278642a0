/* A test fixture: the nominal walking gait (F_w 100 N) solved once, with its reference, its
 * entrainment controller and that controller as the runtime's gait (unbounded), for the
 * group set-ups of the controller tests. */
#ifndef SOLVED_WALK_H
#define SOLVED_WALK_H

#include "dsg_config.h"
#include "dsg_reference.h"
#include "dsg_summary.h"
#include "dsg_track.h"

typedef struct {
    dsg_config cfg;
    dsg_job job; /* of gait 0 of cfg */
    dsg_row row;
    ocp_result res;
    dsg_reference ref;
    dyn_tracker tr;
    struct gaitctl_gait g;
} solved_walk;

/* cmocka group set-up and tear-down: *state is the solved_walk. */
int solved_walk_setup(void **state);
int solved_walk_teardown(void **state);

#endif
