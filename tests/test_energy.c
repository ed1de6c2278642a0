/* The energy of a gait (SPEC 10.2): the quadrature against the closed form of the free gait
 * (net work = damping dissipation, positive work), and the summary's work_pos and cot
 * against a second quadrature of the exported cycle <gait>.csv. */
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
#include "dsg_energy.h"
#include "dsg_freq.h"
#include "dsg_optimise.h"
#include "dsg_outputs.h"
#include "dsg_track.h"
#include "dyn_actuation.h"

/* The free optimum of SPEC 4 on J = j I: q = alpha (1, -1) cos(w t), w^2 = omega_lin^2 -
 * mu^2 / 2, and u = J q'' + mu J q' + (K + G) q = j alpha (1, -1) (mu^2/2 cos - mu w sin). */
typedef struct {
    double j, mu, alpha, w;
} free_gait;

static void free_state(const free_gait *f, double t, double dq[2], double tau[2])
{
    double th = f->w * t, s = sin(th), c = cos(th);
    double v = -f->alpha * f->w * s,
           u = f->j * f->alpha * (0.5 * f->mu * f->mu * c - f->mu * f->w * s);
    dq[0] = v;
    dq[1] = -v;
    tau[0] = u;
    tau[1] = -u;
}

/* Leg power P = j alpha^2 w mu sin(th) (w sin(th) - mu/2 cos(th)) is negative for th in
 * (0, th0), th0 = atan(mu / (2 w)), and again half a cycle later; over each such piece it
 * gives j alpha^2 mu (w (th0/2 - sin(2 th0)/4) - mu/4 sin^2(th0)) < 0. Per leg the net work
 * per cycle is pi j alpha^2 mu w; the positive work is the net less both negative pieces. */
static double free_negative_piece(const free_gait *f)
{
    double th0 = atan(f->mu / (2.0 * f->w));
    return f->j * f->alpha * f->alpha * f->mu *
           (f->w * (0.5 * th0 - 0.25 * sin(2.0 * th0)) - 0.25 * f->mu * pow(sin(th0), 2));
}

static double free_work_pos(const free_gait *f)
{
    return 2.0 * (M_PI * f->j * f->alpha * f->alpha * f->mu * f->w - 2.0 * free_negative_piece(f));
}

static dyn_energy free_cycle(const free_gait *f, dyn_actuation_type type, int n)
{
    dyn_actuation a = dyn_actuation_default();
    a.type = type;
    dyn_energy e;
    dyn_energy_begin(&e, &a);
    double T = 2.0 * M_PI / f->w;
    for (int k = 0; k <= n; k++) {
        double t = T * k / n, dq[2], tau[2], u[2], applied[2];
        free_state(f, t, dq, tau);
        dyn_actuation_apply(&a, tau, u, applied, NULL);
        dyn_energy_add(&e, t, dq, u);
    }
    return e;
}

static free_gait nominal_free(void)
{
    double j = 10.0 / 3.0, mu = 0.2,
           wl2 = (200.0 + 49.05 + 100.0) / j; /* gait mode: k_s + 2 k_c + G */
    return (free_gait){.j = j, .mu = mu, .alpha = 0.4, .w = sqrt(wl2 - 0.5 * mu * mu)};
}

/* Net actuator work per cycle = the energy the damping mu J dissipates, mu j alpha^2 w^2 T
 * (the springs and the inertia give back what they take). */
static void test_net_work_is_damping_dissipation(void **state)
{
    (void)state;
    free_gait f = nominal_free();
    double T = 2.0 * M_PI / f.w, want = f.mu * f.j * f.alpha * f.alpha * f.w * f.w * T;
    for (int type = DYN_ACT_LEGS; type <= DYN_ACT_HIP; type++) {
        dyn_energy e = free_cycle(&f, (dyn_actuation_type)type, 20000);
        printf("%-4s net work %.10f J, mu j alpha^2 w^2 T %.10f J (rel %.2e)\n",
               dyn_actuation_name((dyn_actuation_type)type), e.work_net, want,
               fabs(e.work_net - want) / want);
        assert_true(fabs(e.work_net - want) < 1e-6 * want);
    }
}

/* work_pos = the closed form of the positive part (free_work_pos), legs and hip alike: the
 * hip motor's power u (q1' - q2') is the two legs' summed, and both legs' have one sign. */
static void test_work_pos_closed_form(void **state)
{
    (void)state;
    free_gait f = nominal_free();
    double want = free_work_pos(&f);
    for (int type = DYN_ACT_LEGS; type <= DYN_ACT_HIP; type++) {
        dyn_energy e = free_cycle(&f, (dyn_actuation_type)type, 20000);
        printf("%-4s work_pos %.10f J, closed form %.10f J (rel %.2e; net %.10f)\n",
               dyn_actuation_name((dyn_actuation_type)type), e.work_pos, want,
               fabs(e.work_pos - want) / want, e.work_net);
        assert_true(fabs(e.work_pos - want) < 1e-6 * want);
    }
}

