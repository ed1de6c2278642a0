/* The controller's reference (dsg_reference.c): a cubic spline through the collocation
 * solution. A cubic spline reproduces a cubic state and a quadratic torque exactly (clamped
 * to the exact slopes, or not-a-knot), also continued beyond the step's ends; on smooth
 * data its error falls at fourth order in the mesh spacing; on a solved gait it stays
 * within the collocation's own accuracy of the collocation interpolant; and a closed loop
 * that holds its half cycle between the torque jumps gives the figures of one that does
 * not. */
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
#include "dsg_reference.h"
#include "dsg_track.h"

/* A synthetic Hermite-Simpson solution of period T on N intervals: channel r of the state
 * and i of the torque from fx(r, t) (its slope fdx) and fu(i, t). */
typedef struct {
    ocp_result res;
    double t[2 * 400 + 1], x[2 * 400 + 1][4], u[2 * 400 + 1][2], f[2 * 400 + 1][4];
} synthetic;

typedef double (*channel_fn)(int r, double t);

static void synthetic_fill(synthetic *s, int N, double T, channel_fn fx, channel_fn fdx,
                           channel_fn fu)
{
    memset(&s->res, 0, sizeof s->res);
    s->res.method = OCP_HERMITE_SIMPSON;
    s->res.intervals = N;
    s->res.n_points = 2 * N + 1;
    s->res.T_opt = T;
    s->res.omega_opt = 2.0 * M_PI / T;
    for (int p = 0; p <= 2 * N; p++) {
        double t = 0.5 * T * p / (2 * N);
        s->t[p] = t;
        for (int r = 0; r < 4; r++) {
            s->x[p][r] = fx(r, t);
            s->f[p][r] = fdx(r, t);
        }
        for (int i = 0; i < 2; i++)
            s->u[p][i] = fu(i, t);
    }
    s->res.t = s->t;
    s->res.x = s->x;
    s->res.u = s->u;
    s->res.f = s->f;
}

static double cubic(int r, double t)
{
    return 0.3 - 0.1 * r + (1.0 + r) * t - 2.0 * t * t + (0.5 + r) * t * t * t;
}

static double cubic_slope(int r, double t)
{
    return (1.0 + r) - 4.0 * t + 3.0 * (0.5 + r) * t * t;
}

static double quadratic(int i, double t)
{
    return 10.0 - 5.0 * i + (3.0 - 8.0 * i) * t + (20.0 + i) * t * t;
}

/* Step-local time and swap of phase psi on half cycle k. */
static double local_time(double psi, long k, double T)
{
    return (psi / M_PI - (double)k) * 0.5 * T;
}

static void test_reproduces_polynomials(void **state)
{
    (void)state;
    static synthetic s;
    double T = 0.65;
    synthetic_fill(&s, 7, T, cubic, cubic_slope, quadratic);
    dsg_reference ref;
    char err[128];
    assert_int_equal(dsg_reference_init(&ref, &s.res, err, sizeof err), 0);
    double worst = 0.0;
    /* Every half cycle of a few cycles either side of 0, and beyond a held half's ends. */
    for (int j = -400; j <= 400; j++) {
        double psi = 0.0123 + j * (6.0 * M_PI / 400.0);
        long k = (long)floor(psi / M_PI);
        for (long kk = k - 1; kk <= k + 1; kk++) {
            double x[4], u[2], acc[2];
            if (kk == k)
                dsg_reference_at(&ref, psi, x, u, acc);
            else
                dsg_reference_half_at(&ref, psi, kk, x, u, acc);
            double t = local_time(psi, kk, T);
            if (fabs(t) > 0.6 * T)
                continue; /* continued by a tenth of a step at most */
            int a = (int)(kk & 1), b = !a;
            /* The accelerations are the velocity channels' slopes in time. */
            double want[8] = {cubic(a, t),           cubic(b, t),          cubic(2 + a, t),
                              cubic(2 + b, t),       quadratic(a, t),      quadratic(b, t),
                              cubic_slope(2 + a, t), cubic_slope(2 + b, t)};
            double got[8] = {x[0], x[1], x[2], x[3], u[0], u[1], acc[0], acc[1]};
            for (int r = 0; r < 8; r++)
                worst = fmax(worst, fabs(got[r] - want[r]) / (1.0 + fabs(want[r])));
        }
    }
    printf("cubic state, quadratic torque, their accelerations: largest relative error %.2e\n",
           worst);
    assert_true(worst < 1e-12);
    dsg_reference_free(&ref);
}

