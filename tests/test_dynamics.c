/* Model, contact and natural frequencies against analytic cases and finite differences. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>

#include <cmocka.h>

#include "dyn_contact.h"
#include "dyn_freq.h"
#include "dyn_model.h"

static dyn_model nominal(void)
{
    dyn_physical p = dyn_physical_nominal();
    dyn_model m;
    char err[128];
    assert_int_equal(dyn_model_from_physical(&p, &m, err, sizeof err), 0);
    return m;
}

static void assert_rel(double got, double want, double rel)
{
    double e = fabs(got - want) / fmax(fabs(want), 1e-300);
    if (!(e <= rel))
        fail_msg("got %.15g want %.15g (relative error %.3g > %.3g)", got, want, e, rel);
}

/* omega_lin of both modes against the closed forms (J = j I, equal legs). */
static void test_omega_lin_closed_form(void **state)
{
    (void)state;
    dyn_model m = nominal();
    dyn_modes md;
    char err[128];
    assert_int_equal(dyn_modes_solve(&m, 0.0, &md, err, sizeof err), 0);
    double j = 10.0 / 3.0, g = 10.0 * 9.81 / 2.0, ks = 100.0, kc = 100.0;
    assert_rel(md.omega[md.gait], sqrt((ks + 2.0 * kc + g) / j), 1e-13);
    assert_rel(md.omega[1 - md.gait], sqrt((ks + g) / j), 1e-13);
    assert_true(md.z[md.gait][0] * md.z[md.gait][1] < 0.0);
    assert_rel(md.z[md.gait][1], -1.0, 1e-12);
    assert_rel(md.z[1 - md.gait][1], 1.0, 1e-12);
}

/* A coupled J: roots of det(A - w^2 B) = 0, a quadratic in w^2. */
static void test_omega_general_matrices(void **state)
{
    (void)state;
    double J[2][2] = {{2.0, 0.3}, {0.3, 1.5}}, K[2][2] = {{150.0, -60.0}, {-60.0, 120.0}};
    double G[2][2] = {{20.0, 0.0}, {0.0, 25.0}};
    dyn_model m;
    dyn_modes md;
    char err[128];
    assert_int_equal(dyn_model_from_matrices(J, K, G, 0.1, 1.0, &m, err, sizeof err), 0);
    double Nq = 7.5;
    assert_int_equal(dyn_modes_solve(&m, Nq, &md, err, sizeof err), 0);
    double a11 = K[0][0] + G[0][0] - Nq, a22 = K[1][1] + G[1][1] - Nq, a12 = K[0][1];
    double qa = J[0][0] * J[1][1] - J[0][1] * J[0][1];
    double qb = -(a11 * J[1][1] + a22 * J[0][0] - 2.0 * a12 * J[0][1]);
    double qc = a11 * a22 - a12 * a12;
    double disc = sqrt(qb * qb - 4.0 * qa * qc);
    assert_rel(md.omega[0], sqrt((-qb - disc) / (2.0 * qa)), 1e-12);
    assert_rel(md.omega[1], sqrt((-qb + disc) / (2.0 * qa)), 1e-12);
    /* Mode shapes satisfy the eigen-equation. */
    for (int k = 0; k < 2; k++) {
        double w2 = md.omega[k] * md.omega[k], *z = md.z[k];
        double r0 = (a11 - w2 * J[0][0]) * z[0] + (a12 - w2 * J[0][1]) * z[1];
        assert_true(fabs(r0) < 1e-10 * a11);
    }
}

static double bessel_j1(double x)
{
    return j1(x);
}

