/* The warm-then-cold solve of a gait (dsg_solve_with_fallback, through dsg_optimise_gait):
 * the iterations it reports against those of the separate solves it is made of. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "dsg_config.h"
#include "dsg_freq.h"
#include "dsg_job.h"
#include "dsg_optimise.h"

/* A walking gait whose stages converge in fewer than its 15 iterations from the natural
 * oscillation (a warm start is capped at DSG_WARM_MAX_ITER only above that). */
static const char walk_yaml[] =
    "library: t\ngaits:\n"
    "  - { name: walk, type: walking, alpha: 0.4, F_w: 100, max_iter: 15 }\n";

typedef struct {
    dsg_config cfg;
    dsg_job job;
    dsg_row row;
    ocp_problem prob;
    ocp_options opt;
    ocp_result cold; /* the gait from its natural oscillation */
} walk;

static int walk_setup(void **state)
{
    static walk w;
    char err[512];
    if (dsg_config_load_data(walk_yaml, strlen(walk_yaml), "test", &w.cfg, err, sizeof err) ||
        dsg_analyze_gait(&w.cfg, 0, &w.row))
        return -1;
    w.job = dsg_job_of(&w.cfg, 0);
    w.prob = dsg_gait_problem(w.job.gait, &w.row);
    w.opt = dsg_job_options(&w.job);
    if (ocp_solve(&w.prob, &w.opt, NULL, &w.cold, err, sizeof err) ||
        dsg_status_of_solve(&w.cold) != DSG_STATUS_OK)
        return -1;
    *state = &w;
    return 0;
}

static int walk_teardown(void **state)
{
    walk *w = *state;
    ocp_result_free(&w->cold);
    dsg_config_free(&w->cfg);
    return 0;
}

/* A start far from the gait: the optimum's point mirrored and stretched, its multipliers
 * of the wrong sign and size (as a distant neighbour's can be). */
static void far_start(const ocp_warm *from, ocp_warm *w)
{
    assert_int_equal(ocp_warm_copy(w, from), 0);
    for (int k = 0; k < w->n; k++)
        w->x[k] *= -10.0;
    for (int k = 0; k < w->m; k++)
        w->lambda[k] *= -1e6;
}

static void test_failed_warm_start_is_solved_cold_counting_both(void **state)
{
    walk *w = *state;
    ocp_warm far = {0};
    far_start(&w->cold.warm, &far);
    ocp_result alone;
    char err[256];
    assert_int_equal(ocp_solve(&w->prob, &w->opt, &far, &alone, err, sizeof err), 0);
    dsg_row row = w->row;
    ocp_result res;
    dsg_status st = dsg_optimise_gait(&w->job, &far, &row, &res);
    printf("warm alone: %s after %d iterations; cold: %d; the gait: %s, %d iterations\n",
           alone.status_text, alone.iterations, w->cold.iterations, row.status, row.iterations);
    assert_int_not_equal(dsg_status_of_solve(&alone), DSG_STATUS_OK);
    assert_int_equal(st, DSG_STATUS_OK);
    assert_int_equal(row.code, DSG_STATUS_OK);
    assert_int_equal(row.iterations, alone.iterations + w->cold.iterations);
    assert_int_equal(res.iterations, row.iterations);
    /* The optimum is the cold solve's, to the bit. */
    assert_true(row.T_opt == w->cold.T_opt);
    assert_true(row.effort_rms == w->cold.effort_rms);
    ocp_result_free(&alone);
    ocp_result_free(&res);
    ocp_warm_free(&far);
}

static void test_warm_start_that_solves_is_not_solved_again(void **state)
{
    walk *w = *state;
    /* A near start: the optimum's point 5 % off, as a neighbour's. */
    ocp_warm near = {0};
    assert_int_equal(ocp_warm_copy(&near, &w->cold.warm), 0);
    for (int k = 0; k < near.n; k++)
        near.x[k] *= 1.05;
    ocp_result alone;
    char err[256];
    assert_int_equal(ocp_solve(&w->prob, &w->opt, &near, &alone, err, sizeof err), 0);
    dsg_row row = w->row;
    ocp_result res;
    assert_int_equal(dsg_optimise_gait(&w->job, &near, &row, &res), DSG_STATUS_OK);
    printf("warm alone: %s after %d iterations; the gait: %d iterations\n", alone.status_text,
           alone.iterations, row.iterations);
    assert_int_equal(dsg_status_of_solve(&alone), DSG_STATUS_OK);
    assert_int_equal(row.iterations, alone.iterations);
    assert_true(row.T_opt == alone.T_opt);
    ocp_result_free(&alone);
    ocp_result_free(&res);
    ocp_warm_free(&near);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_failed_warm_start_is_solved_cold_counting_both),
        cmocka_unit_test(test_warm_start_that_solves_is_not_solved_again),
    };
    return cmocka_run_group_tests(tests, walk_setup, walk_teardown);
}
