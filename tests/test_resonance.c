/* The resonance curve (SPEC 9.2) against the free-period optimum, the harmonic bound of the
 * free gait, and the paper's finding in torque on the built-in library. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "dsg_config.h"
#include "dsg_freq.h"
#include "dsg_optimise.h"
#include "dsg_resonance.h"

enum { POINTS = 61 };

/* One gait's optimum and its curve on the default band. */
typedef struct {
    dsg_config cfg;
    dsg_row row;
    ocp_result opt;
    double omega[POINTS];
    dsg_resonance_point pts[POINTS];
} curve;

static int curve_load(curve *c, const char *yaml, int gi)
{
    char err[512];
    memset(c, 0, sizeof *c);
    if (dsg_config_load_data(yaml, strlen(yaml), "test", &c->cfg, err, sizeof err) ||
        dsg_analyze_gait(&c->cfg, gi, &c->row)) {
        fprintf(stderr, "%s\n", err);
        return -1;
    }
    ocp_problem prob = dsg_ocp_problem(&c->cfg, gi, &c->row);
    if (ocp_solve(&prob, &c->cfg.ocp, NULL, &c->opt, err, sizeof err) ||
        strcmp(c->opt.status_text, "ok") != 0) {
        fprintf(stderr, "ocp_solve: %s %s\n", err, c->opt.status_text);
        return -1;
    }
    const dsg_resonance_band *b = &c->cfg.resonance;
    if (b->points != POINTS)
        return -1;
    dsg_resonance_grid(c->opt.omega_opt, b->from, b->to, POINTS, c->omega);
    if (dsg_resonance_solve(&prob, &c->cfg.ocp, &c->opt, POINTS, c->omega, c->pts, 0, NULL, NULL,
                            err, sizeof err)) {
        fprintf(stderr, "dsg_resonance_solve: %s\n", err);
        return -1;
    }
    for (int k = 0; k < POINTS; k++)
        if (strcmp(c->pts[k].status_text, "ok") != 0)
            return -1;
    return 0;
}

static void curve_free(curve *c)
{
    ocp_result_free(&c->opt);
    dsg_config_free(&c->cfg);
    free(c);
}

static const char walk_yaml[] =
    "library: t\ngaits:\n  - { name: walk, type: walking, alpha: 0.4, F_w: 100 }\n";
static const char free_yaml[] = "library: t\ngaits:\n  - { name: free, type: free, alpha: 0.4 }\n";

static int setup_walk(void **state)
{
    curve *c = malloc(sizeof *c);
    if (!c || curve_load(c, walk_yaml, 0)) {
        free(c);
        return -1;
    }
    *state = c;
    return 0;
}

static int setup_free(void **state)
{
    curve *c = malloc(sizeof *c);
    if (!c || curve_load(c, free_yaml, 0)) {
        free(c);
        return -1;
    }
    *state = c;
    return 0;
}

static int teardown(void **state)
{
    curve_free(*state);
    return 0;
}

static int lowest(const curve *c)
{
    int k0 = 0;
    for (int k = 1; k < POINTS; k++)
        if (c->pts[k].effort_rms < c->pts[k0].effort_rms)
            k0 = k;
    return k0;
}

/* Fixing T adds a constraint: no point of the curve beats the free-period optimum. */
static void test_curve_minimum_not_below_free_optimum(void **state)
{
    const curve *c = *state;
    double lo = c->pts[lowest(c)].effort_rms;
    printf("           curve minimum %.12f, free-period optimum %.12f (rel %.1e)\n", lo,
           c->opt.effort_rms, (lo - c->opt.effort_rms) / c->opt.effort_rms);
    assert_true(lo >= c->opt.effort_rms * (1.0 - 1e-8));
}

/* The free-period optimum is the curve's minimum: the parabola through its three lowest
 * points peaks at omega_opt. */
static void test_curve_vertex_at_omega_opt(void **state)
{
    const curve *c = *state;
    int k = lowest(c);
    if (k == 0)
        k = 1;
    if (k == POINTS - 1)
        k = POINTS - 2;
    double x0 = c->omega[k - 1], x1 = c->omega[k], x2 = c->omega[k + 1];
    double y0 = c->pts[k - 1].effort_rms, y1 = c->pts[k].effort_rms, y2 = c->pts[k + 1].effort_rms;
    double num = (x1 - x0) * (x1 - x0) * (y1 - y2) - (x1 - x2) * (x1 - x2) * (y1 - y0);
    double den = (x1 - x0) * (y1 - y2) - (x1 - x2) * (y1 - y0);
    double vertex = x1 - 0.5 * num / den;
    printf("           parabola vertex %.6f rad/s, omega_opt %.6f rad/s (diff %.1e)\n", vertex,
           c->opt.omega_opt, vertex - c->opt.omega_opt);
    assert_true(fabs(vertex - c->opt.omega_opt) < 1e-3);
}

/* The predictor only changes where each solve starts: the curve from the last point alone
 * (degree 0) has the same efforts to solver tolerance, and takes a fifth more iterations. */
static void test_predictor_same_curve_fewer_iterations(void **state)
{
    const curve *c = *state;
    dsg_resonance_point plain[POINTS];
    char err[512];
    ocp_problem prob = dsg_ocp_problem(&c->cfg, 0, &c->row);
    assert_int_equal(dsg_resonance_solve_with(0, &prob, &c->cfg.ocp, &c->opt, POINTS, c->omega,
                                              plain, 0, NULL, NULL, err, sizeof err),
                     0);
    int it_plain = 0, it_pred = 0;
    double worst = 0.0;
    for (int k = 0; k < POINTS; k++) {
        assert_string_equal(plain[k].status_text, "ok");
        it_plain += plain[k].iterations;
        it_pred += c->pts[k].iterations;
        worst = fmax(worst, fabs(c->pts[k].effort_rms - plain[k].effort_rms) / plain[k].effort_rms);
    }
    printf("           iterations %d from the last point, %d predicted (degree %d); largest "
           "relative effort difference %.1e\n",
           it_plain, it_pred, DSG_RESONANCE_ORDER, worst);
    assert_true(worst < 1e-8);
    assert_true(it_pred < 0.8 * it_plain);
}

