/* The event-driven CVODE simulation: conservation, the free gait's frequency, events that
 * land on every kink, and sliding modes that stop instead of hanging. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include <cmocka.h>

#include "dyn_freq.h"
#include "dyn_natural.h"

static dyn_model model_with(double mu, double ks, double kc)
{
    dyn_physical p = dyn_physical_nominal();
    p.damping = mu;
    p.leg_stiffness = ks;
    p.hip_stiffness = kc;
    dyn_model m;
    char err[128];
    assert_int_equal(dyn_model_from_physical(&p, &m, err, sizeof err), 0);
    return m;
}

/* mu = 0, free gait, no actuation: energy is conserved over 50 cycles. */
static void test_energy_conserved(void **state)
{
    (void)state;
    dyn_model m = model_with(0.0, 100.0, 100.0);
    dyn_contact c;
    char err[128];
    assert_int_equal(dyn_contact_free(0.4, 1.0, &c, err, sizeof err), 0);
    dyn_sim_setup s = {.model = &m, .contact = &c, .rtol = 1e-13, .atol = 1e-15};
    double x0[4] = {0.4, -0.3, 0.0, 0.5}, T = 2.0 * M_PI / 10.233;
    dyn_sim_stats st;
    assert_int_equal(dyn_simulate(&s, x0, 50.0 * T, NULL, &st, err, sizeof err), 0);
    assert_int_equal(st.status, DYN_SIM_OK);
    double e0 = dyn_model_energy(&m, x0, x0 + 2);
    double e1 = dyn_model_energy(&m, st.x_end, st.x_end + 2);
    printf("energy drift over 50 cycles: %.3e relative (%ld steps)\n", fabs(e1 - e0) / e0,
           st.steps);
    assert_true(fabs(e1 - e0) / e0 < 1e-8);
}

/* With damping, the gait-mode energy decays as exp(-mu t) on average. */
static void test_energy_decay_rate(void **state)
{
    (void)state;
    dyn_model m = model_with(0.2, 100.0, 100.0);
    dyn_contact c;
    char err[128];
    assert_int_equal(dyn_contact_free(0.4, 1.0, &c, err, sizeof err), 0);
    dyn_sim_setup s = {.model = &m, .contact = &c, .rtol = 1e-11, .atol = 1e-13};
    double x0[4] = {0.4, -0.4, 0.0, 0.0};
    /* Underdamped mode: energy at the same phase after n periods falls by exp(-mu n Td). */
    double wl = sqrt(349.05 / (10.0 / 3.0)), wd = sqrt(wl * wl - 0.01), Td = 2.0 * M_PI / wd;
    dyn_sim_stats st;
    assert_int_equal(dyn_simulate(&s, x0, 20.0 * Td, NULL, &st, err, sizeof err), 0);
    double ratio = dyn_model_energy(&m, st.x_end, st.x_end + 2) / dyn_model_energy(&m, x0, x0 + 2);
    /* At t = n Td the decaying cosine q = a e^{-mu t/2}(cos + (mu/2wd) sin) repeats its
     * phase exactly, so the energy ratio is exp(-mu n Td). */
    assert_true(fabs(ratio - exp(-0.2 * 20.0 * Td)) < 1e-7);
}

/* The natural-oscillation feedback cancels damping: the free gait oscillates at omega_lin. */
static void test_free_omega_nl(void **state)
{
    (void)state;
    dyn_model m = model_with(0.2, 100.0, 100.0);
    dyn_contact c;
    char err[128];
    dyn_modes md;
    assert_int_equal(dyn_contact_free(0.4, 1.0, &c, err, sizeof err), 0);
    assert_int_equal(dyn_modes_solve(&m, 0.0, &md, err, sizeof err), 0);
    dyn_nl_setup nl = {.model = &m,
                       .contact = &c,
                       .mode = {md.z[md.gait][0], md.z[md.gait][1]},
                       .omega0 = md.omega[md.gait],
                       .cycles = 10};
    dyn_nl_result r;
    assert_int_equal(dyn_measure_omega_nl(&nl, &r), DYN_SIM_OK);
    printf("free gait: omega_nl %.9f omega_lin %.9f amp_nl %.6f\n", r.omega_nl, md.omega[md.gait],
           r.amp_nl);
    assert_true(fabs(r.omega_nl - md.omega[md.gait]) / md.omega[md.gait] < 1e-6);
    assert_true(fabs(r.amp_nl - 0.4) < 0.02 * 0.4);
    assert_true(r.spread < 1e-3);
}

