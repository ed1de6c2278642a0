/* The runtime controller (runtime/gaitctl.c) against the continuous one (dyn_track.c) it
 * samples: at a sample, its torque is the continuous loop's feedback and its held drive the
 * continuous oscillator's right-hand side, for the same state, phase and frequency; its
 * rule advances the oscillator exactly for a constant drive; a bad sample is refused with
 * the state untouched; and controllers in two threads give the torques of one. */
#include <math.h>
#include <pthread.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "gaitctl.h"
#include "solved_walk.h"

/* States away from the gait, phases inside the half cycles (the continuous loop moves the
 * phase off a multiple of pi by 1e-10; these stay clear of that). */
static const double probe_x[3][4] = {
    {0.31, -0.22, 0.4, -0.9}, {-0.05, 0.12, -1.3, 0.7}, {0.2, -0.35, 0.0, 0.25}};
static const double probe_psi[3] = {0.7, 2.9, 4.4};
static const double probe_omega[3] = {9.1, 9.9, 10.4};

/* Probe k sampled by the runtime (torque u, held drive d) and evaluated by the continuous
 * loop (feedback uc, oscillator dc), at the same state, phase and frequency. */
static void probe(const solved_walk *s, int k, double u[2], double d[2], double uc[2], double dc[2])
{
    dyn_track_loop loop;
    dyn_sim_setup setup;
    dyn_track_setup(&s->tr, &s->cfg.gaits[0].model, &s->cfg.gaits[0].contact, &loop, &setup);
    struct gaitctl c;
    assert_int_equal(gaitctl_init(&c, &s->g), GAITCTL_OK);
    assert_int_equal(gaitctl_reset(&c, probe_psi[k], probe_omega[k]), GAITCTL_OK);
    assert_int_equal(gaitctl_step(&c, 1e-3, probe_x[k], probe_x[k] + 2, u), GAITCTL_OK);
    d[0] = c.dpsi;
    d[1] = c.domega;
    double du_dx[2][4], xc[2] = {probe_psi[k], probe_omega[k]};
    setup.feedback(setup.feedback_ctx, 0.0, probe_x[k], xc, uc, du_dx, NULL);
    setup.ctrl(setup.feedback_ctx, 0.0, probe_x[k], xc, dc, NULL);
}

static double rel(double a, double b)
{
    return fabs(a - b) / (1.0 + fabs(b));
}

/* The sample's torque is the continuous feedback u(x, psi, omega). */
static void test_torque_is_the_continuous_feedback(void **state)
{
    double worst = 0.0, u[2], d[2], uc[2], dc[2];
    for (int k = 0; k < 3; k++) {
        probe(*state, k, u, d, uc, dc);
        worst = fmax(worst, fmax(rel(u[0], uc[0]), rel(u[1], uc[1])));
    }
    printf("torque against the continuous feedback: %.2e relative\n", worst);
    assert_true(worst < 1e-12);
}

/* The held drive is the continuous oscillator's (psi', omega') at the sample. */
static void test_drive_is_the_continuous_oscillator(void **state)
{
    double worst = 0.0, u[2], d[2], uc[2], dc[2];
    for (int k = 0; k < 3; k++) {
        probe(*state, k, u, d, uc, dc);
        worst = fmax(worst, fmax(rel(d[0], dc[0]), rel(d[1], dc[1])));
    }
    printf("drive against the continuous oscillator: %.2e relative\n", worst);
    assert_true(worst < 1e-12);
}

/* With the drive held (psi' = p, omega' = d between samples), two samples dt apart move
 * the oscillator by the exact solution psi + p dt + d dt^2 / 2, omega + d dt. */
static void test_constant_drive_is_integrated_exactly(void **state)
{
    solved_walk *s = *state;
    struct gaitctl c;
    gaitctl_init(&c, &s->g);
    gaitctl_reset(&c, 1.1, 9.3);
    double u[2], dt = 2e-3;
    gaitctl_step(&c, dt, probe_x[0], probe_x[0] + 2, u);
    double p = c.dpsi, d = c.domega, psi = c.psi, omega = c.omega;
    gaitctl_step(&c, dt, probe_x[1], probe_x[1] + 2, u);
    assert_true(fabs(gaitctl_phase(&c) - (psi + p * dt + 0.5 * d * dt * dt)) < 1e-15 * 4.0);
    assert_true(fabs(gaitctl_frequency(&c) - (omega + d * dt)) < 1e-15 * 16.0);
    assert_true(d != 0.0); /* the probe is off the gait: the drive is not trivially zero */
}

