/* Co-design (SPEC 9.1) against independent values: Ipopt's derivative checker with free
 * parameters, first-order optimality by central differences of fixed-parameter solves, a
 * grid of fixed-parameter solves, the harmonic analysis of the free gait, warm starts along
 * a sweep of the demanded period. */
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
#include "dsg_design.h"
#include "dsg_freq.h"
#include "dsg_optimise.h"
#include "dsg_run.h"

typedef struct {
    dsg_config cfg;
    dsg_row rows[8];
} fixture;

static void load(fixture *fx, const char *yaml)
{
    char err[512];
    if (dsg_config_load_data(yaml, strlen(yaml), "test", &fx->cfg, err, sizeof err))
        fail_msg("%s", err);
    for (int i = 0; i < fx->cfg.n_gaits && i < 8; i++)
        assert_int_equal(dsg_analyze_gait(&fx->cfg, i, &fx->rows[i]), 0);
}

/* The gait's design problem (free parameters, demanded period). */
static ocp_problem design_problem(const fixture *fx, int gi)
{
    const dsg_gait *g = &fx->cfg.gaits[gi];
    ocp_problem p = dsg_ocp_problem(&fx->cfg, gi, &fx->rows[gi]);
    p.period = g->design.period;
    p.leg_stiffness = g->design.leg_stiffness;
    p.hip_stiffness = g->design.hip_stiffness;
    p.n_free = g->design.n_free;
    memcpy(p.free, g->design.free, sizeof p.free);
    return p;
}

/* Runs Ipopt's second-order derivative checker on the problem(s) at the natural guess (one
 * gait, or a shared design of n gaits) and asserts that it found no wrong entry. A coarse
 * mesh (its cost grows with the square of the variables) has every kind of entry. */
static void check_derivatives(const ocp_problem *probs, int n, const ocp_free *shared, int n_shared,
                              const ocp_options *base)
{
    char path[] = "/tmp/gd-design-dercheck-XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    close(fd);
    ocp_options o = *base;
    o.intervals = 8;
    o.coarse_intervals = 0;
    o.n_stages = 1;
    o.schedule[0] = (dyn_smoothing){.sigma_v = 0.05, .sigma_f = 1.0};
    o.max_iter = 0;
    o.derivative_test = 1;
    o.ipopt_output_file = path;
    ocp_result res[2];
    char err[256];
    const double w[2] = {1.0, 2.0};
    int st = n == 1 && !shared
                 ? ocp_solve(&probs[0], &o, NULL, &res[0], err, sizeof err)
                 : ocp_solve_shared(probs, w, n, shared, n_shared, &o, NULL, res, err, sizeof err);
    if (st)
        fail_msg("%s", err);
    for (int k = 0; k < n; k++)
        ocp_result_free(&res[k]);
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    char line[512];
    int clean = 0, checked = 0;
    while (fgets(line, sizeof line, f)) {
        clean |= strstr(line, "No errors detected by derivative checker") != NULL;
        checked |= strstr(line, "Starting derivative checker") != NULL;
        if (strstr(line, "Derivative checker detected") || strstr(line, "  *"))
            printf("%s", line);
    }
    fclose(f);
    unlink(path);
    assert_true(checked);
    assert_true(clean);
}

static const char walk_design_yaml[] =
    "library: t\n"
    "gaits:\n"
    "  - { name: w, type: walking, alpha: 0.4, F_w: 100,\n"
    "      design: { period: 0.62, free: { leg_stiffness: [20, 300], hip_stiffness: [20, 300],\n"
    "                                      F_w: [50, 200], gamma: [5000, 80000] } } }\n";

static void test_derivative_checker_walking_free_parameters(void **state)
{
    (void)state;
    fixture fx;
    load(&fx, walk_design_yaml);
    ocp_problem p = design_problem(&fx, 0);
    check_derivatives(&p, 1, NULL, 0, &fx.cfg.ocp);
    dsg_config_free(&fx.cfg);
}

static const char jog_design_yaml[] =
    "library: t\n"
    "gaits:\n"
    "  - { name: j, type: jogging, alpha: 0.4, delta: 0.3, gamma: 70000,\n"
    "      design: { period: 0.6, free: { leg_stiffness: [20, 300], hip_stiffness: [20, 300],\n"
    "                                     gamma: [10000, 200000], delta: [0.2, 0.5] } } }\n";

