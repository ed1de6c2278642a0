/* Floquet multipliers (SPEC 9.3): the free gait's open loop against exp(lambda T), the
 * monodromy by sensitivities against central finite differences of one period (and the
 * saltation matrices that make them agree), the trivial multiplier of the autonomous
 * loops, and the saltation formula on a field with a jump. */
#include <complex.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "dsg_config.h"
#include "dsg_floquet.h"
#include "dsg_freq.h"
#include "dsg_optimise.h"

/* One gait solved, simulated and its three orbits found. */
typedef struct {
    int gi;
    dsg_config cfg;
    dsg_row row;
    ocp_result opt;
    dsg_floquet fl;
} gait;

static gait *gait_load(const char *yaml, int gi)
{
    gait *g = calloc(1, sizeof *g);
    if (g)
        g->gi = gi;
    char err[512];
    if (!g || dsg_config_load_data(yaml, strlen(yaml), "test", &g->cfg, err, sizeof err) ||
        dsg_analyze_gait(&g->cfg, gi, &g->row)) {
        free(g);
        return NULL;
    }
    ocp_problem prob = dsg_ocp_problem(&g->cfg, gi, &g->row);
    if (ocp_solve(&prob, &g->cfg.ocp, NULL, &g->opt, err, sizeof err) ||
        strcmp(g->opt.status_text, "ok") != 0)
        return NULL;
    dsg_natural_gait(&g->cfg, gi, &g->row);
    if (dsg_floquet_gait(&g->cfg, gi, &g->opt, &g->row, &g->fl))
        return NULL;
    for (int k = 0; k < DSG_FLOQUET_CYCLES; k++) {
        const dyn_floquet *c = &g->fl.cycle[k];
        printf("           %-5s T %.9f residual %.1e (%d Newton), |mu|max %.6f:",
               dsg_floquet_cycle_names[k], c->T, c->residual, c->newton_iterations, c->max_modulus);
        for (int j = 0; j < c->n; j++)
            printf(" %s%.6f%+.6fi", j == c->trivial ? "*" : "", c->re[j], c->im[j]);
        printf("\n");
    }
    return g;
}

static void gait_free(gait *g)
{
    dsg_floquet_free(&g->fl);
    ocp_result_free(&g->opt);
    dsg_config_free(&g->cfg);
    free(g);
}

static const char free_yaml[] = "library: t\ngaits:\n  - { name: free, type: free, alpha: 0.4 }\n";
static const char walk_yaml[] =
    "library: t\ngaits:\n  - { name: walk, type: walking, alpha: 0.4, F_w: 100 }\n";
static const char jog_yaml[] = "library: t\ngaits:\n"
                               "  - { name: walk, type: walking, alpha: 0.4, F_w: 100 }\n"
                               "  - { name: jog, type: jogging, alpha: 0.4, delta: 0.3, "
                               "match_area: walk }\n";

static int setup_free(void **state)
{
    return (*state = gait_load(free_yaml, 0)) ? 0 : -1;
}

static int setup_walk(void **state)
{
    return (*state = gait_load(walk_yaml, 0)) ? 0 : -1;
}

static int setup_jog(void **state)
{
    return (*state = gait_load(jog_yaml, 1)) ? 0 : -1;
}

static int teardown(void **state)
{
    gait_free(*state);
    return 0;
}

/* Largest |A - B| over the largest |B|. */
static double rel_diff(int n, const double *A, const double *B)
{
    double d = 0.0, s = 0.0;
    for (int k = 0; k < n * n; k++) {
        d = fmax(d, fabs(A[k] - B[k]));
        s = fmax(s, fabs(B[k]));
    }
    return d / s;
}

enum { NX2 = DYN_SIM_NX * DYN_SIM_NX };
static const double FD_STEP = 1e-5;

/* How close the orbit's turning points come to a contact or saturation boundary (rad):
 * where a central difference of that size straddles the kink, finite differences measure
 * neither side's derivative. Leg 1's turning points (the legs swap on the orbit). */