/* The cosine q = alpha (1, -1) cos(w t) is feasible at every period, so the optimum costs
 * no more than it: RMS torque J alpha sqrt((omega_lin^2 - w^2)^2 + mu^2 w^2), which it
 * reaches at the free-period optimum (SPEC 4). */
static double harmonic_bound(const curve *c, double w)
{
    double j = c->cfg.model.J[0][0], mu = c->cfg.model.mu, a = c->cfg.gaits[0].contact.alpha;
    double wl = c->row.omega_lin;
    return j * a * sqrt(pow(wl * wl - w * w, 2) + mu * mu * w * w);
}

static void test_free_curve_under_harmonic_bound(void **state)
{
    const curve *c = *state;
    double worst = -INFINITY;
    for (int k = 0; k < POINTS; k++) {
        double b = harmonic_bound(c, c->omega[k]);
        worst = fmax(worst, (c->pts[k].effort_rms - b) / b);
    }
    printf("           largest (effort - bound) / bound over the band: %.2e\n", worst);
    assert_true(worst <= 1e-7);
}

static void test_free_curve_touches_bound_at_optimum(void **state)
{
    const curve *c = *state;
    int k = lowest(c);
    double b = harmonic_bound(c, c->omega[k]);
    double gap = (b - c->pts[k].effort_rms) / b;
    printf("           at omega %.6f: effort %.9f, bound %.9f (gap %.1e)\n", c->omega[k],
           c->pts[k].effort_rms, b, gap);
    assert_true(fabs(gap) < 1e-5);
    /* Away from the optimum the curve lies strictly below (higher harmonics help). */
    double b0 = harmonic_bound(c, c->omega[0]);
    assert_true(c->pts[0].effort_rms < b0 * (1.0 - 1e-6));
}

/* The paper's finding in torque: driven at omega_lin, walking costs markedly more than at
 * its optimum, jogging hardly more (excess over 1 at least ten times larger for walking). */
static void test_builtin_walking_pays_for_omega_lin(void **state)
{
    (void)state;
    dsg_config cfg;
    char err[512];
    assert_int_equal(dsg_config_load_data(dsg_builtin_paper_yaml, dsg_builtin_paper_yaml_len,
                                          "builtin", &cfg, err, sizeof err),
                     0);
    double excess[16];
    assert_true(cfg.n_gaits <= 16);
    for (int i = 0; i < cfg.n_gaits; i++) {
        dsg_row row;
        ocp_result opt;
        assert_int_equal(dsg_analyze_gait(&cfg, i, &row), 0);
        ocp_problem prob = dsg_ocp_problem(&cfg, i, &row);
        assert_int_equal(ocp_solve(&prob, &cfg.ocp, NULL, &opt, err, sizeof err), 0);
        assert_string_equal(opt.status_text, "ok");
        dsg_resonance_point at;
        assert_int_equal(dsg_resonance_solve(&prob, &cfg.ocp, &opt, 0, NULL, NULL, 1,
                                             &row.omega_lin, &at, err, sizeof err),
                         0);
        assert_string_equal(at.status_text, "ok");
        excess[i] = at.effort_rms / opt.effort_rms - 1.0;
        printf("           %-10s effort %.5f, at omega_lin %.5f (excess %.4f)\n", cfg.gaits[i].name,
               opt.effort_rms, at.effort_rms, excess[i]);
        ocp_result_free(&opt);
    }
    int pairs = 0;
    for (int i = 0; i < cfg.n_gaits; i++) {
        if (cfg.gaits[i].contact.type != DYN_GAIT_JOGGING)
            continue;
        for (int j = 0; j < cfg.n_gaits; j++) {
            if (strcmp(cfg.gaits[j].name, cfg.gaits[i].match) != 0)
                continue;
            printf("           %s / %s: %.1f\n", cfg.gaits[j].name, cfg.gaits[i].name,
                   excess[j] / excess[i]);
            assert_true(excess[i] > 0.0);
            assert_true(excess[j] > 10.0 * excess[i]);
            pairs++;
        }
    }
    assert_int_equal(pairs, 3);
    dsg_config_free(&cfg);
}

int main(void)
{
    const struct CMUnitTest walk[] = {
        cmocka_unit_test(test_curve_minimum_not_below_free_optimum),
        cmocka_unit_test(test_curve_vertex_at_omega_opt),
        cmocka_unit_test(test_predictor_same_curve_fewer_iterations),
    };
    const struct CMUnitTest free_gait[] = {
        cmocka_unit_test(test_curve_minimum_not_below_free_optimum),
        cmocka_unit_test(test_curve_vertex_at_omega_opt),
        cmocka_unit_test(test_free_curve_under_harmonic_bound),
        cmocka_unit_test(test_free_curve_touches_bound_at_optimum),
    };
    const struct CMUnitTest library[] = {
        cmocka_unit_test(test_builtin_walking_pays_for_omega_lin),
    };
    int failed = cmocka_run_group_tests_name("walking", walk, setup_walk, teardown);
    failed += cmocka_run_group_tests_name("free", free_gait, setup_free, teardown);
    failed += cmocka_run_group_tests_name("library", library, NULL, NULL);
    return failed;
}
