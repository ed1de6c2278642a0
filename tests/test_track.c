/* The entrainment controller on the free gait, whose optimal gait is known in closed form
 * (SPEC 4): q = alpha (1, -1) cos(w t), w^2 = omega_lin^2 - mu^2 / 2. Played back from
 * its own start, the loop must stay on it; started elsewhere and at the wrong frequency,
 * the oscillator must find w, the only frequency at which the reference is a motion of the
 * plant. */
#include <complex.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "dyn_freq.h"
#include "dyn_track.h"

typedef struct {
    const dyn_model *m;
    double alpha, w; /* rad, rad/s */
} free_ref;

/* The closed-form optimum and its inverse-dynamics torque at phase psi. */
static void free_reference(void *ctx, double psi, double x[4], double u[2], double acc[2])
{
    const free_ref *r = ctx;
    double z[2] = {1.0, -1.0}, a[2];
    for (int i = 0; i < 2; i++) {
        x[i] = r->alpha * z[i] * cos(psi);
        x[2 + i] = -r->alpha * r->w * z[i] * sin(psi);
        a[i] = -r->w * r->w * x[i];
    }
    double tau[2] = {0.0, 0.0};
    dyn_model_inverse(r->m, x, x + 2, a, tau, u);
    if (acc)
        memcpy(acc, a, sizeof a);
}

typedef struct {
    dyn_model m;
    dyn_contact c;
    free_ref ref;
    dyn_tracker tr;
} fixture;

static void setup_free(fixture *f)
{
    dyn_physical p = dyn_physical_nominal();
    char err[128];
    assert_int_equal(dyn_model_from_physical(&p, &f->m, err, sizeof err), 0);
    assert_int_equal(dyn_contact_free(0.4, 1.0, &f->c, err, sizeof err), 0);
    dyn_modes md;
    assert_int_equal(dyn_modes_solve(&f->m, 0.0, &md, err, sizeof err), 0);
    double wl = md.omega[md.gait];
    f->ref = (free_ref){.m = &f->m, .alpha = 0.4, .w = sqrt(wl * wl - 0.5 * f->m.mu * f->m.mu)};
    double z[2] = {1.0, -1.0};
    dyn_tracker_defaults(&f->tr, &f->m, z, f->ref.w, 0.4);
    f->tr.ref = free_reference;
    f->tr.ref_ctx = &f->ref;
}

/* The free plant from q = (q0, -q0) at rest, the oscillator at omega0, for some cycles of
 * the closed-form gait, 100 samples a cycle. */
static dyn_track_scenario free_scenario(const fixture *f, double q0, double omega0, double cycles)
{
    double T = 2.0 * M_PI / f->ref.w;
    return (dyn_track_scenario){.plant = &f->m,
                                .contact = &f->c,
                                .x0 = {q0, -q0, 0.0, 0.0},
                                .omega0 = omega0,
                                .t_end = cycles * T,
                                .sample_dt = T / 100.0};
}

/* Simulates a scenario that must run to its end. */
static void simulate_ok(const fixture *f, const dyn_track_scenario *sc, dyn_track_run *run)
{
    char err[128];
    assert_int_equal(dyn_track_simulate(&f->tr, sc, run, err, sizeof err), 0);
    assert_int_equal(run->stats.status, DYN_SIM_OK);
}

/* On the reference from the start: no error, period 2 pi / w, torque = feed-forward. */
static void test_stays_on_exact_gait(void **state)
{
    (void)state;
    fixture f;
    setup_free(&f);
    double T = 2.0 * M_PI / f.ref.w;
    dyn_track_scenario sc = free_scenario(&f, 0.4, f.ref.w, 20.0);
    dyn_track_run run;
    simulate_ok(&f, &sc, &run);
    double P, e, u;
    dyn_track_tail(&run, 10, &P, &e, &u);
    /* Mean squared torque |u|^2 of the closed form: j^2 alpha^2 (mu^2 wl^2 - mu^4 / 4). */
    double j = f.m.J[0][0], mu = f.m.mu, wl2 = f.ref.w * f.ref.w + 0.5 * mu * mu;
    double effort = sqrt(j * j * 0.16 * (mu * mu * wl2 - 0.25 * mu * mu * mu * mu));
    printf("on the gait: period %.12f (2pi/w %.12f), error %.2e rad, effort %.9f (%.9f)\n", P, T, e,
           u, effort);
    assert_true(fabs(P - T) / T < 1e-7);
    assert_true(e < 1e-7);
    /* The cycle means are sample means over 100 samples per cycle: 1e-5 is their bias. */
    assert_true(fabs(u - effort) / effort < 1e-5);
    assert_true(run.stats.rhs_evals > 0 && run.n_cycles >= 19);
    dyn_track_run_free(&run);
}

