/* The pipeline on the built-in library, run once for a group of tests, one property each:
 * omega_nl against omega_opt and amp_nl against alpha (two independent routes to the
 * natural gait: simulation of the exact model, optimisation of the smoothed one), the
 * entrainment controller's start, push and mismatch scenarios, and its convergence: the
 * slowest Floquet multiplier of the tracked gait and the period of each cycle of the start
 * scenario (from <gait>_track_cycles.csv) against T_opt. */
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
#include "dsg_optimise.h"
#include "dsg_outputs.h"
#include "dsg_track.h"

/* The built-in library run once for the group: its rows and its gaits' files. */
enum { MAX_GAITS = 16 };
typedef struct {
    dsg_config cfg;
    dsg_row rows[MAX_GAITS];
    char dir[64];
} library;

static int library_setup(void **state)
{
    library *L = calloc(1, sizeof *L);
    char err[512];
    if (!L)
        return -1;
    snprintf(L->dir, sizeof L->dir, "/tmp/gd-test-pipeline-XXXXXX");
    if (!mkdtemp(L->dir) || dsg_config_load_data(dsg_builtin_paper_yaml, dsg_builtin_paper_yaml_len,
                                                 "<built-in>", &L->cfg, err, sizeof err))
        return -1;
    /* The resonance curves and the controller's margins are not looked at here
     * (test_resonance, test_report and test_sampled check them). */
    L->cfg.resonance.points = 0;
    L->cfg.margins = 0;
    if (L->cfg.n_gaits > MAX_GAITS)
        return -1;
    printf("%-10s %9s %9s %7s %8s %8s %8s %6s %7s %9s %s\n", "gait", "omega_nl", "omega_opt",
           "amp%", "period%", "err/a%", "effort%", "settle", "push", "mis_T", "track");
    for (int i = 0; i < L->cfg.n_gaits; i++) {
        dsg_row *r = &L->rows[i];
        if (dsg_analyze_gait(&L->cfg, i, r) ||
            dsg_run_gait(&L->cfg, i, L->dir, NULL, NULL, r, NULL))
            return -1;
        double a = L->cfg.gaits[i].contact.alpha;
        printf("%-10s %9.5f %9.5f %7.3f %8.4f %8.4f %8.4f %6d %7.3f %9.6f %s\n",
               L->cfg.gaits[i].name, r->omega_nl, r->omega_opt, 100.0 * (r->amp_nl - a) / a,
               100.0 * (r->track_period - r->T_opt) / r->T_opt, 100.0 * r->track_err_rms / a,
               100.0 * (r->track_effort_rms - r->effort_rms) / r->effort_rms,
               r->track_settle_cycles, r->track_push_cycles, r->track_mis_period, r->track_status);
    }
    *state = L;
    return 0;
}

static int library_teardown(void **state)
{
    library *L = *state;
    for (int i = 0; i < L->cfg.n_gaits; i++)
        dsg_remove_gait_outputs(L->dir, L->cfg.gaits[i].name);
    int rc = rmdir(L->dir);
    dsg_config_free(&L->cfg);
    free(L);
    return rc;
}

/* A gait's file in the library's directory, opened past its header (returned in head). */
static FILE *gait_file(const library *L, int i, const char *suffix, char *head, size_t len)
{
    char path[600];
    snprintf(path, sizeof path, "%s/%s%s", L->dir, L->cfg.gaits[i].name, suffix);
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    assert_non_null(fgets(head, (int)len, f));
    return f;
}

static void test_every_gait_and_its_tracking_ok(void **state)
{
    library *L = *state;
    for (int i = 0; i < L->cfg.n_gaits; i++) {
        const dsg_row *r = &L->rows[i];
        assert_string_equal(r->status, "ok");
        assert_string_equal(r->track_status, "ok");
    }
}

/* Two independent routes to the natural gait: the simulated exact model and the optimum of
 * the smoothed one. */
static void test_omega_nl_within_1pc_of_omega_opt(void **state)
{
    library *L = *state;
    for (int i = 0; i < L->cfg.n_gaits; i++) {
        const dsg_row *r = &L->rows[i];
        assert_true(fabs(r->omega_nl - r->omega_opt) / r->omega_opt < 0.01);
    }
}