static double grazing_margin(const gait *g, int k)
{
    const dyn_floquet *c = &g->fl.cycle[k];
    const dyn_contact *ct = &g->cfg.gaits[g->gi].contact;
    dyn_sim_setup q = g->fl.setup[k];
    memcpy(q.ctrl_x0, c->x0 + 4, (size_t)(c->n - 4) * sizeof(double));
    dyn_sim_log log = {0};
    dyn_sim_stats st;
    char err[200];
    double m = INFINITY;
    if (ct->type != DYN_GAIT_FREE && dyn_simulate(&q, c->x0, c->T, &log, &st, err, sizeof err) == 0)
        for (int j = 0; j < log.n_turns; j++) {
            m = fmin(m, fabs(fabs(log.turn_q1[j]) - ct->x_contact));
            if (ct->x_sat > 0.0)
                m = fmin(m, fabs(fabs(log.turn_q1[j]) - ct->x_sat));
        }
    dyn_sim_log_free(&log);
    return m;
}

/* The monodromy of cycle k by central differences of one period (the simulator at rtol
 * 1e-12), and by sensitivities with or without the saltation matrices. */
static void monodromies(const gait *g, int k, double *M_fd, double *M_no)
{
    const dyn_floquet *c = &g->fl.cycle[k];
    char err[256];
    dyn_sim_setup fd = g->fl.setup[k];
    fd.rtol = 1e-12;
    fd.atol = 1e-14;
    assert_int_equal(dyn_monodromy_fd(&fd, c->x0, c->T, FD_STEP, M_fd, err, sizeof err), 0);
    dyn_monodromy_options o = dyn_monodromy_options_default();
    o.saltation = 0;
    o.ctrl_root_jumps = k == DSG_FLOQUET_TRACK;
    dyn_sim_stats st;
    assert_int_equal(
        dyn_monodromy(&g->fl.setup[k], c->x0, c->T, &o, M_no, NULL, &st, err, sizeof err), 0);
}

/* Sensitivities with saltation against central differences of the whole monodromy, on
 * every cycle that stays clear of a kink by ten steps; returns how many were compared. */
static int sensitivities_match_fd(const gait *g)
{
    int compared = 0;
    for (int k = 0; k < DSG_FLOQUET_CYCLES; k++) {
        const dyn_floquet *c = &g->fl.cycle[k];
        double M_fd[NX2], M_no[NX2], margin = grazing_margin(g, k);
        monodromies(g, k, M_fd, M_no);
        double d = rel_diff(c->n, c->M, M_fd), d0 = rel_diff(c->n, M_no, M_fd);
        int clear = margin > 10.0 * FD_STEP;
        printf("           %-5s vs FD %.2e, without saltation %.2e (turning %.1e rad from a "
               "kink%s)\n",
               dsg_floquet_cycle_names[k], d, d0, margin, clear ? "" : ": not compared");
        if (!clear)
            continue;
        assert_true(d < 1e-5);
        compared++;
    }
    return compared;
}

/* The same cycle without the saltation matrices: the jump of the field is lost. */
static void saltation_needed(const gait *g, int k)
{
    double M_fd[NX2], M_no[NX2];
    monodromies(g, k, M_fd, M_no);
    double d0 = rel_diff(g->fl.cycle[k].n, M_no, M_fd);
    printf("           %-5s without saltation: %.2e from FD\n", dsg_floquet_cycle_names[k], d0);
    assert_true(d0 > 1e-3);
}

static void test_free_sensitivities_match_fd(void **state)
{
    assert_int_equal(sensitivities_match_fd(*state), 3);
}

/* Walking: the open-loop and tracked orbits turn within 1e-5 rad of the contact boundary
 * (delta = 1 puts it at the swing's extreme), so only the natural oscillation (0.03 rad
 * beyond it) is clear of the kink for finite differences; there the contact switch at
 * q_i' = 0 makes the field jump. */
static void test_walking_sensitivities_match_fd(void **state)
{
    assert_true(sensitivities_match_fd(*state) >= 1);
}

static void test_walking_needs_saltation(void **state)
{
    saltation_needed(*state, DSG_FLOQUET_NL);
}

static void test_jogging_sensitivities_match_fd(void **state)
{
    assert_int_equal(sensitivities_match_fd(*state), 3);
}

/* Jogging turns in flight (no jump at q_i' = 0); the tracked gait's feed-forward jumps
 * where the step meets its mirror (psi = k pi), a state-dependent surface. */
static void test_jogging_needs_saltation(void **state)
{
    saltation_needed(*state, DSG_FLOQUET_TRACK);
}