/* Stiff-spring limit of walking: a flat force F on |x| < alpha gives l F J1(alpha)/alpha. */
static void test_ndf_stiff_limit(void **state)
{
    (void)state;
    char err[128];
    dyn_contact c;
    double alpha = 0.4, F = 100.0;
    assert_int_equal(dyn_contact_walking(alpha, F, INFINITY, 1.0, &c, err, sizeof err), 0);
    double want = 1.0 * F * bessel_j1(alpha) / alpha;
    assert_rel(dyn_describing_function(&c), want, 1e-10);
    /* Other amplitude and leg length. */
    assert_int_equal(dyn_contact_walking(1.1, 40.0, INFINITY, 0.8, &c, err, sizeof err), 0);
    assert_rel(dyn_describing_function(&c), 0.8 * 40.0 * bessel_j1(1.1) / 1.1, 1e-10);
    /* Finite springs approach the limit as gamma grows. */
    double prev = INFINITY;
    for (int k = 0; k <= 3; k++) {
        double gamma = 1e4 * pow(100.0, k);
        assert_int_equal(dyn_contact_walking(alpha, F, gamma, 1.0, &c, err, sizeof err), 0);
        double e = fabs(dyn_describing_function(&c) - want);
        assert_true(e < prev);
        prev = e;
    }
    assert_true(prev < 1e-3 * want);
}

static void test_ndf_free_is_zero(void **state)
{
    (void)state;
    char err[128];
    dyn_contact c;
    assert_int_equal(dyn_contact_free(0.4, 1.0, &c, err, sizeof err), 0);
    assert_true(dyn_describing_function(&c) == 0.0);
    assert_true(dyn_contact_area(&c) == 0.0);
}

/* Piecewise Gauss-Legendre against a brute-force midpoint rule over th. */
static double ndf_midpoint(const dyn_contact *c, long n)
{
    double s = 0.0, h = 2.0 * M_PI / n;
    for (long k = 0; k < n; k++) {
        double th = (k + 0.5) * h;
        s += dyn_contact_torque(c, c->alpha * sin(th), cos(th)) * sin(th) * h;
    }
    return s / (M_PI * c->alpha);
}

static void test_ndf_against_brute_force(void **state)
{
    (void)state;
    char err[128];
    dyn_contact w, j;
    assert_int_equal(dyn_contact_walking(0.4, 125.0, 20000.0, 1.0, &w, err, sizeof err), 0);
    assert_int_equal(dyn_contact_jogging(0.4, 0.3, 80000.0, 1.0, &j, err, sizeof err), 0);
    assert_rel(dyn_describing_function(&w), ndf_midpoint(&w, 4000000), 1e-9);
    assert_rel(dyn_describing_function(&j), ndf_midpoint(&j, 4000000), 1e-9);
}

/* Walking area by exact piecewise integration against a fine midpoint rule, and the
 * equal-area jogging spring. */
static void test_equal_area(void **state)
{
    (void)state;
    char err[128];
    const double Fw[3] = {100.0, 125.0, 150.0};
    for (int i = 0; i < 3; i++) {
        dyn_contact w, j;
        assert_int_equal(dyn_contact_walking(0.4, Fw[i], 20000.0, 1.0, &w, err, sizeof err), 0);
        double I = dyn_contact_area(&w), s = 0.0;
        long n = 2000000;
        for (long k = 0; k < n; k++)
            s += dyn_contact_force(&w, -0.4 + (k + 0.5) * 0.8 / n) * 0.8 / n;
        assert_rel(I, s, 1e-9);
        assert_int_equal(dyn_contact_jogging_matched(0.4, 0.3, I, 1.0, &j, err, sizeof err), 0);
        assert_rel(dyn_contact_area(&j), I, 1e-10);
        /* The jogging force never saturates and peaks at gamma eps l. */
        assert_rel(dyn_contact_force(&j, 0.0), j.gamma * j.eps, 1e-12);
        assert_rel(1.0 - cos(0.3 * 0.4), j.eps, 1e-12);
    }
}

/* The exact force (2) written out here, min(gamma max(eps l - h(q), 0), F) with
 * h = l (1 - cos q), against the model's. */
static void test_force_is_law_2(void **state)
{
    (void)state;
    char err[128];
    dyn_contact cs[2];
    assert_int_equal(dyn_contact_walking(0.4, 100.0, 20000.0, 1.0, &cs[0], err, sizeof err), 0);
    assert_int_equal(dyn_contact_jogging(0.4, 0.3, 70000.0, 1.0, &cs[1], err, sizeof err), 0);
    double worst = 0.0;
    for (int ci = 0; ci < 2; ci++) {
        const dyn_contact *c = &cs[ci];
        double l = c->leg_length;
        for (int k = -400; k <= 400; k++) {
            double q = 0.4 * k / 400.0;
            double want = fmin(c->gamma * fmax(c->eps * l - l * (1.0 - cos(q)), 0.0), c->F_max);
            worst = fmax(worst, fabs(dyn_contact_force(c, q) - want) / dyn_contact_peak_force(c));
        }
    }
    printf("phi(q) against (2) written out: largest error %.2e of the peak force\n", worst);
    assert_true(worst < 1e-9);
}