static void test_amp_nl_within_5pc_of_alpha(void **state)
{
    library *L = *state;
    for (int i = 0; i < L->cfg.n_gaits; i++) {
        const dsg_row *r = &L->rows[i];
        double a = L->cfg.gaits[i].contact.alpha;
        assert_true(fabs(r->amp_nl - a) / a < 0.05);
    }
}

static void test_tracked_period_within_half_pc_of_T_opt(void **state)
{
    library *L = *state;
    for (int i = 0; i < L->cfg.n_gaits; i++) {
        const dsg_row *r = &L->rows[i];
        assert_true(fabs(r->track_period - r->T_opt) / r->T_opt < 0.005);
    }
}

static void test_tracking_error_under_2pc_of_alpha(void **state)
{
    library *L = *state;
    for (int i = 0; i < L->cfg.n_gaits; i++) {
        const dsg_row *r = &L->rows[i];
        assert_true(r->track_err_rms < 0.02 * L->cfg.gaits[i].contact.alpha);
    }
}

/* A natural gait needs almost no feedback: the tracked torque is the optimum's. */
static void test_tracked_effort_within_5pc_of_optimum(void **state)
{
    library *L = *state;
    for (int i = 0; i < L->cfg.n_gaits; i++) {
        const dsg_row *r = &L->rows[i];
        assert_true(fabs(r->track_effort_rms - r->effort_rms) / r->effort_rms < 0.05);
    }
}

static void test_start_scenario_settles(void **state)
{
    library *L = *state;
    for (int i = 0; i < L->cfg.n_gaits; i++) {
        const dsg_row *r = &L->rows[i];
        assert_true(r->track_settle_cycles >= 0);
    }
}

static void test_push_recovered_within_5_cycles(void **state)
{
    library *L = *state;
    for (int i = 0; i < L->cfg.n_gaits; i++) {
        const dsg_row *r = &L->rows[i];
        assert_true(isfinite(r->track_push_cycles) && r->track_push_cycles <= 5.0);
    }
}

/* The mismatched plant has a stronger contact: the loop moves to where that plant's torque
 * is least, a different period for walking (whose natural frequency moves with the contact
 * force; jogging's hardly does). */
static void test_mismatch_moves_the_walking_period(void **state)
{
    library *L = *state;
    for (int i = 0; i < L->cfg.n_gaits; i++) {
        const dsg_row *r = &L->rows[i];
        assert_true(isfinite(r->track_mis_period));
        if (L->cfg.gaits[i].contact.type == DYN_GAIT_WALKING)
            assert_true(fabs(r->track_mis_period - r->T_opt) / r->T_opt > 0.005);
    }
}

/* ... and more damping, which it pays for in torque. */
static void test_mismatch_costs_torque(void **state)
{
    library *L = *state;
    for (int i = 0; i < L->cfg.n_gaits; i++) {
        const dsg_row *r = &L->rows[i];
        assert_true(isfinite(r->track_mis_effort_rms) && r->track_mis_effort_rms > r->effort_rms);
    }
}

static void test_track_csv_has_its_header(void **state)
{
    library *L = *state;
    for (int i = 0; i < L->cfg.n_gaits; i++) {
        char line[256];
        FILE *f = gait_file(L, i, "_track.csv", line, sizeof line);
        fclose(f);
        assert_string_equal(line, "t,q1,q2,dq1,dq2,u1,u2,phi1,phi2,psi,omega_c\n");
    }
}

/* The entrainment loop contracts at least by half a cycle. */
static void test_tracked_loop_contracts_by_half(void **state)
{
    library *L = *state;
    for (int i = 0; i < L->cfg.n_gaits; i++) {
        const dsg_row *r = &L->rows[i];
        assert_true(r->floquet_track_max <= 0.5);
    }
}