static double wave(int r, double t)
{
    return (r < 2 ? 0.4 : 4.0) * cos(9.0 * t + 0.7 * r);
}

static double wave_slope(int r, double t)
{
    return -9.0 * (r < 2 ? 0.4 : 4.0) * sin(9.0 * t + 0.7 * r);
}

static double wave_torque(int i, double t)
{
    return 15.0 * sin(9.0 * t + 0.3 * i) + 5.0 * cos(27.0 * t);
}

/* Largest error of the reference over the first step against the functions sampled. */
static double wave_error(int N, double T)
{
    static synthetic s;
    synthetic_fill(&s, N, T, wave, wave_slope, wave_torque);
    dsg_reference ref;
    char err[128];
    assert_int_equal(dsg_reference_init(&ref, &s.res, err, sizeof err), 0);
    double worst = 0.0;
    for (int j = 0; j <= 2000; j++) {
        double psi = M_PI * j / 2000.0 * (1.0 - 1e-12), x[4], u[2];
        dsg_reference_at(&ref, psi, x, u, NULL);
        double t = local_time(psi, 0, T);
        for (int r = 0; r < 4; r++)
            worst = fmax(worst, fabs(x[r] - wave(r, t)) / (r < 2 ? 0.4 : 4.0));
        for (int i = 0; i < 2; i++)
            worst = fmax(worst, fabs(u[i] - wave_torque(i, t)) / 20.0);
    }
    dsg_reference_free(&ref);
    return worst;
}

static void test_fourth_order(void **state)
{
    (void)state;
    double e[3];
    int N[3] = {25, 50, 100};
    for (int k = 0; k < 3; k++)
        e[k] = wave_error(N[k], 0.65);
    double r1 = log2(e[0] / e[1]), r2 = log2(e[1] / e[2]);
    printf("smooth data: errors %.3e %.3e %.3e at N = 25, 50, 100: orders %.2f %.2f\n", e[0], e[1],
           e[2], r1, r2);
    assert_true(r1 > 3.7 && r1 < 4.3);
    assert_true(r2 > 3.7 && r2 < 4.3);
}

static const char walk_yaml[] =
    "library: t\ngaits:\n  - { name: walk, type: walking, alpha: 0.4, F_w: 100 }\n";

typedef struct {
    dsg_config cfg;
    dsg_row row;
    ocp_result res;
} solved;

static solved *solve_walk(void)
{
    solved *g = calloc(1, sizeof *g);
    char err[512];
    assert_non_null(g);
    assert_int_equal(
        dsg_config_load_data(walk_yaml, strlen(walk_yaml), "test", &g->cfg, err, sizeof err), 0);
    assert_int_equal(dsg_analyze_gait(&g->cfg, 0, &g->row), 0);
    dsg_job job = dsg_job_of(&g->cfg, 0);
    assert_int_equal(dsg_optimise_gait(&job, NULL, &g->row, &g->res), 0);
    return g;
}

static void solved_free(solved *g)
{
    ocp_result_free(&g->res);
    dsg_config_free(&g->cfg);
    free(g);
}

/* The spline and the collocation interpolant differ by less than the collocation's own
 * accuracy (about h^4 of the motion): each channel against its amplitude over a cycle. */