/* On every branch of (2), held past its ends as the simulator holds it, the slopes of phi
 * and of the torque l sin(q) phi against central differences of the values. */
static void test_force_slope_matches_differences(void **state)
{
    (void)state;
    char err[128];
    dyn_contact cs[2];
    assert_int_equal(dyn_contact_walking(0.4, 100.0, 20000.0, 1.0, &cs[0], err, sizeof err), 0);
    assert_int_equal(dyn_contact_jogging(0.4, 0.3, 70000.0, 1.0, &cs[1], err, sizeof err), 0);
    const dyn_region rs[3] = {DYN_REGION_FLIGHT, DYN_REGION_SPRING, DYN_REGION_SATURATED};
    double worst = 0.0, h = 1e-6;
    for (int ci = 0; ci < 2; ci++) {
        for (int r = 0; r < 3; r++) {
            for (int k = -20; k <= 20; k++) {
                double q = 0.45 * k / 20.0, dphi, dtau;
                dyn_contact_force_on(&cs[ci], rs[r], q, &dphi);
                dyn_contact_torque_on(&cs[ci], rs[r], q, &dtau);
                double fd_phi = (dyn_contact_force_on(&cs[ci], rs[r], q + h, NULL) -
                                 dyn_contact_force_on(&cs[ci], rs[r], q - h, NULL)) /
                                (2.0 * h);
                double fd_tau = (dyn_contact_torque_on(&cs[ci], rs[r], q + h, NULL) -
                                 dyn_contact_torque_on(&cs[ci], rs[r], q - h, NULL)) /
                                (2.0 * h);
                double scale = dyn_contact_peak_force(&cs[ci]);
                worst = fmax(worst, fmax(fabs(dphi - fd_phi), fabs(dtau - fd_tau)) / scale);
            }
        }
    }
    printf("slopes of phi and tau on each branch against central differences: %.2e of the "
           "peak force\n",
           worst);
    assert_true(worst < 1e-6);
}

/* The smoothed switch's two derivatives against central differences of its values, across
 * the width. */
static void test_switch_smooth_derivatives(void **state)
{
    (void)state;
    double sigma = 0.05, h = 1e-6, worst = 0.0;
    for (int k = -30; k <= 30; k++) {
        double v = 0.01 * k, c, dc, ddc, cp, cm, dp, dm, x;
        dyn_contact_switch_smooth(v, sigma, &c, &dc, &ddc);
        dyn_contact_switch_smooth(v + h, sigma, &cp, &dp, &x);
        dyn_contact_switch_smooth(v - h, sigma, &cm, &dm, &x);
        worst = fmax(worst, fabs(dc - (cp - cm) / (2.0 * h)) * sigma);
        worst = fmax(worst, fabs(ddc - (dp - dm) / (2.0 * h)) * sigma * sigma);
    }
    printf("smoothed switch derivatives against central differences: %.2e\n", worst);
    assert_true(worst < 1e-7);
}

/* S applied twice is the identity, on the state and on a pair. */
static void test_mirror_twice_is_identity(void **state)
{
    (void)state;
    const double x[4] = {0.31, -0.17, 2.5, -1.25}, u[2] = {7.0, -3.5};
    double y[4], z[4], v[2], w[2];
    dyn_mirror(x, y);
    dyn_mirror(y, z);
    dyn_mirror_pair(u, v);
    dyn_mirror_pair(v, w);
    for (int i = 0; i < 4; i++)
        assert_true(z[i] == x[i]);
    assert_true(w[0] == u[0] && w[1] == u[1]);
    assert_true(y[0] == x[1] && y[2] == x[3]); /* and it is not the identity */
}