/* From the 10th cycle of the start on, every period is within 0.2 % of T_opt. */
static void test_periods_from_the_10th_cycle_within_0_2pc(void **state)
{
    library *L = *state;
    for (int i = 0; i < L->cfg.n_gaits; i++) {
        const dsg_row *r = &L->rows[i];
        char line[256];
        FILE *f = gait_file(L, i, "_track_cycles.csv", line, sizeof line);
        int cycle, late = 0;
        double t0, period, worst = 0.0;
        while (fscanf(f, "%d,%lf,%lf,%*f,%*f", &cycle, &t0, &period) == 3)
            if (cycle >= 9) {
                worst = fmax(worst, fabs(period - r->T_opt) / r->T_opt);
                late++;
            }
        fclose(f);
        printf("%-10s periods of cycles 10 to %d within %.2e of T_opt\n", L->cfg.gaits[i].name,
               late + 9, worst);
        assert_true(late >= 20);
        assert_true(worst <= 0.002);
    }
}

/* An orbit the row claims found is periodic: its trivial multiplier (index -1 of an
 * autonomous cycle) is 1. */
static void test_trivial_multipliers_are_one(void **state)
{
    library *L = *state;
    for (int i = 0; i < L->cfg.n_gaits; i++) {
        const dsg_row *r = &L->rows[i];
        char line[256], name[16];
        FILE *f = gait_file(L, i, "_floquet.csv", line, sizeof line);
        int index, trivial = 0;
        double re, im;
        while (fscanf(f, "%15[^,],%d,%lf,%lf,%*f\n", name, &index, &re, &im) == 4)
            if (index == -1) {
                printf("%-10s %-5s trivial multiplier %.9f\n", L->cfg.gaits[i].name, name, re);
                if (strstr(r->floquet_no_orbit, name) == NULL)
                    assert_true(hypot(re - 1.0, im) < 1e-6);
                trivial++;
            }
        fclose(f);
        assert_int_equal(trivial, 2);
    }
}

/* Every orbit of the built-in library closes (walk_F150's nl once did not). */
static void test_every_orbit_closes(void **state)
{
    library *L = *state;
    for (int i = 0; i < L->cfg.n_gaits; i++) {
        const dsg_row *r = &L->rows[i];
        assert_string_equal(r->floquet_no_orbit, "");
    }
}

/* The simulated figures of one solved gait with the config's integrator. */
static void simulate_gait(const dsg_config *cfg, int gi, const ocp_result *res, dsg_row *r)
{
    dyn_track_run start;
    dsg_job job = dsg_job_of(cfg, gi);
    dsg_natural_gait(&job, r);
    dsg_margins margins;
    assert_int_equal(dsg_track_gait(&job, res, r, &start, &margins), 0);
    dyn_track_run_free(&start);
}

/* |a - b| relative to the larger of them, or to scale if that is larger: a tracking error
 * (1e-5 to 1e-2 rad) is a difference of states of size alpha, accurate to rtol alpha. */
static void assert_close(const char *gait, const char *what, double a, double b, double scale,
                         double rtol)
{
    double d = a == b ? 0.0 : fabs(a - b) / fmax(fmax(fabs(a), fabs(b)), scale); /* 0 and 0 */
    printf("  %-10s %-22s bdf %.12g erk %.12g rel %.1e\n", gait, what, a, b, d);
    if (!(d <= rtol))
        fail_msg("%s %s: bdf %.12g and erk %.12g differ by %.2e relative", gait, what, a, b, d);
}

/* Two integrators, one answer: at rtol 1e-11 every simulated figure of the built-in library
 * (omega_nl, amp_nl and the controller's) agrees between CVODE BDF and ARKODE ERK to 1e-6
 * relative (tracking errors relative to alpha). */
