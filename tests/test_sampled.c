/* The controller sampled as a robot runs it (SPEC 10.3): as its rate grows the sampled
 * start scenario converges to the continuous one at the first order of a zero-order hold;
 * a loop too slow or too late does not entrain; and its measurement noise is a function of
 * the seed alone. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "solved_walk.h"

/* The start scenario sampled as sm (continuous: NULL): its tail (period s, error rad,
 * effort N m) and, against the continuous run's samples ref (NULL: none), the largest
 * difference of the angles at the recorded samples (rad). */
static dyn_track_run start_run(const solved_walk *s, const dyn_track_sampling *sm, double f[4],
                               const dyn_track_run *ref)
{
    dyn_track_scenario sc = dsg_track_start_scenario(&s->job, &s->res, &s->row);
    sc.sampling = sm;
    dyn_track_run run;
    char err[256];
    assert_int_equal(dyn_track_simulate(&s->tr, &sc, &run, err, sizeof err), 0);
    assert_int_equal(run.stats.status, DYN_SIM_OK);
    dyn_track_tail(&run, 10, &f[0], &f[1], &f[2]);
    f[3] = 0.0;
    for (int k = 0; ref && k < run.n_samples && k < ref->n_samples; k++)
        for (int i = 1; i <= 2; i++)
            f[3] = fmax(f[3], fabs(run.samples[(size_t)k * DYN_TRACK_COLS + i] -
                                   ref->samples[(size_t)k * DYN_TRACK_COLS + i]));
    return run;
}

/* The torque held over a sample is the zero-order hold of the continuous law, exact for
 * the held drive: the motion, its period and its effort approach the continuous loop's at
 * first order in the sample time; the tracking error, a norm of a deviation near zero, at
 * least as fast. */
static void test_sampled_converges_at_first_order(void **state)
{
    solved_walk *s = *state;
    double cont[4], d[3][4];
    static const double rates[3] = {4000.0, 8000.0, 16000.0};
    dyn_track_run c = start_run(s, NULL, cont, NULL);
    for (int r = 0; r < 3; r++) {
        dyn_track_sampling sm = {.gait = &s->g, .rate = rates[r]};
        double f[4];
        dyn_track_run run = start_run(s, &sm, f, &c);
        dyn_track_run_free(&run);
        for (int k = 0; k < 3; k++)
            d[r][k] = fabs(f[k] - cont[k]);
        d[r][3] = f[3];
    }
    dyn_track_run_free(&c);
    static const char *const names[4] = {"period", "error", "effort", "motion"};
    for (int k = 0; k < 4; k++) {
        double p1 = log2(d[0][k] / d[1][k]), p2 = log2(d[1][k] / d[2][k]);
        printf("%-6s off the continuous loop at 4, 8, 16 kHz: %.3e %.3e %.3e: orders %.2f %.2f\n",
               names[k], d[0][k], d[1][k], d[2][k], p1, p2);
        assert_true(p1 > 0.8 && p2 > 0.8);
        if (k != 1)
            assert_true(p1 < 1.3 && p2 < 1.3);
    }
}

/* At 1 kHz the loop settles; at 20 Hz (a sample every 8 % of a cycle) it does not, nor with
 * a measurement half a period old. */
static void test_slow_or_late_loops_do_not_entrain(void **state)
{
    solved_walk *s = *state;
    double T = s->res.T_opt;
    assert_int_equal(dsg_track_settles(&s->job, &s->res, &s->row, 1000.0, 0.0), 1);
    assert_int_equal(dsg_track_settles(&s->job, &s->res, &s->row, 20.0, 0.0), 0);
    assert_int_equal(dsg_track_settles(&s->job, &s->res, &s->row, 1000.0, 0.5 * T), 0);
}

/* The start scenario with measurement noise and quantisation, as its recorded samples. */
static dyn_track_run noisy_run(const solved_walk *s, unsigned long long seed)
{
    dyn_track_sampling sm = {.gait = &s->g,
                             .rate = 500.0,
                             .delay = 2e-3,
                             .noise_angle = 1e-3,
                             .noise_velocity = 1e-2,
                             .quantum = 2.0 * M_PI / 4096.0,
                             .seed = seed};
    dyn_track_scenario sc = dsg_track_start_scenario(&s->job, &s->res, &s->row);
    sc.sampling = &sm;
    sc.t_end = 10.0 * s->res.T_opt;
    dyn_track_run run;
    char err[256];
    assert_int_equal(dyn_track_simulate(&s->tr, &sc, &run, err, sizeof err), 0);
    return run;
}

static void test_same_seed_same_run(void **state)
{
    solved_walk *s = *state;
    dyn_track_run a = noisy_run(s, 7), b = noisy_run(s, 7), c = noisy_run(s, 8);
    size_t bytes = (size_t)a.n_samples * DYN_TRACK_COLS * sizeof *a.samples;
    assert_int_equal(a.n_samples, b.n_samples);
    assert_memory_equal(a.samples, b.samples, bytes);
    assert_true(c.n_samples != a.n_samples || memcmp(a.samples, c.samples, bytes) != 0);
    dyn_track_run_free(&a);
    dyn_track_run_free(&b);
    dyn_track_run_free(&c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sampled_converges_at_first_order),
        cmocka_unit_test(test_slow_or_late_loops_do_not_entrain),
        cmocka_unit_test(test_same_seed_same_run),
    };
    return cmocka_run_group_tests(tests, solved_walk_setup, solved_walk_teardown);
}