/* The model with equal legs commutes with S: f(S x) = S f(x), the contact torque and the
 * actuation mirrored with the state (the gait's second step is the mirror of its first). */
static void test_field_commutes_with_mirror(void **state)
{
    (void)state;
    dyn_model m = nominal();
    char err[128];
    dyn_contact c;
    assert_int_equal(dyn_contact_walking(0.4, 100.0, 20000.0, 1.0, &c, err, sizeof err), 0);
    const double xs[3][4] = {
        {0.3, -0.2, -1.1, 0.7}, {-0.05, 0.39, 0.4, -2.0}, {0.1, 0.1, -0.3, -0.3}};
    const double u[2] = {12.0, -4.0};
    double worst = 0.0;
    for (int k = 0; k < 3; k++) {
        double sx[4], su[2], tau[2], stau[2], f[4], sf[4], fs[4];
        dyn_mirror(xs[k], sx);
        dyn_mirror_pair(u, su);
        for (int i = 0; i < 2; i++) {
            tau[i] = dyn_contact_torque(&c, xs[k][i], xs[k][2 + i]);
            stau[i] = dyn_contact_torque(&c, sx[i], sx[2 + i]);
        }
        dyn_model_field(&m, xs[k], tau, u, f);
        dyn_mirror(f, sf);
        dyn_model_field(&m, sx, stau, su, fs);
        for (int i = 0; i < 4; i++)
            worst = fmax(worst, fabs(fs[i] - sf[i]) / (1.0 + fabs(sf[i])));
    }
    printf("f(S x) against S f(x): largest relative difference %.2e\n", worst);
    assert_true(worst < 1e-14);
}

/* Smoothed torque converges to (2) away from the kinks as the widths shrink. */
static void test_smooth_converges(void **state)
{
    (void)state;
    char err[128];
    dyn_contact cs[2];
    assert_int_equal(dyn_contact_walking(0.4, 100.0, 20000.0, 1.0, &cs[0], err, sizeof err), 0);
    assert_int_equal(dyn_contact_jogging(0.4, 0.3, 70000.0, 1.0, &cs[1], err, sizeof err), 0);
    const double qs[] = {-0.35, -0.2, -0.05, 0.03, 0.1, 0.25, 0.395};
    const double vs[] = {-2.0, -0.3, 0.4, 3.0};
    for (int ci = 0; ci < 2; ci++) {
        double prev = INFINITY;
        for (int k = 0; k <= 3; k++) {
            double w = pow(0.01, k);
            dyn_smoothing s = {.sigma_v = 0.1 * w, .sigma_f = 10.0 * w};
            double worst = 0.0;
            for (size_t a = 0; a < sizeof qs / sizeof qs[0]; a++) {
                for (size_t b = 0; b < sizeof vs / sizeof vs[0]; b++) {
                    dyn_tau_d d;
                    dyn_contact_smooth(&cs[ci], &s, qs[a], vs[b], &d);
                    worst = fmax(worst, fabs(d.tau - dyn_contact_torque(&cs[ci], qs[a], vs[b])));
                }
            }
            assert_true(worst <= prev);
            prev = worst;
        }
        assert_true(prev < 1e-4);
    }
}