/* Along the flow an autonomous loop's monodromy maps f(x0) to itself. */
static void test_trivial_multiplier_is_one(void **state)
{
    const gait *g = *state;
    for (int k = DSG_FLOQUET_NL; k <= DSG_FLOQUET_TRACK; k++) {
        const dyn_floquet *c = &g->fl.cycle[k];
        assert_true(c->trivial >= 0);
        printf("           %-5s trivial multiplier %.10f%+.1ei (orbit residual %.1e)\n",
               dsg_floquet_cycle_names[k], c->re[c->trivial], c->im[c->trivial], c->residual);
        assert_true(hypot(c->re[c->trivial] - 1.0, c->im[c->trivial]) < 1e-6);
    }
}

/* A field that jumps across x1 = 0, constant on each side: the flow map from x1 < 0 over
 * a time T that crosses is x0 + (f- - f+) tau + f+ T with tau = -x1 / f-_1, whose
 * derivative (by central differences of that closed form) is the saltation matrix. */
static void test_saltation_matrix_of_a_jump(void **state)
{
    (void)state;
    const double fm[3] = {2.0, -1.0, 0.5}, fp[3] = {0.5, 3.0, -2.0}, grad[3] = {1.0, 0.0, 0.0};
    const double x0[3] = {-0.3, 0.2, 0.1}, T = 1.0;
    double S[9], worst = 0.0;
    dyn_saltation(3, fm, fp, grad, S);
    for (int k = 0; k < 3; k++) {
        double xe[2][3];
        for (int side = 0; side < 2; side++) {
            double x[3] = {x0[0], x0[1], x0[2]};
            x[k] += side ? 1e-6 : -1e-6;
            double tau = -x[0] / fm[0];
            for (int r = 0; r < 3; r++)
                xe[side][r] = x[r] + (fm[r] - fp[r]) * tau + fp[r] * T;
        }
        for (int r = 0; r < 3; r++)
            worst = fmax(worst, fabs((xe[1][r] - xe[0][r]) / 2e-6 - S[r * 3 + k]));
    }
    printf("           largest |S - d x(T) / d x0|: %.1e\n", worst);
    assert_true(worst < 1e-8);
}

/* Without contact the open loop is linear: its monodromy is exp(A T) whatever the torque,
 * with eigenvalues exp(lambda T), lambda = -mu/2 +- i sqrt(omega^2 - mu^2/4) for both
 * linear modes (omega_lin and omega_lin_inphase). */
static void test_free_open_loop_multipliers_are_exp_lambda_T(void **state)
{
    gait *g = *state;
    const dyn_floquet *c = &g->fl.cycle[DSG_FLOQUET_FF];
    double mu = g->cfg.model.mu, T = c->T;
    const double w[2] = {g->row.omega_lin, g->row.omega_inphase};
    double worst = 0.0;
    for (int m = 0; m < 2; m++) {
        for (int sgn = -1; sgn <= 1; sgn += 2) {
            double complex want =
                cexp((-0.5 * mu + sgn * I * sqrt(w[m] * w[m] - 0.25 * mu * mu)) * T);
            double best = INFINITY;
            for (int k = 0; k < c->n; k++)
                best = fmin(best, cabs(c->re[k] + I * c->im[k] - want));
            worst = fmax(worst, best);
        }
    }
    printf("           largest |multiplier - exp(lambda T)|: %.2e\n", worst);
    assert_true(worst < 1e-8);
}

int main(void)
{
    const struct CMUnitTest unit[] = {cmocka_unit_test(test_saltation_matrix_of_a_jump)};
    const struct CMUnitTest free_tests[] = {
        cmocka_unit_test(test_free_open_loop_multipliers_are_exp_lambda_T),
        cmocka_unit_test(test_free_sensitivities_match_fd)};
    const struct CMUnitTest walk[] = {cmocka_unit_test(test_walking_sensitivities_match_fd),
                                      cmocka_unit_test(test_walking_needs_saltation),
                                      cmocka_unit_test(test_trivial_multiplier_is_one)};
    const struct CMUnitTest jog[] = {cmocka_unit_test(test_jogging_sensitivities_match_fd),
                                     cmocka_unit_test(test_jogging_needs_saltation),
                                     cmocka_unit_test(test_trivial_multiplier_is_one)};
    int failed = cmocka_run_group_tests_name("saltation", unit, NULL, NULL);
    failed += cmocka_run_group_tests_name("free", free_tests, setup_free, teardown);
    failed += cmocka_run_group_tests_name("walking", walk, setup_walk, teardown);
    failed += cmocka_run_group_tests_name("jogging", jog, setup_jog, teardown);
    return failed;
}
