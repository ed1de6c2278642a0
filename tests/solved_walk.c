#include "solved_walk.h"

#include <stdlib.h>
#include <string.h>

#include "dsg_freq.h"
#include "dsg_optimise.h"

static const char walk_yaml[] =
    "library: t\ngaits:\n  - { name: walk, type: walking, alpha: 0.4, F_w: 100 }\n";

int solved_walk_setup(void **state)
{
    solved_walk *s = calloc(1, sizeof *s);
    char err[512];
    if (!s || dsg_config_load_data(walk_yaml, strlen(walk_yaml), "test", &s->cfg, err, sizeof err))
        return -1;
    s->job = dsg_job_of(&s->cfg, 0);
    if (dsg_analyze_gait(&s->cfg, 0, &s->row) ||
        dsg_optimise_gait(&s->job, NULL, &s->row, &s->res) ||
        dsg_reference_init(&s->ref, &s->res, err, sizeof err))
        return -1;
    dsg_tracker(s->job.gait, s->job.control, &s->row, &s->ref, &s->tr);
    dsg_track_runtime_gait(&s->tr, &s->ref, &s->g);
    *state = s;
    return 0;
}

int solved_walk_teardown(void **state)
{
    solved_walk *s = *state;
    dsg_reference_free(&s->ref);
    ocp_result_free(&s->res);
    dsg_config_free(&s->cfg);
    free(s);
    return 0;
}