/* Analytic first and second derivatives against central differences. */
static void test_smooth_derivatives(void **state)
{
    (void)state;
    char err[128];
    dyn_contact cs[2];
    assert_int_equal(dyn_contact_walking(0.4, 100.0, 20000.0, 1.0, &cs[0], err, sizeof err), 0);
    assert_int_equal(dyn_contact_jogging(0.4, 0.3, 70000.0, 1.0, &cs[1], err, sizeof err), 0);
    dyn_smoothing s = {.sigma_v = 0.05, .sigma_f = 2.0};
    const double qs[] = {-0.39, -0.2, -0.118, -0.05, 0.02, 0.121, 0.3, 0.3985};
    const double vs[] = {-1.0, -0.04, 0.0, 0.03, 0.8};
    for (int ci = 0; ci < 2; ci++) {
        for (size_t a = 0; a < sizeof qs / sizeof qs[0]; a++) {
            for (size_t b = 0; b < sizeof vs / sizeof vs[0]; b++) {
                double q = qs[a], v = vs[b];
                dyn_tau_d d, t[4][2];
                dyn_contact_smooth(&cs[ci], &s, q, v, &d);
                /* Fourth-order central differences: steps -2h, -h, h, 2h. */
                const double hq = 1e-5, hv = 1e-5, st[4] = {-2.0, -1.0, 1.0, 2.0};
                for (int k = 0; k < 4; k++) {
                    dyn_contact_smooth(&cs[ci], &s, q + st[k] * hq, v, &t[k][0]);
                    dyn_contact_smooth(&cs[ci], &s, q, v + st[k] * hv, &t[k][1]);
                }
#define FD(field, dir, h)                                                                          \
    ((t[0][dir].field - 8.0 * t[1][dir].field + 8.0 * t[2][dir].field - t[3][dir].field) /         \
     (12.0 * (h)))
                struct {
                    double got, fd, scale, base; /* base: size of what is differenced */
                } chk[] = {
                    {d.tau_q, FD(tau, 0, hq), fabs(d.tau_q), fabs(d.tau)},
                    {d.tau_v, FD(tau, 1, hv), fabs(d.tau_v), fabs(d.tau)},
                    {d.tau_qq, FD(tau_q, 0, hq), fabs(d.tau_qq), fabs(d.tau_q)},
                    {d.tau_qv, FD(tau_q, 1, hv), fabs(d.tau_qv), fabs(d.tau_q)},
                    {d.tau_qv, FD(tau_v, 0, hq), fabs(d.tau_qv), fabs(d.tau_v)},
                    {d.tau_vv, FD(tau_v, 1, hv), fabs(d.tau_vv), fabs(d.tau_v)},
                };
#undef FD
                for (size_t k = 0; k < sizeof chk / sizeof chk[0]; k++) {
                    /* Relative 1e-6, plus the rounding error of the difference quotient. */
                    double tol = 1e-6 * fmax(chk[k].scale, 1e-2) + 1e-14 * chk[k].base / 1e-5;
                    if (!(fabs(chk[k].got - chk[k].fd) <= tol))
                        fail_msg("contact %d q %g v %g derivative %zu: analytic %.12g fd %.12g", ci,
                                 q, v, k, chk[k].got, chk[k].fd);
                }
            }
        }
    }
}

/* The smoothed torque at (q, v) of contact c with variable i of dyn_tau_dp moved by d. */
static void smooth_moved(const dyn_contact *c, const dyn_smoothing *s, double q, double v, int i,
                         double d, dyn_tau_dp *out)
{
    double F = c->F_max, g = c->gamma, de = c->delta;
    if (i == DYN_TP_Q)
        q += d;
    if (i == DYN_TP_V)
        v += d;
    if (i == DYN_TP_GAMMA)
        g += d;
    if (i == DYN_TP_F)
        F += d;
    if (i == DYN_TP_DELTA)
        de += d;
    dyn_contact moved;
    dyn_contact_reparam(c, F, g, de, &moved);
    dyn_contact_smooth_param(&moved, s, q, v, out);
}

/* The parameter derivatives of the smoothed torque (gamma, F_max, delta: co-design) against
 * fourth-order central differences, first and second, and its (q, v) part against
 * dyn_contact_smooth. */