static void test_derivative_checker_jogging_free_parameters(void **state)
{
    (void)state;
    fixture fx;
    load(&fx, jog_design_yaml);
    ocp_problem p = design_problem(&fx, 0);
    check_derivatives(&p, 1, NULL, 0, &fx.cfg.ocp);
    dsg_config_free(&fx.cfg);
}

static void test_derivative_checker_shared_two_gaits(void **state)
{
    (void)state;
    fixture fx;
    load(&fx, (const char *)dsg_builtin_paper_yaml);
    ocp_problem p[2];
    const double T[2] = {0.66, 0.6};
    for (int k = 0; k < 2; k++) {
        p[k] = dsg_ocp_problem(&fx.cfg, k, &fx.rows[k]); /* walk_F100, jog_F100 */
        p[k].period = T[k];
        p[k].leg_stiffness = fx.cfg.physical.leg_stiffness;
        p[k].hip_stiffness = fx.cfg.physical.hip_stiffness;
    }
    const ocp_free shared[2] = {{OCP_KEY_LEG_STIFFNESS, 20.0, 300.0},
                                {OCP_KEY_HIP_STIFFNESS, 20.0, 300.0}};
    check_derivatives(p, 2, shared, 2, &fx.cfg.ocp);
    dsg_config_free(&fx.cfg);
}

/* Minimum effort of gait gi with its free parameters fixed at v (the fixed-parameter solve
 * the pipeline uses): the designed robot at v, T at the demanded period. */
static double fixed_effort(const fixture *fx, int gi, const double *v)
{
    dsg_gait g;
    char err[256];
    if (dsg_design_robot(&fx->cfg.gaits[gi], v, &g, err, sizeof err))
        fail_msg("%s", err);
    dsg_config one = fx->cfg;
    one.gaits = &g;
    one.n_gaits = 1;
    dsg_row row;
    assert_int_equal(dsg_analyze_gait(&one, 0, &row), 0);
    ocp_problem p = dsg_ocp_problem(&one, 0, &row);
    p.period = g.design.period;
    ocp_result r;
    assert_int_equal(ocp_solve(&p, &one.ocp, NULL, &r, err, sizeof err), 0);
    assert_string_equal(r.status_text, "ok");
    double e = r.effort_rms;
    ocp_result_free(&r);
    return e;
}

/* The design of gait gi: its values into v, its effort returned. */
static double design_of(const fixture *fx, int gi, double *v, int *at_bound)
{
    ocp_problem p = design_problem(fx, gi);
    ocp_result r;
    char err[256];
    assert_int_equal(ocp_solve(&p, &fx->cfg.ocp, NULL, &r, err, sizeof err), 0);
    assert_string_equal(r.status_text, "ok");
    for (int k = 0; k < r.n_free; k++) {
        v[k] = r.free_value[k];
        if (at_bound)
            at_bound[k] = r.free_at_bound[k];
    }
    double e = r.effort_rms;
    ocp_result_free(&r);
    return e;
}

/* A jogging gait whose optimal leg spring and contact spring are both interior. */
static const char interior_yaml[] =
    "library: t\n"
    "gaits:\n"
    "  - { name: j, type: jogging, alpha: 0.4, delta: 0.3, gamma: 70000,\n"
    "      design: { period: 0.66, free: { leg_stiffness: [20, 100], gamma: [1000, 5000] } } }\n";

/* At an interior design, dE/dp = 0: central differences (1 % steps) of the fixed-parameter
 * optimal effort in each free parameter, relative to E / p, vanish to 1e-4. */
static void test_interior_design_is_stationary(void **state)
{
    (void)state;
    fixture fx;
    load(&fx, interior_yaml);
    double v[2];
    int at[2];
    double e = design_of(&fx, 0, v, at);
    assert_false(at[0] || at[1]);
    for (int k = 0; k < 2; k++) {
        double h = 0.01 * v[k], vp[2] = {v[0], v[1]}, vm[2] = {v[0], v[1]};
        vp[k] += h;
        vm[k] -= h;
        double ep = fixed_effort(&fx, 0, vp), em = fixed_effort(&fx, 0, vm);
        double slope = (ep - em) / (2.0 * h) * v[k] / e;
        printf("design %s = %.8g: effort %.10g, (p/E) dE/dp = %.2e (E+ %.10g, E- %.10g)\n",
               ocp_key_name(fx.cfg.gaits[0].design.free[k].key), v[k], e, slope, ep, em);
        assert_true(fabs(slope) < 1e-4);
        assert_true(ep >= e * (1.0 - 1e-6) && em >= e * (1.0 - 1e-6));
    }
    dsg_config_free(&fx.cfg);
}