/* What the positive part leaves out: four negative pieces a cycle (two legs, two half
 * cycles; for hip the motor's two), -4 free_negative_piece, 1e-7 of the work on the
 * nominal robot, here to 1e-6 of itself. */
static void test_negative_work_closed_form(void **state)
{
    (void)state;
    free_gait f = nominal_free();
    double want = -4.0 * free_negative_piece(&f);
    for (int type = DYN_ACT_LEGS; type <= DYN_ACT_HIP; type++) {
        /* The trapezoid's error on the pieces, about 1e-3 of them at 20000 samples a
         * cycle, falls with the square of the samples. */
        dyn_energy e = free_cycle(&f, (dyn_actuation_type)type, 2000000);
        double got = e.work_pos - e.work_net;
        printf("%-4s work_pos - net %.6e J, closed form %.6e J (rel %.2e)\n",
               dyn_actuation_name((dyn_actuation_type)type), got, want, fabs(got - want) / want);
        assert_true(fabs(got - want) < 1e-6 * want);
    }
}

/* The positive part of the quadratic through (0, p0), (1, p1), (2, p2), integrated over
 * [0, 2] exactly (times h): the test's own quadrature, piecewise quadratic. */
static double quad_positive(double p0, double p1, double p2, double h)
{
    double c = p0, b = (-3.0 * p0 + 4.0 * p1 - p2) / 2.0, a = (p0 - 2.0 * p1 + p2) / 2.0;
    double cut[4] = {0.0, 2.0, 2.0, 2.0};
    int n = 1;
    if (fabs(a) > 1e-300) {
        double d = b * b - 4.0 * a * c;
        if (d > 0.0) {
            double r1 = (-b - sqrt(d)) / (2.0 * a), r2 = (-b + sqrt(d)) / (2.0 * a);
            if (r1 > r2) {
                double x = r1;
                r1 = r2;
                r2 = x;
            }
            if (r1 > 0.0 && r1 < 2.0)
                cut[n++] = r1;
            if (r2 > 0.0 && r2 < 2.0)
                cut[n++] = r2;
        }
    } else if (fabs(b) > 0.0 && -c / b > 0.0 && -c / b < 2.0) {
        cut[n++] = -c / b;
    }
    cut[n] = 2.0;
    double total = 0.0;
    for (int k = 0; k < n; k++) {
        double s0 = cut[k], s1 = cut[k + 1], m = 0.5 * (s0 + s1);
        if (a * m * m + b * m + c <= 0.0)
            continue;
#define ANTI(s) (a * (s) * (s) * (s) / 3.0 + b * (s) * (s) / 2.0 + c * (s))
        total += ANTI(s1) - ANTI(s0);
#undef ANTI
    }
    return total * h;
}

/* Positive actuator work of the cycle in a <gait>.csv (t,q1,q2,dq1,dq2,u1,u2,...). */
static double csv_work_pos(const char *path, dyn_actuation_type type)
{
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    char line[512];
    assert_non_null(fgets(line, sizeof line, f));
    enum { MAX_ROWS = 20000 };
    static double t[MAX_ROWS], p[MAX_ROWS][2];
    int n = 0;
    while (n < MAX_ROWS && fgets(line, sizeof line, f)) {
        double v[9];
        assert_int_equal(sscanf(line, "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf", &v[0], &v[1], &v[2],
                                &v[3], &v[4], &v[5], &v[6], &v[7], &v[8]),
                         9);
        t[n] = v[0];
        if (type == DYN_ACT_HIP) {
            p[n][0] = 0.5 * (v[5] - v[6]) * (v[3] - v[4]);
            p[n][1] = 0.0;
        } else {
            p[n][0] = v[5] * v[3];
            p[n][1] = v[6] * v[4];
        }
        n++;
    }
    fclose(f);
    assert_true(n > 2 && (n - 1) % 2 == 0);
    double w = 0.0;
    for (int i = 0; i + 2 < n; i += 2)
        for (int k = 0; k < 2; k++)
            w += quad_positive(p[i][k], p[i + 1][k], p[i + 2][k], t[i + 1] - t[i]);
    return w;
}