static void test_smooth_parameter_derivatives(void **state)
{
    (void)state;
    char err[128];
    dyn_contact cs[2];
    assert_int_equal(dyn_contact_walking(0.4, 100.0, 20000.0, 1.0, &cs[0], err, sizeof err), 0);
    assert_int_equal(dyn_contact_jogging(0.4, 0.3, 70000.0, 1.0, &cs[1], err, sizeof err), 0);
    dyn_smoothing s = {.sigma_v = 0.05, .sigma_f = 2.0};
    const double qs[] = {-0.39, -0.118, -0.05, 0.02, 0.121, 0.3, 0.3985};
    const double vs[] = {-1.0, -0.04, 0.03};
    /* Steps per variable: q, v (rad, rad/s), gamma (N/m), F (N), delta. */
    const double hs[DYN_TP_N] = {1e-5, 1e-5, 1e-1, 1e-4, 1e-6};
    for (int ci = 0; ci < 2; ci++) {
        for (size_t a = 0; a < sizeof qs / sizeof qs[0]; a++) {
            for (size_t b = 0; b < sizeof vs / sizeof vs[0]; b++) {
                double q = qs[a], v = vs[b];
                dyn_tau_dp d;
                dyn_tau_d ref;
                dyn_contact_smooth_param(&cs[ci], &s, q, v, &d);
                dyn_contact_smooth(&cs[ci], &s, q, v, &ref);
                assert_true(fabs(d.tau - ref.tau) <= 1e-12 * fmax(fabs(ref.tau), 1.0));
                assert_true(fabs(d.g[DYN_TP_Q] - ref.tau_q) <= 1e-12 * fmax(fabs(ref.tau_q), 1.0));
                assert_true(fabs(d.H[DYN_TP_Q][DYN_TP_V] - ref.tau_qv) <=
                            1e-12 * fmax(fabs(ref.tau_qv), 1.0));
                for (int i = 0; i < DYN_TP_N; i++) {
                    if (ci == 0 && i == DYN_TP_DELTA)
                        continue; /* walking: delta = 1 is not a parameter */
                    dyn_tau_dp t[4];
                    const double st[4] = {-2.0, -1.0, 1.0, 2.0};
                    for (int k = 0; k < 4; k++)
                        smooth_moved(&cs[ci], &s, q, v, i, st[k] * hs[i], &t[k]);
                    double fd =
                        (t[0].tau - 8.0 * t[1].tau + 8.0 * t[2].tau - t[3].tau) / (12.0 * hs[i]);
                    double tol = 1e-6 * fmax(fabs(d.g[i]), 1e-3) + 1e-14 * fabs(d.tau) / hs[i];
                    if (!(fabs(d.g[i] - fd) <= tol))
                        fail_msg("contact %d q %g v %g d tau/d%d: analytic %.12g fd %.12g", ci, q,
                                 v, i, d.g[i], fd);
                    for (int k = 0; k < DYN_TP_N; k++) {
                        double fdk = (t[0].g[k] - 8.0 * t[1].g[k] + 8.0 * t[2].g[k] - t[3].g[k]) /
                                     (12.0 * hs[i]);
                        double tk =
                            1e-6 * fmax(fabs(d.H[i][k]), 1e-3) + 1e-14 * fabs(d.g[k]) / hs[i];
                        if (!(fabs(d.H[i][k] - fdk) <= tk))
                            fail_msg("contact %d q %g v %g d2 tau/d%d d%d: analytic %.12g fd %.12g",
                                     ci, q, v, i, k, d.H[i][k], fdk);
                    }
                }
            }
        }
    }
}

/* The field's derivatives in the stiffnesses against central differences of the stiffened
 * model (the field is linear in them: the difference is exact up to rounding). */
static void test_field_stiffness_derivatives(void **state)
{
    (void)state;
    dyn_model m = nominal();
    const double x[4] = {0.31, -0.22, 1.3, -0.7}, tau[2] = {3.0, -1.0}, u[2] = {2.0, 5.0};
    double f_ks[4], f_kc[4], fq_ks[2][2], fq_kc[2][2];
    dyn_model_field_stiffness(&m, x, f_ks, f_kc, fq_ks, fq_kc);
    for (int which = 0; which < 2; which++) {
        dyn_model mp, mm;
        double h = 0.5;
        dyn_model_stiffen(&m, which ? 0.0 : h, which ? h : 0.0, &mp);
        dyn_model_stiffen(&m, which ? 0.0 : -h, which ? -h : 0.0, &mm);
        double fp[4], fm[4], jp[4][4], jm[4][4];
        dyn_model_field(&mp, x, tau, u, fp);
        dyn_model_field(&mm, x, tau, u, fm);
        const double zero[2] = {0.0, 0.0};
        dyn_model_field_jac(&mp, zero, zero, jp, NULL);
        dyn_model_field_jac(&mm, zero, zero, jm, NULL);
        const double *fk = which ? f_kc : f_ks;
        for (int r = 0; r < 4; r++)
            assert_true(fabs(fk[r] - (fp[r] - fm[r]) / (2.0 * h)) < 1e-12);
        for (int i = 0; i < 2; i++)
            for (int k = 0; k < 2; k++) {
                double want = (jp[2 + i][k] - jm[2 + i][k]) / (2.0 * h);
                double got = which ? fq_kc[i][k] : fq_ks[i][k];
                assert_true(fabs(got - want) < 1e-12);
            }
    }
}