static void test_integrators_agree(void **state)
{
    (void)state;
    dsg_config cfg;
    char err[512];
    assert_int_equal(dsg_config_load_data(dsg_builtin_paper_yaml, dsg_builtin_paper_yaml_len,
                                          "<built-in>", &cfg, err, sizeof err),
                     0);
    cfg.sim_rtol = 1e-11;
    for (int i = 0; i < cfg.n_gaits; i++) {
        dsg_row r[2];
        ocp_result res;
        assert_int_equal(dsg_analyze_gait(&cfg, i, &r[0]), 0);
        dsg_job job = dsg_job_of(&cfg, i);
        assert_int_equal(dsg_optimise_gait(&job, NULL, &r[0], &res), 0);
        r[1] = r[0];
        const char *names[2] = {"bdf", "erk"};
        for (int k = 0; k < 2; k++) {
            cfg.sim_integrator = dyn_sim_integrator_named(names[k]);
            simulate_gait(&cfg, i, &res, &r[k]);
            assert_string_equal(r[k].status, "ok");
            assert_string_equal(r[k].track_status, "ok");
        }
        const char *g = cfg.gaits[i].name;
        double al = cfg.gaits[i].contact.alpha;
        const struct {
            const char *name;
            double a, b, scale;
        } v[] = {
            {"omega_nl", r[0].omega_nl, r[1].omega_nl, 0.0},
            {"amp_nl", r[0].amp_nl, r[1].amp_nl, 0.0},
            {"track_period", r[0].track_period, r[1].track_period, 0.0},
            {"track_err_rms", r[0].track_err_rms, r[1].track_err_rms, al},
            {"track_effort_rms", r[0].track_effort_rms, r[1].track_effort_rms, 0.0},
            {"track_settle_cycles", r[0].track_settle_cycles, r[1].track_settle_cycles, 0.0},
            {"track_push_cycles", r[0].track_push_cycles, r[1].track_push_cycles, 0.0},
            {"track_push_err_peak", r[0].track_push_err_peak, r[1].track_push_err_peak, al},
            {"track_mis_period", r[0].track_mis_period, r[1].track_mis_period, 0.0},
            {"track_mis_err_rms", r[0].track_mis_err_rms, r[1].track_mis_err_rms, al},
            {"track_mis_effort_rms", r[0].track_mis_effort_rms, r[1].track_mis_effort_rms, 0.0}};
        for (size_t k = 0; k < sizeof v / sizeof v[0]; k++)
            assert_close(g, v[k].name, v[k].a, v[k].b, v[k].scale, 1e-6);
        ocp_result_free(&res);
    }
    dsg_config_free(&cfg);
}

/* The weak-spring robot of the sticking issue (leg_stiffness 60, hip_stiffness 150, F_w 200,
 * alpha 0.5), refused as `sliding` before: now simulated, with omega_nl, the stick fraction
 * and the controller's figures. */
static void test_weak_spring_gait(void **state)
{
    (void)state;
    static const char yaml[] = "library: weak\n"
                               "model: { leg_stiffness: 60, hip_stiffness: 150 }\n"
                               "gaits:\n"
                               "  - { name: weak, type: walking, alpha: 0.5, F_w: 200 }\n";
    dsg_config cfg;
    char err[512];
    assert_int_equal(dsg_config_load_data(yaml, sizeof yaml - 1, "weak", &cfg, err, sizeof err), 0);
    dsg_row r;
    ocp_result res;
    assert_int_equal(dsg_analyze_gait(&cfg, 0, &r), 0);
    dsg_job job = dsg_job_of(&cfg, 0);
    assert_int_equal(dsg_optimise_gait(&job, NULL, &r, &res), 0);
    simulate_gait(&cfg, 0, &res, &r);
    printf("weak springs: status %s, omega_nl %.6f (omega_opt %.6f), amp_nl %.4f, spread %.2e, "
           "stick_fraction %.3f; controller %s, period %.6f (T_opt %.6f), error %.2e rad\n",
           r.status, r.omega_nl, r.omega_opt, r.amp_nl, r.nl_spread, r.stick_fraction,
           r.track_status, r.track_period, r.T_opt, r.track_err_rms);
    assert_string_not_equal(r.status, "sliding");
    assert_true(isfinite(r.omega_nl) && isfinite(r.amp_nl) && isfinite(r.stick_fraction));
    assert_true(fabs(r.omega_nl - r.omega_opt) / r.omega_opt < 0.05);
    assert_string_equal(r.track_status, "ok");
    assert_true(fabs(r.track_period - r.T_opt) / r.T_opt < 0.01);
    ocp_result_free(&res);
    dsg_config_free(&cfg);
}

