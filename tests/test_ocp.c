/* The optimiser against the analytic free gait, mesh convergence, Ipopt's derivative
 * checker, the mirror symmetry of the cycle, optimality in T, failure reporting, and the
 * resolver (one Ipopt application re-solving at period after period) against ocp_solve. */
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
#include "dsg_optimise.h"
#include "dyn_freq.h"
#include "ocp_resolve.h"

typedef struct {
    dsg_config cfg;
    dsg_row rows[8];
} fixture;

static int load(fixture *fx, const char *yaml)
{
    char err[512];
    if (dsg_config_load_data(yaml, strlen(yaml), "test", &fx->cfg, err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        return -1;
    }
    for (int i = 0; i < fx->cfg.n_gaits && i < 8; i++)
        if (dsg_analyze_gait(&fx->cfg, i, &fx->rows[i]))
            return -1;
    return 0;
}

static int solve(const fixture *fx, int gi, ocp_options opt, ocp_result *res)
{
    ocp_problem prob = dsg_ocp_problem(&fx->cfg, gi, &fx->rows[gi]);
    char err[256];
    int st = ocp_solve(&prob, &opt, NULL, res, err, sizeof err);
    if (st)
        fprintf(stderr, "ocp_solve: %s\n", err);
    return st;
}

/* Solves gait gi again with every stage on the full mesh and checks that `res`, solved
 * with the coarse first stage, reached its optimum to `rel`. Returns its iterations. */
static int same_as_full_mesh(const fixture *fx, int gi, ocp_options o, const ocp_result *res,
                             double rel, const char *what)
{
    ocp_result full;
    o.coarse_intervals = 0;
    assert_int_equal(solve(fx, gi, o, &full), 0);
    assert_string_equal(full.status_text, "ok");
    printf("           %s: %d+%d iterations, full mesh: %d+%d; dT/T %.1e, d obj %.1e\n", what,
           res->stage_iterations[0], res->stage_iterations[1], full.stage_iterations[0],
           full.stage_iterations[1], fabs(full.T_opt - res->T_opt) / res->T_opt,
           fabs(full.objective - res->objective) / res->objective);
    assert_true(fabs(full.T_opt - res->T_opt) < rel * res->T_opt);
    assert_true(fabs(full.objective - res->objective) < rel * res->objective);
    int it = full.iterations;
    ocp_result_free(&full);
    return it;
}

static const char free_yaml[] = "library: t\ngaits:\n  - { name: free, type: free, alpha: 0.4 }\n";

/* SPEC 4: w^2 = omega_lin^2 - mu^2/2, mean squared torque j^2 a^2 (mu^2 w_lin^2 - mu^4/4). */
static void free_closed_form(const fixture *fx, double *omega, double *effort)
{
    double j = fx->cfg.model.J[0][0], mu = fx->cfg.model.mu, a = 0.4;
    double wl = fx->rows[0].omega_lin;
    *omega = sqrt(wl * wl - 0.5 * mu * mu);
    *effort = sqrt(j * j * a * a * (mu * mu * wl * wl - 0.25 * pow(mu, 4)));
}

static void test_free_gait_analytic(void **state)
{
    (void)state;
    fixture fx;
    assert_int_equal(load(&fx, free_yaml), 0);
    double w, e;
    free_closed_form(&fx, &w, &e);
    ocp_result res;
    ocp_options o = fx.cfg.ocp;
    o.intervals = 100;
    assert_int_equal(solve(&fx, 0, o, &res), 0);
    assert_string_equal(res.status_text, "ok");
    double ew = fabs(res.omega_opt - w) / w, ee = fabs(res.effort_rms - e) / e;
    printf("free gait N=100: omega_opt %.9f (closed form %.9f, rel %.2e), effort %.9f (%.9f, "
           "rel %.2e)\n",
           res.omega_opt, w, ew, res.effort_rms, e, ee);
    assert_true(ew < 1e-5);
    assert_true(ee < 1e-4);
    /* The optimal trajectory is the closed-form cosine. */
    double worst = 0.0;
    for (int k = 0; k <= 50; k++) {
        double t = res.T_opt * k / 50.0, x[4], u[2];
        ocp_sample(&res, t, x, u);
        worst = fmax(worst, fabs(x[0] - 0.4 * cos(w * t)));
        worst = fmax(worst, fabs(x[1] + 0.4 * cos(w * t)));
    }
    assert_true(worst < 1e-5);
    ocp_result_free(&res);
    dsg_config_free(&fx.cfg);
}

/* SPEC 10.1: without contact and with J = j I the optimum is the antisymmetric cosine, whose
 * joint torques are (u, -u): one hip motor applies them alone, so its RMS is the legs'
 * (two actuators, sum of squares) over sqrt(2), at the same period. */
static void test_hip_free_gait_is_legs_over_sqrt2(void **state)
{
    (void)state;
    fixture legs, hip;
    assert_int_equal(load(&legs, free_yaml), 0);
    assert_int_equal(load(&hip, "library: t\nactuation: { type: hip }\ngaits:\n"
                                "  - { name: free, type: free, alpha: 0.4 }\n"),
                     0);
    ocp_result rl, rh;
    assert_int_equal(solve(&legs, 0, legs.cfg.ocp, &rl), 0);
    assert_int_equal(solve(&hip, 0, hip.cfg.ocp, &rh), 0);
    assert_string_equal(rh.status_text, "ok");
    double de = fabs(rh.effort_rms - rl.effort_rms / sqrt(2.0)) / rh.effort_rms;
    double dT = fabs(rh.T_opt - rl.T_opt) / rl.T_opt;
    printf("hip effort %.12f, legs / sqrt 2 %.12f (rel %.2e); T %.12f vs %.12f (rel %.2e)\n",
           rh.effort_rms, rl.effort_rms / sqrt(2.0), de, rh.T_opt, rl.T_opt, dT);
    assert_true(de < 1e-8);
    assert_true(dT < 1e-8);
    ocp_result_free(&rl);
    ocp_result_free(&rh);
    dsg_config_free(&legs.cfg);
    dsg_config_free(&hip.cfg);
}

/* The joint torques a hip motor's gait reports are B u = (u, -u) (SPEC 10.1). */
static void test_hip_joint_torques_are_opposite(void **state)
{
    (void)state;
    fixture hip;
    assert_int_equal(load(&hip, "library: t\nactuation: { type: hip }\ngaits:\n"
                                "  - { name: free, type: free, alpha: 0.4 }\n"),
                     0);
    ocp_result rh;
    assert_int_equal(solve(&hip, 0, hip.cfg.ocp, &rh), 0);
    assert_string_equal(rh.status_text, "ok");
    for (int p = 0; p < rh.n_points; p++)
        assert_true(rh.u[p][1] == -rh.u[p][0]);
    ocp_result_free(&rh);
    dsg_config_free(&hip.cfg);
}

/* The free gait's NLP is homogeneous in the amplitude (states and torques scale with alpha,
 * the objective with alpha^2): its optimal period must not depend on alpha at all. */
static void test_free_gait_amplitude_independent(void **state)
{
    (void)state;
    static const double alphas[] = {1e-6, 1e-5, 1e-4, 1e-2, 0.1, 0.4, 1.0, 1.5};
    double ref = NAN, worst = 0.0;
    for (size_t i = 0; i < sizeof alphas / sizeof alphas[0]; i++) {
        char yaml[128];
        snprintf(yaml, sizeof yaml, "library: t\ngaits:\n  - { name: f, type: free, alpha: %g }\n",
                 alphas[i]);
        fixture fx;
        assert_int_equal(load(&fx, yaml), 0);
        ocp_result res;
        assert_int_equal(solve(&fx, 0, fx.cfg.ocp, &res), 0);
        if (isnan(ref))
            ref = res.omega_opt;
        printf("alpha %-6g omega_opt %.12f (rel %+.2e) effort/alpha %.12f %s, %d iterations\n",
               alphas[i], res.omega_opt, (res.omega_opt - ref) / ref, res.effort_rms / alphas[i],
               res.status_text, res.iterations);
        assert_string_equal(res.status_text, "ok");
        worst = fmax(worst, fabs(res.omega_opt - ref) / ref);
        ocp_result_free(&res);
        dsg_config_free(&fx.cfg);
    }
    assert_true(worst <= 1e-8);
}

static void test_mesh_convergence(void **state)
{
    (void)state;
    fixture fx;
    assert_int_equal(load(&fx, free_yaml), 0);
    double w, e;
    free_closed_form(&fx, &w, &e);
    double Texact = 2.0 * M_PI / w, err[3];
    const int Ns[3] = {10, 20, 40};
    for (int i = 0; i < 3; i++) {
        ocp_result res;
        ocp_options o = fx.cfg.ocp;
        o.intervals = Ns[i];
        o.tol = 1e-12;
        assert_int_equal(solve(&fx, 0, o, &res), 0);
        err[i] = fabs(res.T_opt - Texact);
        ocp_result_free(&res);
    }
    double p1 = log2(err[0] / err[1]), p2 = log2(err[1] / err[2]);
    printf("T_opt error N=10 %.3e, N=20 %.3e, N=40 %.3e: observed orders %.2f, %.2f\n", err[0],
           err[1], err[2], p1, p2);
    assert_true(p1 >= 3.0);
    assert_true(p2 >= 3.0);
    dsg_config_free(&fx.cfg);
}

/* Ipopt's second-order derivative checker at the natural-oscillation guess of gait gi of the
 * built-in library, with the library's actuation: and ocp: replaced by `head` (NULL: none). */
static void derivative_check_with(const char *head, ocp_objective obj, int gi, double sigma_v,
                                  double sigma_f)
{
    fixture fx;
    char yaml[4096];
    snprintf(yaml, sizeof yaml, "%s%s", head ? head : "", (const char *)dsg_builtin_paper_yaml);
    assert_int_equal(load(&fx, yaml), 0);
    char path[] = "/tmp/gd-dercheck-XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    close(fd);
    ocp_options o = fx.cfg.ocp;
    o.intervals = 20;
    o.n_stages = 1;
    o.schedule[0] = (dyn_smoothing){.sigma_v = sigma_v, .sigma_f = sigma_f, .sigma_p = 1.0};
    o.objective = obj;
    o.max_iter = 0;
    o.derivative_test = 1;
    o.ipopt_output_file = path;
    ocp_result res;
    assert_int_equal(solve(&fx, gi, o, &res), 0);
    ocp_result_free(&res);
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    char line[512];
    int clean = 0, checked = 0;
    while (fgets(line, sizeof line, f)) {
        if (strstr(line, "No errors detected by derivative checker"))
            clean = 1;
        if (strstr(line, "Starting derivative checker"))
            checked = 1;
        if (strstr(line, "Derivative checker detected"))
            printf("%s: %s", fx.cfg.gaits[gi].name, line);
    }
    fclose(f);
    unlink(path);
    assert_true(checked);
    assert_true(clean);
    dsg_config_free(&fx.cfg);
}

static void derivative_check(int gi, double sigma_v, double sigma_f)
{
    derivative_check_with(NULL, OCP_OBJECTIVE_EFFORT, gi, sigma_v, sigma_f);
}

static const char hip_head[] = "actuation: { type: hip }\n";

static void test_derivative_checker_hip(void **state)
{
    (void)state;
    derivative_check_with(hip_head, OCP_OBJECTIVE_EFFORT, 0, 0.05, 1.0);
    derivative_check_with(hip_head, OCP_OBJECTIVE_EFFORT, 1, 0.05, 1.0);
}

/* A motor whose copper loss is of the order of the mechanical power (R (u / n k_t)^2 with
 * u ~ 15 N m: 9 W), so that both parts of the objective are checked. */
static const char motor_head[] =
    "actuation: { motor: { torque_constant: 0.1, resistance: 0.4, gear_ratio: 100 } }\n";
static const char hip_motor_head[] = "actuation: { type: hip, motor: { torque_constant: 0.1, "
                                     "resistance: 0.4, gear_ratio: 100 } }\n";

static void test_derivative_checker_electrical(void **state)
{
    (void)state;
    for (int gi = 0; gi < 2; gi++) {
        derivative_check_with(motor_head, OCP_OBJECTIVE_ELECTRICAL, gi, 0.05, 1.0);
        derivative_check_with(hip_motor_head, OCP_OBJECTIVE_ELECTRICAL, gi, 0.05, 1.0);
    }
}

static void test_derivative_checker_walking(void **state)
{
    (void)state;
    derivative_check(0, 0.5, 10.0);
    derivative_check(0, 0.05, 1.0);
}

static void test_derivative_checker_jogging(void **state)
{
    (void)state;
    derivative_check(1, 0.5, 10.0);
    derivative_check(1, 0.05, 1.0);
}

/* The built-in library solved once for a group of tests, one property each: every gait at
 * the library's options, and the first two again on a mesh of 60 intervals (not a multiple
 * of the 25 of the coarse stage). */
enum { MAX_GAITS = 8, N_AT_60 = 2 };
typedef struct {
    fixture fx;
    ocp_result res[MAX_GAITS], r60[N_AT_60];
} builtin;

static ocp_options at_60(const builtin *B)
{
    ocp_options o = B->fx.cfg.ocp;
    o.intervals = 60;
    return o;
}

static int builtin_setup(void **state)
{
    builtin *B = calloc(1, sizeof *B);
    if (!B || load(&B->fx, (const char *)dsg_builtin_paper_yaml) || B->fx.cfg.n_gaits > MAX_GAITS)
        return -1;
    for (int gi = 0; gi < B->fx.cfg.n_gaits; gi++) {
        const ocp_result *r = &B->res[gi];
        if (solve(&B->fx, gi, B->fx.cfg.ocp, &B->res[gi]))
            return -1;
        double wql = B->fx.rows[gi].omega_ql;
        printf("%-10s omega_ql %.6f omega_opt %.6f (%+.3f%%) effort %.4f defect %.2e %s\n",
               B->fx.cfg.gaits[gi].name, wql, r->omega_opt, 100.0 * (r->omega_opt - wql) / wql,
               r->effort_rms, r->defect_exact, r->status_text);
    }
    for (int gi = 0; gi < N_AT_60; gi++)
        if (solve(&B->fx, gi, at_60(B), &B->r60[gi]))
            return -1;
    *state = B;
    return 0;
}

static int builtin_teardown(void **state)
{
    builtin *B = *state;
    for (int gi = 0; gi < B->fx.cfg.n_gaits; gi++)
        ocp_result_free(&B->res[gi]);
    for (int gi = 0; gi < N_AT_60; gi++)
        ocp_result_free(&B->r60[gi]);
    dsg_config_free(&B->fx.cfg);
    free(B);
    return 0;
}

static void test_builtin_gaits_solve_ok(void **state)
{
    const builtin *B = *state;
    for (int gi = 0; gi < B->fx.cfg.n_gaits; gi++)
        assert_string_equal(B->res[gi].status_text, "ok");
    for (int gi = 0; gi < N_AT_60; gi++)
        assert_string_equal(B->r60[gi].status_text, "ok");
}

static void test_builtin_omega_opt_within_half_pc_of_omega_ql(void **state)
{
    const builtin *B = *state;
    for (int gi = 0; gi < B->fx.cfg.n_gaits; gi++) {
        double wql = B->fx.rows[gi].omega_ql;
        assert_true(fabs(B->res[gi].omega_opt - wql) < 0.005 * wql);
    }
}

/* The cycle starts at (alpha, -alpha) at rest. */
static void test_builtin_cycles_start_at_alpha_at_rest(void **state)
{
    const builtin *B = *state;
    for (int gi = 0; gi < B->fx.cfg.n_gaits; gi++) {
        double a = B->fx.cfg.gaits[gi].contact.alpha, x[4], u[2];
        ocp_sample(&B->res[gi], 0.0, x, u);
        assert_true(fabs(x[0] - a) < 1e-12 && fabs(x[1] + a) < 1e-12);
        assert_true(fabs(x[2]) < 1e-12 && fabs(x[3]) < 1e-12);
    }
}

/* The mirror symmetry of the cycle: q2(t) = q1(t + T/2), and so for the velocities. */
static void test_builtin_cycles_mirror_symmetric(void **state)
{
    const builtin *B = *state;
    for (int gi = 0; gi < B->fx.cfg.n_gaits; gi++) {
        const ocp_result *res = &B->res[gi];
        double x[4], u[2], y[4], v[2], worst = 0.0;
        for (int k = 0; k < 97; k++) {
            double t = res->T_opt * k / 97.0 * 0.5;
            ocp_sample(res, t, x, u);
            ocp_sample(res, t + 0.5 * res->T_opt, y, v);
            worst = fmax(worst, fabs(x[1] - y[0]) + fabs(x[0] - y[1]) + fabs(x[3] - y[2]));
        }
        assert_true(worst < 1e-12);
    }
}

/* The first stage on the coarse mesh is only a path: the whole continuation on the full mesh
 * reaches the same optimum of the same discretisation. */
static void test_builtin_coarse_stage_reaches_full_mesh_optimum(void **state)
{
    const builtin *B = *state;
    for (int gi = 0; gi < B->fx.cfg.n_gaits; gi++)
        same_as_full_mesh(&B->fx, gi, B->fx.cfg.ocp, &B->res[gi], 1e-8, "coarse first stage");
}

/* The coarse solution carried to a mesh that is not a multiple of it (25 to 60 intervals:
 * fine points inside coarse intervals) starts the fine stage close to its optimum... */
static void test_coarse_carried_to_60_starts_near_the_optimum(void **state)
{
    const builtin *B = *state;
    for (int gi = 0; gi < N_AT_60; gi++) {
        assert_int_equal(B->r60[gi].n_stages_run, 2);
        assert_true(B->r60[gi].stage_iterations[1] <= 3);
    }
}

/* ... which is again the full-mesh one. */
static void test_coarse_carried_to_60_reaches_full_mesh_optimum(void **state)
{
    const builtin *B = *state;
    for (int gi = 0; gi < N_AT_60; gi++)
        same_as_full_mesh(&B->fx, gi, at_60(B), &B->r60[gi], 1e-8, "N = 60 over 25");
}

/* Optimality in T: fixing the period 1% away costs effort. */
static void test_builtin_optimal_in_period(void **state)
{
    const builtin *B = *state;
    for (int gi = 0; gi < B->fx.cfg.n_gaits; gi++)
        for (int s = -1; s <= 1; s += 2) {
            ocp_result fixed;
            ocp_options of = B->fx.cfg.ocp;
            of.fixed_period = B->res[gi].T_opt * (1.0 + 0.01 * s);
            assert_int_equal(solve(&B->fx, gi, of, &fixed), 0);
            assert_string_equal(fixed.status_text, "ok");
            assert_true(fixed.objective > B->res[gi].objective);
            ocp_result_free(&fixed);
        }
}

/* A gait the coarse mesh does not resolve (wide, stiff jogging contact at alpha 0.8): the
 * coarse stage gives up, and the continuation on the full mesh from the natural guess
 * reaches the same optimum as without a coarse stage. */
static void test_coarse_fallback(void **state)
{
    (void)state;
    fixture fx;
    assert_int_equal(load(&fx, "library: t\nocp: { intervals: 50 }\ngaits:\n"
                               "  - { name: j8, type: jogging, alpha: 0.8, delta: 0.5, gamma: "
                               "50000 }\n"),
                     0);
    ocp_result res;
    assert_int_equal(solve(&fx, 0, fx.cfg.ocp, &res), 0);
    assert_string_equal(res.status_text, "ok");
    int full_it = same_as_full_mesh(&fx, 0, fx.cfg.ocp, &res, 1e-10, "coarse mesh unresolved");
    assert_true(res.iterations > full_it);
    ocp_result_free(&res);
    dsg_config_free(&fx.cfg);
}

/* Failures are reported with their Ipopt status, never a crash. */
static void test_failures_reported_with_their_ipopt_status(void **state)
{
    (void)state;
    fixture fx;
    assert_int_equal(
        load(&fx, "library: t\ngaits:\n"
                  "  - { name: weak, type: walking, alpha: 0.4, F_w: 100, u_max: 0.5 }\n"
                  "  - { name: short, type: walking, alpha: 0.4, F_w: 100, max_iter: 1 }\n"),
        0);
    ocp_result res;
    dsg_job job0 = dsg_job_of(&fx.cfg, 0), job1 = dsg_job_of(&fx.cfg, 1);
    int failed = dsg_optimise_gait(&job0, NULL, &fx.rows[0], &res) != DSG_STATUS_OK;
    printf("u_max 0.5: %s\n", fx.rows[0].status);
    assert_int_equal(failed, 1);
    assert_true(strncmp(fx.rows[0].status, "ipopt:", 6) == 0);
    ocp_result_free(&res);
    failed = dsg_optimise_gait(&job1, NULL, &fx.rows[1], &res) != DSG_STATUS_OK;
    assert_int_equal(failed, 1);
    assert_string_equal(fx.rows[1].status, "ipopt:Maximum_Iterations_Exceeded");
    ocp_result_free(&res);
    dsg_config_free(&fx.cfg);
}

/* The resolver is ocp_solve's last stage at a fixed period, set up once: along a chain of
 * periods (the first the optimum's own, which stops before any iteration and so leaves the
 * structure to the next), each solve from the last one's solution has the same status,
 * iterations and effort as ocp_solve from the same start. */
static void test_resolver_same_as_ocp_solve(void **state)
{
    (void)state;
    fixture fx;
    assert_int_equal(load(&fx, "library: t\nocp: { intervals: 50 }\ngaits:\n"
                               "  - { name: w, type: walking, alpha: 0.4, F_w: 100 }\n"),
                     0);
    ocp_problem prob = dsg_ocp_problem(&fx.cfg, 0, &fx.rows[0]);
    ocp_result opt, a = {0}, b = {0};
    assert_int_equal(solve(&fx, 0, fx.cfg.ocp, &opt), 0);
    char err[256];
    ocp_resolver *rs = ocp_resolver_new(&prob, &fx.cfg.ocp, err, sizeof err);
    assert_non_null(rs);
    ocp_warm wa = {0}, wb = {0};
    assert_int_equal(ocp_warm_copy(&wa, &opt.warm), 0);
    assert_int_equal(ocp_warm_copy(&wb, &opt.warm), 0);
    for (int k = 0; k < 5; k++) {
        ocp_options o = fx.cfg.ocp;
        o.fixed_period = opt.T_opt * (1.0 + 0.03 * k);
        o.max_iter = 100;
        assert_int_equal(ocp_solve(&prob, &o, &wa, &a, err, sizeof err), 0);
        assert_int_equal(ocp_resolver_solve(rs, o.fixed_period, &wb, 100, &b, err, sizeof err), 0);
        double d = fabs(a.effort_rms - b.effort_rms) / a.effort_rms;
        printf("           T %.6f s: ocp_solve %d it %s, resolver %d it %s, d effort %.1e\n",
               o.fixed_period, a.iterations, a.status_text, b.iterations, b.status_text, d);
        assert_string_equal(a.status_text, "ok");
        assert_string_equal(b.status_text, "ok");
        assert_int_equal(a.iterations, b.iterations);
        assert_true(b.T_opt == o.fixed_period);
        assert_true(d < 1e-12);
        assert_int_equal(ocp_warm_copy(&wa, &a.warm), 0);
        assert_int_equal(ocp_warm_copy(&wb, &b.warm), 0);
        ocp_result_free(&a);
        ocp_result_free(&b);
    }
    ocp_warm_free(&wa);
    ocp_warm_free(&wb);
    ocp_resolver_free(rs);
    ocp_result_free(&opt);
    dsg_config_free(&fx.cfg);
}

/* Ipopt reads ./ipopt.opt unless told otherwise: one that allows no iteration, in the
 * working directory of both solvers (the C interface and the resolver's application),
 * must change nothing. */
static void test_no_options_file_read(void **state)
{
    (void)state;
    fixture fx;
    assert_int_equal(load(&fx, "library: t\nocp: { intervals: 30 }\ngaits:\n"
                               "  - { name: w, type: walking, alpha: 0.4, F_w: 100 }\n"),
                     0);
    char dir[] = "/tmp/gd-test-ipopt-opt-XXXXXX", path[64], cwd[4096];
    assert_non_null(mkdtemp(dir));
    snprintf(path, sizeof path, "%s/ipopt.opt", dir);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs("max_iter 0\n", f);
    assert_int_equal(fclose(f), 0);
    assert_non_null(getcwd(cwd, sizeof cwd));
    assert_int_equal(chdir(dir), 0);
    ocp_result opt, at = {0};
    int solved = solve(&fx, 0, fx.cfg.ocp, &opt);
    ocp_problem prob = dsg_ocp_problem(&fx.cfg, 0, &fx.rows[0]);
    char err[256];
    ocp_resolver *rs = solved ? NULL : ocp_resolver_new(&prob, &fx.cfg.ocp, err, sizeof err);
    int resolved =
        rs ? ocp_resolver_solve(rs, 1.05 * opt.T_opt, &opt.warm, 100, &at, err, sizeof err) : -1;
    assert_int_equal(chdir(cwd), 0);
    unlink(path);
    rmdir(dir);
    assert_int_equal(solved, 0);
    printf("           with ./ipopt.opt: %d iterations (%s), resolver %d (%s)\n", opt.iterations,
           opt.status_text, at.iterations, resolved ? "-" : at.status_text);
    assert_string_equal(opt.status_text, "ok");
    assert_true(opt.iterations > 0);
    assert_int_equal(resolved, 0);
    assert_string_equal(at.status_text, "ok");
    assert_true(at.iterations > 0);
    ocp_resolver_free(rs);
    ocp_result_free(&at);
    ocp_result_free(&opt);
    dsg_config_free(&fx.cfg);
}

/* The progress callback of a long solve: with a period shorter than an iteration it is
 * called at every iteration past the first, stage by stage, the iteration counting up
 * within a stage and the elapsed time never going back; with a period longer than the
 * solve, never. */
typedef struct {
    int calls, last_stage, last_iter, order_ok, n_stages;
    double last_ms;
} progress_log;

static void log_progress(void *ctx, int stage, int n_stages, int iteration, double elapsed_ms)
{
    progress_log *p = ctx;
    if (p->calls &&
        (stage < p->last_stage || (stage == p->last_stage && iteration <= p->last_iter) ||
         elapsed_ms < p->last_ms))
        p->order_ok = 0;
    p->calls++;
    p->last_stage = stage;
    p->last_iter = iteration;
    p->last_ms = elapsed_ms;
    p->n_stages = n_stages;
}

/* The free gait solved with progress every `every_ms` into *log, every stage on the mesh
 * that reports; the result in *res. Returns the number of stages it was given. */
static int solve_with_progress(double every_ms, progress_log *log, ocp_result *res)
{
    fixture fx;
    assert_int_equal(load(&fx, free_yaml), 0);
    ocp_options o = fx.cfg.ocp;
    o.coarse_intervals = 0;
    o.progress = log_progress;
    o.progress_ctx = log;
    o.progress_ms = every_ms;
    assert_int_equal(solve(&fx, 0, o, res), 0);
    dsg_config_free(&fx.cfg);
    return o.n_stages;
}

static void test_progress_at_every_iteration_in_order(void **state)
{
    (void)state;
    progress_log log = {.order_ok = 1};
    ocp_result res;
    int n_stages = solve_with_progress(1e-9, &log, &res);
    int iterations = res.iterations;
    printf("progress: %d calls over %d iterations in %d stages\n", log.calls, iterations,
           res.n_stages_run);
    assert_string_equal(res.status_text, "ok");
    assert_true(log.order_ok);
    assert_int_equal(log.n_stages, n_stages);
    assert_int_equal(log.last_stage, res.n_stages_run - 1);
    /* Ipopt calls back at iteration 0 of each stage too: one call per iteration and stage. */
    assert_int_equal(log.calls, iterations + res.n_stages_run);
    ocp_result_free(&res);
}

static void test_no_progress_within_its_period(void **state)
{
    (void)state;
    progress_log none = {.order_ok = 1};
    ocp_result res;
    solve_with_progress(1e9, &none, &res);
    assert_int_equal(none.calls, 0);
    ocp_result_free(&res);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_free_gait_analytic),
        cmocka_unit_test(test_hip_free_gait_is_legs_over_sqrt2),
        cmocka_unit_test(test_hip_joint_torques_are_opposite),
        cmocka_unit_test(test_free_gait_amplitude_independent),
        cmocka_unit_test(test_derivative_checker_hip),
        cmocka_unit_test(test_derivative_checker_electrical),
        cmocka_unit_test(test_mesh_convergence),
        cmocka_unit_test(test_derivative_checker_walking),
        cmocka_unit_test(test_derivative_checker_jogging),
        cmocka_unit_test(test_coarse_fallback),
        cmocka_unit_test(test_failures_reported_with_their_ipopt_status),
        cmocka_unit_test(test_resolver_same_as_ocp_solve),
        cmocka_unit_test(test_no_options_file_read),
        cmocka_unit_test(test_progress_at_every_iteration_in_order),
        cmocka_unit_test(test_no_progress_within_its_period),
    };
    const struct CMUnitTest builtin_gaits[] = {
        cmocka_unit_test(test_builtin_gaits_solve_ok),
        cmocka_unit_test(test_builtin_omega_opt_within_half_pc_of_omega_ql),
        cmocka_unit_test(test_builtin_cycles_start_at_alpha_at_rest),
        cmocka_unit_test(test_builtin_cycles_mirror_symmetric),
        cmocka_unit_test(test_builtin_coarse_stage_reaches_full_mesh_optimum),
        cmocka_unit_test(test_coarse_carried_to_60_starts_near_the_optimum),
        cmocka_unit_test(test_coarse_carried_to_60_reaches_full_mesh_optimum),
        cmocka_unit_test(test_builtin_optimal_in_period),
    };
    int failed = cmocka_run_group_tests_name("built-in gaits", builtin_gaits, builtin_setup,
                                             builtin_teardown);
    return failed + cmocka_run_group_tests_name("others", tests, NULL, NULL);
}