static void check_exported(const char *yaml, int gi)
{
    dsg_config cfg;
    char err[512];
    assert_int_equal(dsg_config_load_data(yaml, strlen(yaml), "t", &cfg, err, sizeof err), 0);
    dsg_row row;
    assert_int_equal(dsg_analyze_gait(&cfg, gi, &row), 0);
    ocp_result res;
    dsg_job job = dsg_job_of(&cfg, gi);
    assert_int_equal(dsg_optimise_gait(&job, NULL, &row, &res), 0);
    const dsg_gait *g = &cfg.gaits[gi];
    dsg_energy_optimal(&job, &res, &row);
    char dir[] = "/tmp/gd-energy-XXXXXX", file[64], path[128];
    assert_non_null(mkdtemp(dir));
    snprintf(file, sizeof file, "%s.csv", g->name);
    dsg_gait_result r = {.cfg = &cfg, .gait = g, .row = &row, .opt = &res};
    assert_int_equal(dsg_output_cycle_csv.write(&r, dir, file, err, sizeof err), 0);
    snprintf(path, sizeof path, "%s/%s", dir, file);
    double w = csv_work_pos(path, g->actuation.type);
    double cot = w / (2.0 * 10.0 * 9.81 * 4.0 * 1.0 * sin(g->contact.alpha));
    printf("%s (%s): work_pos %.10f J, from the CSV %.10f J (rel %.2e); cot %.10f, %.10f\n",
           g->name, row.actuation, row.work_pos, w, fabs(row.work_pos - w) / w, row.cot, cot);
    assert_true(fabs(row.work_pos - w) < 1e-6 * w);
    assert_true(fabs(row.cot - cot) < 1e-6 * cot);
    unlink(path);
    rmdir(dir);
    ocp_result_free(&res);
    dsg_config_free(&cfg);
}

static const char walk_yaml[] = "library: t\ngaits:\n"
                                "  - { name: walk, type: walking, alpha: 0.4, F_w: 100 }\n"
                                "  - { name: hip, type: free, alpha: 0.4, actuation: hip }\n"
                                "  - { name: jog, type: jogging, alpha: 0.4, delta: 0.3, "
                                "gamma: 68416.8 }\n";

static void test_work_pos_and_cot_match_exported_cycle(void **state)
{
    (void)state;
    for (int gi = 0; gi < 3; gi++)
        check_exported(walk_yaml, gi);
}

/* u_max below the unconstrained peak (17.19 N m on walk_F100) but above the RMS it needs
 * (15.45 N m), solved once for a group of tests: gait 0 without the bound, gait 1 with it. */
typedef struct {
    dsg_config cfg;
    dsg_row row[2];
    ocp_result res[2];
} bounded;

static int bounded_setup(void **state)
{
    static const char yaml[] = "library: t\ngaits:\n"
                               "  - { name: free, type: walking, alpha: 0.4, F_w: 100 }\n"
                               "  - { name: bound, type: walking, alpha: 0.4, F_w: 100, "
                               "u_max: 16.5 }\n";
    bounded *B = calloc(1, sizeof *B);
    char err[512];
    if (!B || dsg_config_load_data(yaml, strlen(yaml), "t", &B->cfg, err, sizeof err))
        return -1;
    for (int gi = 0; gi < 2; gi++) {
        dsg_job job = dsg_job_of(&B->cfg, gi);
        if (dsg_analyze_gait(&B->cfg, gi, &B->row[gi]) ||
            dsg_optimise_gait(&job, NULL, &B->row[gi], &B->res[gi]))
            return -1;
        dsg_energy_optimal(&job, &B->res[gi], &B->row[gi]);
        printf("%-5s effort %.9f N m, u_peak %.9f N m, on the bound %.4f of the cycle\n",
               B->cfg.gaits[gi].name, B->row[gi].effort_rms, B->row[gi].u_peak,
               B->row[gi].u_at_bound);
    }
    *state = B;
    return 0;
}

static int bounded_teardown(void **state)
{
    bounded *B = *state;
    for (int gi = 0; gi < 2; gi++)
        ocp_result_free(&B->res[gi]);
    dsg_config_free(&B->cfg);
    free(B);
    return 0;
}

/* The free optimum passes u_max and never rides it; the bounded one rides it for part of
 * the cycle. */
static void test_u_max_binds_below_the_free_peak(void **state)
{
    const bounded *B = *state;
    double u_max = B->cfg.gaits[1].actuation.u_max;
    assert_true(B->row[0].u_peak > u_max && B->row[0].u_at_bound == 0.0);
    assert_true(B->row[1].u_at_bound > 0.0);
}

/* The bound holds at the collocation points; the quadratic control between them may bulge
 * past it (by 0.13 % here, the u_peak the summary reports). */
static void test_u_max_holds_at_the_collocation_points(void **state)
{
    const bounded *B = *state;
    double u_max = B->cfg.gaits[1].actuation.u_max;
    for (int p = 0; p < B->res[1].n_points; p++)
        for (int i = 0; i < 2; i++)
            assert_true(fabs(B->res[1].u[p][i]) <= u_max * (1.0 + 1e-8));
}