/* A long solve says so: with an interval shorter than an iteration every line names the
 * gait, the stage (1 of 2), an iteration counting up and the seconds; with one longer than
 * the solve there is none. */
static int count_progress(const char *yaml, double every_ms, int *ordered)
{
    dsg_config cfg;
    char err[512], dir[] = "/tmp/gd-test-progress-XXXXXX";
    assert_non_null(mkdtemp(dir));
    assert_int_equal(dsg_config_load_data(yaml, strlen(yaml), "progress", &cfg, err, sizeof err),
                     0);
    FILE *log = tmpfile();
    assert_non_null(log);
    cfg.progress = log;
    cfg.progress_ms = every_ms;
    dsg_row r;
    assert_int_equal(dsg_analyze_gait(&cfg, 0, &r), 0);
    assert_int_equal(dsg_run_gait(&cfg, 0, dir, NULL, NULL, &r, NULL), 0);
    rewind(log);
    char line[256];
    int n = 0, last_stage = 0, last_it = -1;
    *ordered = 1;
    while (fgets(line, sizeof line, log)) {
        int stage, of, it;
        double s;
        if (sscanf(line, "  free: still solving: optimum, stage %d of %d, iteration %d, %lf s",
                   &stage, &of, &it, &s) != 4) {
            printf("not a progress line: %s", line);
            *ordered = 0;
            continue;
        }
        if (of != 2 || stage < last_stage || (stage == last_stage && it <= last_it) || s < 0)
            *ordered = 0;
        last_stage = stage;
        last_it = it;
        n++;
    }
    fclose(log);
    dsg_config_free(&cfg);
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(system(cmd), 0);
    return n;
}

static void test_long_solve_says_so(void **state)
{
    (void)state;
    static const char yaml[] = "library: progress\n"
                               "analysis: { resonance: { points: 0 }, floquet: false }\n"
                               "animation: { cycles: 0 }\n"
                               "ocp: { coarse_intervals: 0 }\n"
                               "gaits:\n  - { name: free, type: free, alpha: 0.4 }\n";
    int ordered;
    int often = count_progress(yaml, 1e-6, &ordered);
    printf("progress lines: %d at every iteration, in order: %s\n", often, ordered ? "yes" : "no");
    assert_true(often >= 2);
    assert_true(ordered);
    assert_int_equal(count_progress(yaml, 1e9, &ordered), 0);
}

int main(void)
{
    const struct CMUnitTest built_in[] = {
        cmocka_unit_test(test_every_gait_and_its_tracking_ok),
        cmocka_unit_test(test_omega_nl_within_1pc_of_omega_opt),
        cmocka_unit_test(test_amp_nl_within_5pc_of_alpha),
        cmocka_unit_test(test_tracked_period_within_half_pc_of_T_opt),
        cmocka_unit_test(test_tracking_error_under_2pc_of_alpha),
        cmocka_unit_test(test_tracked_effort_within_5pc_of_optimum),
        cmocka_unit_test(test_start_scenario_settles),
        cmocka_unit_test(test_push_recovered_within_5_cycles),
        cmocka_unit_test(test_mismatch_moves_the_walking_period),
        cmocka_unit_test(test_mismatch_costs_torque),
        cmocka_unit_test(test_track_csv_has_its_header),
        cmocka_unit_test(test_tracked_loop_contracts_by_half),
        cmocka_unit_test(test_periods_from_the_10th_cycle_within_0_2pc),
        cmocka_unit_test(test_trivial_multipliers_are_one),
        cmocka_unit_test(test_every_orbit_closes)};
    const struct CMUnitTest others[] = {cmocka_unit_test(test_integrators_agree),
                                        cmocka_unit_test(test_weak_spring_gait),
                                        cmocka_unit_test(test_long_solve_says_so)};
    int failed =
        cmocka_run_group_tests_name("built-in library", built_in, library_setup, library_teardown);
    return failed + cmocka_run_group_tests_name("others", others, NULL, NULL);
}