/* Gauss-Legendre integrates polynomials of degree 2n-1 exactly. */
static void test_gauss_legendre(void **state)
{
    (void)state;
    double x[12], w[12];
    assert_int_equal(dyn_gauss_legendre(12, x, w), 0);
    for (int p = 0; p <= 23; p++) {
        double s = 0.0;
        for (int k = 0; k < 12; k++)
            s += w[k] * pow(x[k], p);
        double want = p % 2 ? 0.0 : 2.0 / (p + 1);
        assert_true(fabs(s - want) < 1e-14);
    }
}

/* omega_ql of the nominal library shows the paper's finding. */
static void test_walking_shift_exceeds_jogging(void **state)
{
    (void)state;
    dyn_model m = nominal();
    char err[128];
    dyn_contact w, j;
    dyn_modes lin, qw, qj;
    assert_int_equal(dyn_contact_walking(0.4, 100.0, 20000.0, 1.0, &w, err, sizeof err), 0);
    assert_int_equal(
        dyn_contact_jogging_matched(0.4, 0.3, dyn_contact_area(&w), 1.0, &j, err, sizeof err), 0);
    assert_int_equal(dyn_modes_solve(&m, 0.0, &lin, err, sizeof err), 0);
    assert_int_equal(dyn_modes_solve(&m, dyn_describing_function(&w), &qw, err, sizeof err), 0);
    assert_int_equal(dyn_modes_solve(&m, dyn_describing_function(&j), &qj, err, sizeof err), 0);
    double wl = lin.omega[lin.gait];
    double sw = fabs(qw.omega[qw.gait] - wl), sj = fabs(qj.omega[qj.gait] - wl);
    assert_true(sw >= 10.0 * sj);
    /* With J = j I the quasi-linear gait frequency is sqrt((k_gait - N) / j). */
    assert_rel(qw.omega[qw.gait], sqrt((349.05 - dyn_describing_function(&w)) / (10.0 / 3.0)),
               1e-12);
}

static void test_bad_parameters(void **state)
{
    (void)state;
    char err[128];
    dyn_contact c;
    assert_int_equal(dyn_contact_walking(1.7, 100.0, 2e4, 1.0, &c, err, sizeof err), -1);
    assert_int_equal(dyn_contact_jogging(0.4, 1.2, 2e4, 1.0, &c, err, sizeof err), -1);
    assert_int_equal(dyn_contact_jogging(0.4, 0.0, 2e4, 1.0, &c, err, sizeof err), -1);
    dyn_physical p = dyn_physical_nominal();
    p.leg_mass = -1.0;
    dyn_model m;
    assert_int_equal(dyn_model_from_physical(&p, &m, err, sizeof err), -1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_omega_lin_closed_form),
        cmocka_unit_test(test_omega_general_matrices),
        cmocka_unit_test(test_ndf_stiff_limit),
        cmocka_unit_test(test_ndf_free_is_zero),
        cmocka_unit_test(test_ndf_against_brute_force),
        cmocka_unit_test(test_equal_area),
        cmocka_unit_test(test_force_is_law_2),
        cmocka_unit_test(test_force_slope_matches_differences),
        cmocka_unit_test(test_switch_smooth_derivatives),
        cmocka_unit_test(test_mirror_twice_is_identity),
        cmocka_unit_test(test_field_commutes_with_mirror),
        cmocka_unit_test(test_smooth_converges),
        cmocka_unit_test(test_smooth_derivatives),
        cmocka_unit_test(test_smooth_parameter_derivatives),
        cmocka_unit_test(test_field_stiffness_derivatives),
        cmocka_unit_test(test_gauss_legendre),
        cmocka_unit_test(test_walking_shift_exceeds_jogging),
        cmocka_unit_test(test_bad_parameters),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