/* A walking gait whose best hip spring is interior and whose best saturation force is its
 * lower bound (a weaker contact costs less torque at this period). */
static const char grid_yaml[] =
    "library: t\n"
    "gaits:\n"
    "  - { name: w, type: walking, alpha: 0.4, F_w: 100,\n"
    "      design: { period: 0.66, free: { hip_stiffness: [40, 120], F_w: [10, 50] } } }\n";

/* The design is no worse than the best point of a 5 x 5 grid of fixed-parameter solves over
 * its bounds, and lies in that point's cell (within one grid step of it). */
static void test_design_beats_grid_and_lies_in_best_cell(void **state)
{
    (void)state;
    fixture fx;
    load(&fx, grid_yaml);
    double v[2];
    double e = design_of(&fx, 0, v, NULL);
    const ocp_free *f = fx.cfg.gaits[0].design.free;
    double best = INFINITY, at[2] = {NAN, NAN}, step[2];
    for (int k = 0; k < 2; k++)
        step[k] = (f[k].hi - f[k].lo) / 4.0;
    for (int a = 0; a < 5; a++)
        for (int b = 0; b < 5; b++) {
            double p[2] = {f[0].lo + a * step[0], f[1].lo + b * step[1]};
            double eg = fixed_effort(&fx, 0, p);
            if (eg < best) {
                best = eg;
                at[0] = p[0];
                at[1] = p[1];
            }
        }
    printf("design (%.6g, %.6g) effort %.10g; best grid point (%.6g, %.6g) effort %.10g\n", v[0],
           v[1], e, at[0], at[1], best);
    assert_true(e <= best * (1.0 + 1e-9));
    for (int k = 0; k < 2; k++)
        assert_true(fabs(v[k] - at[k]) <= step[k]);
    dsg_config_free(&fx.cfg);
}

/* Free gait (no contact), free leg_stiffness, demanded w: the harmonic balance of (1) with
 * q = alpha (1, -1) cos(w t) puts the anti-phase mode's resonance at w,
 * k_s = J w^2 - 2 k_c - m g l / 2, where the torque only cancels damping:
 * effort_rms = J alpha mu w. */
static void harmonic(double w)
{
    char yaml[512];
    snprintf(yaml, sizeof yaml,
             "library: t\n"
             "gaits:\n"
             "  - { name: f, type: free, alpha: 0.4,\n"
             "      design: { omega: %.17g, free: { leg_stiffness: [10, 500] } } }\n",
             w);
    fixture fx;
    load(&fx, yaml);
    dyn_physical ph = fx.cfg.physical;
    double J = ph.leg_mass * ph.leg_length * ph.leg_length / 3.0;
    double ks = J * w * w - 2.0 * ph.hip_stiffness - ph.leg_mass * ph.gravity * ph.leg_length / 2.0;
    double eff = J * 0.4 * ph.damping * w;
    double v[1] = {NAN};
    double e = design_of(&fx, 0, v, NULL);
    printf("w = %g: k_s %.10g (harmonic %.10g, rel %.1e), effort %.10g (harmonic %.10g, rel "
           "%.1e)\n",
           w, v[0], ks, fabs(v[0] / ks - 1.0), e, eff, fabs(e / eff - 1.0));
    assert_true(fabs(v[0] - ks) <= 1e-5 * ks);
    assert_true(fabs(e - eff) <= 1e-4 * eff);
    dsg_config_free(&fx.cfg);
}

static void test_free_gait_design_matches_harmonic_analysis(void **state)
{
    (void)state;
    harmonic(10.0);
    harmonic(12.0);
}

/* A sweep of the demanded period: a warm-start chain like any sweep. Its second gait is
 * designed once warm (from the first one's design) and once cold, for a group of tests. */