/* A sample that is not finite, or a dt <= 0, is refused: a code, zero torque, the state as
 * it was. */
static void test_bad_samples_leave_the_state(void **state)
{
    solved_walk *s = *state;
    struct gaitctl c;
    gaitctl_init(&c, &s->g);
    double u[2], q[2] = {0.3, -0.3}, dq[2] = {0.1, 0.2};
    assert_int_equal(gaitctl_step(&c, 1e-3, q, dq, u), GAITCTL_OK);
    struct gaitctl before = c;
    const double bad[] = {NAN, INFINITY, -INFINITY};
    for (int b = 0; b < 3; b++)
        for (int i = 0; i < 4; i++) {
            double qq[2] = {q[0], q[1]}, dd[2] = {dq[0], dq[1]};
            (i < 2 ? qq : dd)[i % 2] = bad[b];
            u[0] = u[1] = 7.0;
            assert_int_equal(gaitctl_step(&c, 1e-3, qq, dd, u), GAITCTL_ENOTFINITE);
            assert_true(u[0] == 0.0 && u[1] == 0.0);
            assert_memory_equal(&c, &before, sizeof c);
        }
    const double bad_dt[] = {0.0, -1e-3, NAN, INFINITY};
    for (int b = 0; b < 4; b++) {
        u[0] = u[1] = 7.0;
        assert_int_equal(gaitctl_step(&c, bad_dt[b], q, dq, u), GAITCTL_EDT);
        assert_true(u[0] == 0.0 && u[1] == 0.0);
        assert_memory_equal(&c, &before, sizeof c);
    }
}

/* A hip motor applies the joint torques' antisymmetric part, m = (u1 - u2) / 2; every
 * actuator saturates at u_max. */
static void test_actuation_projects_and_saturates(void **state)
{
    solved_walk *s = *state;
    struct gaitctl_gait g = s->g;
    double uj[2] = {30.0, -10.0}, u[2];
    g.actuation = GAITCTL_HIP;
    g.u_max = 0.0;
    gaitctl_actuate(&g, uj, u);
    assert_true(u[0] == 20.0);
    g.u_max = 15.0;
    gaitctl_actuate(&g, uj, u);
    assert_true(u[0] == 15.0);
    g.actuation = GAITCTL_LEGS;
    gaitctl_actuate(&g, uj, u);
    assert_true(u[0] == 15.0 && u[1] == -10.0);
}

enum { THREAD_STEPS = 20000 };

typedef struct {
    const struct gaitctl_gait *g;
    double u[THREAD_STEPS][2];
} run_log;

/* A controller on a fixed synthetic measurement stream: a slightly detuned gait. */
static void *run_controller(void *arg)
{
    run_log *r = arg;
    struct gaitctl c;
    gaitctl_init(&c, r->g);
    for (int k = 0; k < THREAD_STEPS; k++) {
        double t = 1e-3 * k, w = 0.97 * r->g->omega_ref;
        double q[2] = {0.4 * cos(w * t), -0.4 * cos(w * t)};
        double dq[2] = {-0.4 * w * sin(w * t), 0.4 * w * sin(w * t)};
        gaitctl_step(&c, 1e-3, q, dq, r->u[k]);
    }
    return NULL;
}

static void test_two_threads_give_the_torques_of_one(void **state)
{
    solved_walk *s = *state;
    run_log *one = calloc(1, sizeof *one), *a = calloc(1, sizeof *a), *b = calloc(1, sizeof *b);
    assert_non_null(one);
    assert_non_null(a);
    assert_non_null(b);
    one->g = a->g = b->g = &s->g;
    run_controller(one);
    pthread_t ta, tb;
    assert_int_equal(pthread_create(&ta, NULL, run_controller, a), 0);
    assert_int_equal(pthread_create(&tb, NULL, run_controller, b), 0);
    pthread_join(ta, NULL);
    pthread_join(tb, NULL);
    assert_memory_equal(one->u, a->u, sizeof one->u);
    assert_memory_equal(one->u, b->u, sizeof one->u);
    free(one);
    free(a);
    free(b);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_torque_is_the_continuous_feedback),
        cmocka_unit_test(test_drive_is_the_continuous_oscillator),
        cmocka_unit_test(test_constant_drive_is_integrated_exactly),
        cmocka_unit_test(test_bad_samples_leave_the_state),
        cmocka_unit_test(test_actuation_projects_and_saturates),
        cmocka_unit_test(test_two_threads_give_the_torques_of_one),
    };
    return cmocka_run_group_tests(tests, solved_walk_setup, solved_walk_teardown);
}
