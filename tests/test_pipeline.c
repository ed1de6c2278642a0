/* The pipeline on the built-in library against the targets of the simulation and control
 * issue: omega_nl against omega_opt and amp_nl against alpha (two independent routes to the
 * natural gait: simulation of the exact model, optimisation of the smoothed one), and the
 * entrainment controller's start, push and mismatch scenarios. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "dsg_config.h"
#include "dsg_freq.h"
#include "dsg_gait.h"
#include "dsg_outputs.h"

static void test_builtin_targets(void **state)
{
    (void)state;
    dsg_config cfg;
    char err[512], dir[] = "/tmp/gd-test-pipeline-XXXXXX";
    assert_non_null(mkdtemp(dir));
    assert_int_equal(dsg_config_load_data(dsg_builtin_paper_yaml, dsg_builtin_paper_yaml_len,
                                          "<built-in>", &cfg, err, sizeof err),
                     0);
    printf("%-10s %9s %9s %7s %8s %8s %8s %6s %7s %9s %s\n", "gait", "omega_nl", "omega_opt",
           "amp%", "period%", "err/a%", "effort%", "settle", "push", "mis_T", "track");
    for (int i = 0; i < cfg.n_gaits; i++) {
        dsg_row r;
        assert_int_equal(dsg_analyze_gait(&cfg, i, &r), 0);
        assert_int_equal(dsg_run_gait(&cfg, i, dir, NULL, &r, NULL), 0);
        double a = cfg.gaits[i].contact.alpha;
        double dT = (r.track_period - r.T_opt) / r.T_opt;
        double dU = (r.track_effort_rms - r.effort_rms) / r.effort_rms;
        printf("%-10s %9.5f %9.5f %7.3f %8.4f %8.4f %8.4f %6d %7.3f %9.6f %s\n", cfg.gaits[i].name,
               r.omega_nl, r.omega_opt, 100.0 * (r.amp_nl - a) / a, 100.0 * dT,
               100.0 * r.track_err_rms / a, 100.0 * dU, r.track_settle_cycles, r.track_push_cycles,
               r.track_mis_period, r.track_status);
        assert_string_equal(r.status, "ok");
        assert_true(fabs(r.omega_nl - r.omega_opt) / r.omega_opt < 0.01);
        assert_true(fabs(r.amp_nl - a) / a < 0.05);
        assert_true(fabs(dT) < 0.005);
        assert_true(r.track_err_rms < 0.02 * a);
        assert_true(fabs(dU) < 0.05);
        assert_true(r.track_settle_cycles >= 0);
        assert_true(isfinite(r.track_push_cycles) && r.track_push_cycles <= 5.0);
        assert_string_equal(r.track_status, "ok");
        assert_true(isfinite(r.track_mis_period) && isfinite(r.track_mis_effort_rms));
        /* The mismatched plant has a stiffer contact and more damping: the loop entrains to
         * its own, different, natural frequency and pays for the damping in torque. */
        assert_true(fabs(r.track_mis_period - r.T_opt) / r.T_opt > 0.005);
        assert_true(r.track_mis_effort_rms > r.effort_rms);
        char path[600];
        snprintf(path, sizeof path, "%s/%s_track.csv", dir, cfg.gaits[i].name);
        FILE *f = fopen(path, "r");
        assert_non_null(f);
        char line[256];
        assert_non_null(fgets(line, sizeof line, f));
        assert_string_equal(line, "t,q1,q2,dq1,dq2,u1,u2,phi1,phi2,psi,omega_c\n");
        fclose(f);
        dsg_remove_gait_outputs(dir, cfg.gaits[i].name);
    }
    dsg_config_free(&cfg);
    assert_int_equal(rmdir(dir), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_builtin_targets)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