static void test_u_max_costs_no_less_effort(void **state)
{
    const bounded *B = *state;
    assert_true(B->row[1].effort_rms >= B->row[0].effort_rms * (1.0 - 1e-12));
}

/* The controller's torques, saturated in the simulation, never pass the bound. */
static void test_u_max_holds_for_the_tracking_controller(void **state)
{
    const bounded *B = *state;
    dsg_config cfg = B->cfg;
    dsg_row row = B->row[1];
    double u_max = cfg.gaits[1].actuation.u_max;
    dyn_track_run start;
    dsg_margins margins;
    cfg.margins = 0; /* the start scenario's torques are what this looks at */
    dsg_job job = dsg_job_of(&cfg, 1);
    dsg_track_gait(&job, &B->res[1], &row, &start, &margins);
    assert_true(start.n_samples > 1000);
    double peak = 0.0;
    for (int k = 0; k < start.n_samples; k++)
        for (int i = 0; i < 2; i++)
            peak = fmax(peak, fabs(start.samples[(size_t)k * DYN_TRACK_COLS + 5 + i]));
    printf("tracking (%s): largest torque %.12f N m of %d samples, u_max %g\n", row.track_status,
           peak, start.n_samples, u_max);
    assert_true(peak <= u_max);
    dyn_track_run_free(&start);
}

/* SPEC 10.2 electrical objective at the effort optimum's period, for a motor whose copper
 * loss R (u / n k_t)^2 grows against the positive work: its exact energy_elec is no higher
 * than the effort optimum's, and as the copper loss (the squared torque) dominates, the two
 * optima meet. */
static void test_electrical_optimum(void **state)
{
    (void)state;
    static const double R[3] = {4.0, 40.0, 400.0}; /* ohm, k_t 0.1 N m/A, n 100 */
    double gap[3];
    for (int k = 0; k < 3; k++) {
        char yaml[512];
        snprintf(yaml, sizeof yaml,
                 "library: t\nactuation: { motor: { torque_constant: 0.1, resistance: %g, "
                 "gear_ratio: 100 } }\ngaits:\n"
                 "  - { name: walk, type: walking, alpha: 0.4, F_w: 100 }\n",
                 R[k]);
        dsg_config cfg;
        char err[512];
        assert_int_equal(dsg_config_load_data(yaml, strlen(yaml), "t", &cfg, err, sizeof err), 0);
        dsg_row row[2];
        ocp_result res[2];
        for (int e = 0; e < 2; e++) {
            assert_int_equal(dsg_analyze_gait(&cfg, 0, &row[e]), 0);
            if (e == 1) {
                cfg.ocp.objective = OCP_OBJECTIVE_ELECTRICAL;
                cfg.ocp.fixed_period = res[0].T_opt;
            }
            dsg_job job = dsg_job_of(&cfg, 0);
            assert_int_equal(dsg_optimise_gait(&job, NULL, &row[e], &res[e]), 0);
            dsg_energy_optimal(&job, &res[e], &row[e]);
        }
        gap[k] = (row[0].energy_elec - row[1].energy_elec) / row[0].energy_elec;
        double dq = 0.0;
        for (int p = 0; p < res[0].n_points; p++)
            dq = fmax(dq, fabs(res[1].x[p][0] - res[0].x[p][0]));
        printf("R %5g ohm: energy_elec %.6f J (effort optimum %.6f J, %.3e lower), effort_rms "
               "%.6f (%.6f), largest |dq1| %.2e rad, T %.9f\n",
               R[k], row[1].energy_elec, row[0].energy_elec, gap[k], row[1].effort_rms,
               row[0].effort_rms, dq, res[1].T_opt);
        assert_true(row[1].energy_elec <= row[0].energy_elec);
        for (int e = 0; e < 2; e++)
            ocp_result_free(&res[e]);
        dsg_config_free(&cfg);
    }
    assert_true(gap[1] < gap[0] && gap[2] < gap[1]);
    assert_true(gap[2] < 2e-3);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_net_work_is_damping_dissipation),
        cmocka_unit_test(test_work_pos_closed_form),
        cmocka_unit_test(test_negative_work_closed_form),
        cmocka_unit_test(test_work_pos_and_cot_match_exported_cycle),
        cmocka_unit_test(test_electrical_optimum),
    };
    const struct CMUnitTest bound[] = {
        cmocka_unit_test(test_u_max_binds_below_the_free_peak),
        cmocka_unit_test(test_u_max_holds_at_the_collocation_points),
        cmocka_unit_test(test_u_max_costs_no_less_effort),
        cmocka_unit_test(test_u_max_holds_for_the_tracking_controller),
    };
    int failed = cmocka_run_group_tests_name("u_max", bound, bounded_setup, bounded_teardown);
    return failed + cmocka_run_group_tests_name("others", tests, NULL, NULL);
}