/* Every contact switch on a walking gait is an event: no step straddles a kink. Both
 * free-running (decaying) and under the natural-oscillation feedback (steady). */
static void test_events_on_kinks(void **state)
{
    (void)state;
    dyn_model m = model_with(0.2, 100.0, 100.0);
    dyn_contact c;
    char err[128];
    assert_int_equal(dyn_contact_walking(0.4, 100.0, 20000.0, 1.0, &c, err, sizeof err), 0);
    dyn_sim_setup s = {.model = &m, .contact = &c, .rtol = 1e-10, .atol = 1e-12};
    double x0[4] = {0.35, -0.35, 0.0, 0.0};
    dyn_sim_stats st;
    assert_int_equal(dyn_simulate(&s, x0, 5.0, NULL, &st, err, sizeof err), 0);
    assert_int_equal(st.status, DYN_SIM_OK);
    assert_true(st.events > 20);
    assert_true(st.max_straddle == 0.0);

    dyn_natural_fb fb = {
        .model = &m, .z = {1.0, -1.0}, .alpha = 0.4, .gain_p = 2.0, .gain_i = 0.3, .kappa = 1.0};
    dyn_sim_setup a = {.model = &m,
                       .contact = &c,
                       .feedback = dyn_natural_feedback,
                       .feedback_ctx = &fb,
                       .ctrl_root = dyn_natural_root,
                       .on_ctrl_root = dyn_natural_turn,
                       .rtol = 1e-10,
                       .atol = 1e-12};
    dyn_sim_log log = {0};
    assert_int_equal(dyn_simulate(&a, x0, 30.0, &log, &st, err, sizeof err), 0);
    assert_int_equal(st.status, DYN_SIM_OK);
    /* Per cycle each leg reverses twice and q1 - q2 crosses zero twice: at least six
     * events a cycle, each on its own root. */
    int cycles = log.n_crossings - 1;
    printf("walking under feedback: %d cycles, %ld events, %ld steps, straddle %g\n", cycles,
           st.events, st.steps, st.max_straddle);
    assert_true(cycles > 40);
    assert_true(st.events >= 6L * cycles);
    assert_true(log.n_turns >= 2 * cycles);
    assert_true(st.max_straddle == 0.0);
    free(fb.turn_eta);
    dyn_sim_log_free(&log);
}

/* Weak springs: a leg sticks at q' = 0 (sliding mode): reported, quickly. */
static void test_sliding_detected(void **state)
{
    (void)state;
    dyn_model m = model_with(0.2, 0.0, 10.0);
    dyn_contact c;
    char err[128];
    assert_int_equal(dyn_contact_walking(0.4, 150.0, 20000.0, 1.0, &c, err, sizeof err), 0);
    dyn_sim_setup s = {
        .model = &m, .contact = &c, .rtol = 1e-10, .atol = 1e-12, .max_events = 100000};
    double x0[4] = {0.4, -0.4, 0.0, 0.0};
    dyn_sim_stats st;
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    assert_int_equal(dyn_simulate(&s, x0, 60.0, NULL, &st, err, sizeof err), 0);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    double wall = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
    printf("weak springs: status %d at t = %.4f s after %ld events, %.3f s of wall time\n",
           st.status, st.t_end, st.events, wall);
    assert_int_equal(st.status, DYN_SIM_SLIDING);
    /* The bound: a sliding mode is reported within a second, never a hang. */
    assert_true(wall < 1.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_energy_conserved), cmocka_unit_test(test_energy_decay_rate),
        cmocka_unit_test(test_free_omega_nl),    cmocka_unit_test(test_events_on_kinks),
        cmocka_unit_test(test_sliding_detected),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