static const char period_sweep_yaml[] =
    "library: t\n"
    "gaits:\n"
    "  - { name: w, type: walking, alpha: 0.4, F_w: 100,\n"
    "      design: { period: 0.62, free: { hip_stiffness: [20, 300], F_w: [50, 200] } },\n"
    "      sweep: { design_period: [0.62, 0.63, 0.64] } }\n";

typedef struct {
    dsg_config cfg;
    ocp_result first, warm, cold;
} period_sweep;

static int period_sweep_setup(void **state)
{
    period_sweep *S = calloc(1, sizeof *S);
    char err[512];
    if (!S || dsg_config_load_data(period_sweep_yaml, strlen(period_sweep_yaml), "test", &S->cfg,
                                   err, sizeof err))
        return -1;
    dsg_row rows[2], cold_row;
    dsg_designed v;
    if (S->cfg.n_gaits < 2 || dsg_analyze_gait(&S->cfg, 0, &rows[0]) ||
        dsg_analyze_gait(&S->cfg, 1, &rows[1]))
        return -1;
    cold_row = rows[1];
    dsg_job job0 = dsg_job_of(&S->cfg, 0), job1 = dsg_job_of(&S->cfg, 1);
    if (dsg_design_gait(&job0, NULL, &rows[0], &S->first, &v) ||
        dsg_design_gait(&job1, &S->first.warm, &rows[1], &S->warm, &v) ||
        dsg_design_gait(&job1, NULL, &cold_row, &S->cold, &v))
        return -1;
    *state = S;
    return 0;
}

static int period_sweep_teardown(void **state)
{
    period_sweep *S = *state;
    ocp_result_free(&S->first);
    ocp_result_free(&S->warm);
    ocp_result_free(&S->cold);
    dsg_config_free(&S->cfg);
    free(S);
    return 0;
}

static void test_period_sweep_is_a_warm_chain(void **state)
{
    const period_sweep *S = *state;
    assert_int_equal(S->cfg.n_gaits, 3);
    assert_true(fabs(S->cfg.gaits[1].design.period - 0.63) < 1e-15);
    int from[3];
    dsg_warm_chains(&S->cfg, 5, 1, from);
    assert_int_equal(from[1], 0);
    assert_int_equal(from[2], 1);
}

static void test_period_sweep_warm_start_reaches_the_cold_design(void **state)
{
    const period_sweep *S = *state;
    const ocp_result *warm = &S->warm, *cold = &S->cold;
    printf("T = 0.63: hip_stiffness %.10g / %.10g, F_w %.10g / %.10g (warm / cold)\n",
           warm->free_value[0], cold->free_value[0], warm->free_value[1], cold->free_value[1]);
    for (int k = 0; k < 2; k++)
        assert_true(fabs(warm->free_value[k] - cold->free_value[k]) <= 1e-5 * cold->free_value[k]);
    assert_true(fabs(warm->effort_rms - cold->effort_rms) <= 1e-7 * cold->effort_rms);
}

static void test_period_sweep_warm_start_takes_fewer_iterations(void **state)
{
    const period_sweep *S = *state;
    printf("T = 0.63: warm %d iterations, cold %d\n", S->warm.iterations, S->cold.iterations);
    assert_true(S->warm.iterations < S->cold.iterations);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_derivative_checker_walking_free_parameters),
        cmocka_unit_test(test_derivative_checker_jogging_free_parameters),
        cmocka_unit_test(test_derivative_checker_shared_two_gaits),
        cmocka_unit_test(test_interior_design_is_stationary),
        cmocka_unit_test(test_design_beats_grid_and_lies_in_best_cell),
        cmocka_unit_test(test_free_gait_design_matches_harmonic_analysis),
    };
    const struct CMUnitTest period_sweep_tests[] = {
        cmocka_unit_test(test_period_sweep_is_a_warm_chain),
        cmocka_unit_test(test_period_sweep_warm_start_reaches_the_cold_design),
        cmocka_unit_test(test_period_sweep_warm_start_takes_fewer_iterations),
    };
    /* GD_TEST_FILTER=name runs one test (cmocka's filter, a glob). */
    if (getenv("GD_TEST_FILTER"))
        cmocka_set_test_filter(getenv("GD_TEST_FILTER"));
    int failed = cmocka_run_group_tests_name("others", tests, NULL, NULL);
    return failed + cmocka_run_group_tests_name("period sweep", period_sweep_tests,
                                                period_sweep_setup, period_sweep_teardown);
}