/* From q = (0.1, -0.1) at rest with the oscillator 8 % fast: it settles on w. */
static void test_finds_the_frequency(void **state)
{
    (void)state;
    fixture f;
    setup_free(&f);
    double T = 2.0 * M_PI / f.ref.w;
    dyn_track_scenario sc = free_scenario(&f, 0.1, 1.08 * f.ref.w, 40.0);
    dyn_track_run run;
    simulate_ok(&f, &sc, &run);
    double P, e, u;
    dyn_track_tail(&run, 10, &P, &e, &u);
    int settled = dyn_track_settled_from(&run, 0, 0.02 * 0.4);
    const double *last = run.samples + (size_t)(run.n_samples - 1) * DYN_TRACK_COLS;
    printf("from rest, 8 %% fast: settled at cycle %d, period %.10f (%.10f), omega_c %.9f "
           "(w %.9f), error %.2e rad\n",
           settled, P, T, last[10], f.ref.w, e);
    assert_true(settled >= 0 && settled < 15);
    assert_true(run.err_rms[0] > 0.0);
    /* Strong PD lets the plant follow almost any rate, so the phase lead hardly sees a
     * frequency error: from 8 % to 1e-6 in 40 cycles needs the strong frequency adaptation
     * (a loop whose slowest multiplier is 0.8 a cycle gets to 1e-4). */
    assert_true(fabs(P - T) / T < 1e-6);
    assert_true(fabs(last[10] - f.ref.w) / f.ref.w < 1e-6);
    assert_true(e < 1e-5);
    dyn_track_run_free(&run);
}

/* A push is absorbed: the error peaks, then returns under 2 % of alpha within cycles; a
 * push on leg 1 alone breaks the leg symmetry, so both legs must be brought back. */
static void test_push_recovery(void **state)
{
    (void)state;
    fixture f;
    setup_free(&f);
    double T = 2.0 * M_PI / f.ref.w;
    dyn_track_scenario sc = free_scenario(&f, 0.4, f.ref.w, 15.0);
    sc.push_t0 = 5.0 * T;
    sc.push_t1 = 5.0 * T + 0.05;
    sc.push_u[0] = 20.0;
    sc.sample_dt = T / 200.0;
    dyn_track_run run;
    simulate_ok(&f, &sc, &run);
    double t_rec, peak;
    dyn_track_recovery(&run, sc.push_t0, 0.02 * 0.4, &t_rec, &peak);
    /* Before the push the loop is exact: the error there stays at the solver's level. */
    double peak_before = 0.0;
    for (int k = 0; k < run.n_samples && run.samples[k * DYN_TRACK_COLS] < sc.push_t0; k++)
        peak_before = fmax(peak_before, sqrt(run.sq_err[k]));
    printf("push: peak %.4f rad, back under 2 %% of alpha after %.3f cycles\n", peak, t_rec / T);
    /* The impulse 20 N m x 0.05 s = 1 N m s changes leg 1's velocity by 1 / j = 0.3 rad/s:
     * against kp = 400 N m/rad the angle moves by about a hundredth of a radian. */
    assert_true(peak > 0.003 && peak < 0.05);
    assert_true(isfinite(t_rec) && t_rec > 0.0 && t_rec < 5.0 * T);
    assert_true(peak_before < 1e-6);
    dyn_track_run_free(&run);
}

/* Mean over a cycle of the effort drive u . du/d omega on the linear plant at frequency
 * omega, from the closed loop's harmonic steady state (complex amplitudes, cos psi <-> 1,
 * -sin psi <-> i): the plant (K' + G' - omega^2 J + i omega mu' J) Q = U under
 * U = U_ff + (kp + i omega kd) (Q_r - Q), with Q_r = alpha z and the reference's torque U_ff
 * = (K + G - w^2 J) Q_r + i w mu J Q_r; du/d omega = (-2 omega J + i mu J) Q_r. */