static void test_faithful_to_collocation(void **state)
{
    (void)state;
    solved *g = solve_walk();
    dsg_reference ref;
    char err[128];
    assert_int_equal(dsg_reference_init(&ref, &g->res, err, sizeof err), 0);
    enum { M = 20000 };
    double amp[6] = {0}, dev[6] = {0};
    for (int j = 0; j < M; j++) {
        double psi = 2.0 * M_PI * (j + 0.5) / M, x[4], u[2], xc[4], uc[2];
        dsg_reference_at(&ref, psi, x, u, NULL);
        dsg_reference_collocation_at(&ref, psi, xc, uc, NULL);
        double a[6] = {x[0], x[1], x[2], x[3], u[0], u[1]};
        double b[6] = {xc[0], xc[1], xc[2], xc[3], uc[0], uc[1]};
        for (int r = 0; r < 6; r++) {
            amp[r] = fmax(amp[r], fabs(b[r]));
            dev[r] = fmax(dev[r], fabs(a[r] - b[r]));
        }
    }
    const char *name[6] = {"q1", "q2", "q1'", "q2'", "u1", "u2"};
    for (int r = 0; r < 6; r++) {
        printf("%-3s amplitude %8.4f, largest deviation %.2e (%.2e of it)\n", name[r], amp[r],
               dev[r], dev[r] / amp[r]);
        assert_true(dev[r] / amp[r] < (r < 2 ? 1e-6 : r < 4 ? 1e-4 : 1e-3));
    }
    dsg_reference_free(&ref);
    solved_free(g);
}

/* The start scenario with the half cycle held between the torque jumps (no step straddles
 * them) and without (the integrator steps across them) converge to the same motion. */
static void test_held_half_cycles_same_motion(void **state)
{
    (void)state;
    solved *g = solve_walk();
    dsg_reference ref;
    char err[128];
    assert_int_equal(dsg_reference_init(&ref, &g->res, err, sizeof err), 0);
    double T = g->res.T_opt, fig[2][3];
    long rejected[2];
    for (int held = 0; held < 2; held++) {
        dyn_tracker tr;
        dsg_tracker(&g->cfg.gaits[0], &g->cfg.control, &g->row, &ref, &tr);
        if (!held)
            tr.ref_half = NULL;
        dyn_track_scenario sc = {.plant = &g->cfg.gaits[0].model,
                                 .contact = &g->cfg.gaits[0].contact,
                                 .x0 = {0.1, -0.1, 0.0, 0.0},
                                 .omega0 = g->row.omega_ql,
                                 .t_end = 20.0 * T,
                                 .sample_dt = T / 100.0,
                                 .integrator = dyn_sim_integrator_named("erk"),
                                 .rtol = 1e-11};
        dyn_track_run run;
        assert_int_equal(dyn_track_simulate(&tr, &sc, &run, err, sizeof err), 0);
        assert_int_equal(run.stats.status, DYN_SIM_OK);
        dyn_track_tail(&run, 5, &fig[held][0], &fig[held][1], &fig[held][2]);
        rejected[held] = run.stats.rejected;
        dyn_track_run_free(&run);
    }
    printf("held / not held: period %.12f / %.12f, error %.9e / %.9e, effort %.10f / %.10f; "
           "rejected steps %ld / %ld\n",
           fig[1][0], fig[0][0], fig[1][1], fig[0][1], fig[1][2], fig[0][2], rejected[1],
           rejected[0]);
    assert_true(fabs(fig[1][0] - fig[0][0]) / fig[0][0] < 1e-8);
    /* The tracking error is small (1e-4 of alpha): compared relative to alpha. */
    assert_true(fabs(fig[1][1] - fig[0][1]) / 0.4 < 1e-8);
    assert_true(fabs(fig[1][2] - fig[0][2]) / fig[0][2] < 1e-8);
    dsg_reference_free(&ref);
    solved_free(g);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_reproduces_polynomials),
        cmocka_unit_test(test_fourth_order),
        cmocka_unit_test(test_faithful_to_collocation),
        cmocka_unit_test(test_held_half_cycles_same_motion),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