static double harmonic_drive(const fixture *f, const dyn_model *plant, double omega)
{
    const dyn_model *m = &f->m;
    double complex A[2][2], b[2], Qr[2] = {0.4, -0.4}, C = f->tr.kp + I * omega * f->tr.kd;
    double w = f->ref.w;
    double complex Uff[2], G[2];
    for (int i = 0; i < 2; i++) {
        Uff[i] = G[i] = 0.0;
        for (int k = 0; k < 2; k++) {
            double kg = m->K[i][k] + m->G[i][k], kgp = plant->K[i][k] + plant->G[i][k];
            Uff[i] += (kg - w * w * m->J[i][k] + I * w * m->mu * m->J[i][k]) * Qr[k];
            G[i] += (-2.0 * omega * m->J[i][k] + I * m->mu * m->J[i][k]) * Qr[k];
            A[i][k] = kgp - omega * omega * plant->J[i][k] +
                      I * omega * plant->mu * plant->J[i][k] + (i == k ? C : 0.0);
        }
        b[i] = Uff[i] + C * Qr[i];
    }
    double complex det = A[0][0] * A[1][1] - A[0][1] * A[1][0];
    double complex Q[2] = {(b[0] * A[1][1] - A[0][1] * b[1]) / det,
                           (A[0][0] * b[1] - A[1][0] * b[0]) / det};
    double d = 0.0;
    for (int i = 0; i < 2; i++)
        d += 0.5 * creal((Uff[i] + C * (Qr[i] - Q[i])) * conj(G[i]));
    return d;
}

/* On a plant with a 10 % stiffer hip spring and twice the damping, with the frequency
 * adapted by the effort drive alone and no phase coupling (the loop is then linear and
 * harmonic): omega_c settles where the drive's cycle mean vanishes in the closed form. */
static void test_effort_adaptation_settles_where_the_drive_vanishes(void **state)
{
    (void)state;
    fixture f;
    setup_free(&f);
    dyn_model plant;
    dyn_model_stiffen(&f.m, 0.0, 10.0, &plant);
    plant.mu = 2.0 * f.m.mu;
    f.tr.k_phase = 0.0;
    f.tr.k_freq = 0.0;
    /* The root of the closed form's drive near w, by bisection. */
    double lo = 0.9 * f.ref.w, hi = 1.1 * f.ref.w, d_lo = harmonic_drive(&f, &plant, lo);
    assert_true(d_lo * harmonic_drive(&f, &plant, hi) < 0.0);
    for (int it = 0; it < 200 && hi - lo > 1e-13 * f.ref.w; it++) {
        double mid = 0.5 * (lo + hi), d = harmonic_drive(&f, &plant, mid);
        if ((d < 0.0) == (d_lo < 0.0)) {
            lo = mid;
            d_lo = d;
        } else {
            hi = mid;
        }
    }
    double omega_star = 0.5 * (lo + hi);
    dyn_track_scenario sc = free_scenario(&f, 0.4, f.ref.w, 60.0);
    sc.plant = &plant;
    dyn_track_run run;
    simulate_ok(&f, &sc, &run);
    double P, e, u;
    dyn_track_tail(&run, 10, &P, &e, &u);
    double omega = 2.0 * M_PI / P;
    printf("stiffer plant: omega %.9f, closed form %.9f (w %.9f): %.1e relative\n", omega,
           omega_star, f.ref.w, fabs(omega - omega_star) / omega_star);
    /* The drive ripples at twice the gait frequency and so does omega_c: the mean frequency
     * is the harmonic one to second order in that ripple. */
    assert_true(fabs(omega_star - f.ref.w) / f.ref.w > 1e-2);
    assert_true(fabs(omega - omega_star) / omega_star < 2e-6);
    dyn_track_run_free(&run);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_stays_on_exact_gait),
        cmocka_unit_test(test_finds_the_frequency),
        cmocka_unit_test(test_push_recovery),
        cmocka_unit_test(test_effort_adaptation_settles_where_the_drive_vanishes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
