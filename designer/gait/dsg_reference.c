#include "dsg_reference.h"

#include "gaitctl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Second derivatives m[0..n] (in units of the knot spacing) of the cubic spline through
 * y[0..n] at unit spacing: clamped to the slopes s0, s1 (per unit spacing) when clamped,
 * not-a-knot otherwise (n >= 4). Thomas algorithm on the interior equations
 * m[j-1] + 4 m[j] + m[j+1] = 6 (y[j+1] - 2 y[j] + y[j-1]); c and d are scratch of n + 1. */
static void spline_moments(int n, const double *y, int clamped, double s0, double s1, double *m,
                           double *c, double *d)
{
    /* Rows lo..hi are solved; the rows outside are the end conditions. */
    int lo, hi;
    double a_lo, a_hi; /* the first and last rows' diagonal */
    if (clamped) {
        /* 2 m0 + m1 = 6 (y1 - y0 - s0), m[n-1] + 2 m[n] = 6 (s1 - y[n] + y[n-1]). */
        lo = 0;
        hi = n;
        a_lo = a_hi = 2.0;
        d[0] = 6.0 * (y[1] - y[0] - s0);
        d[n] = 6.0 * (s1 - y[n] + y[n - 1]);
    } else {
        /* Third derivative continuous at knots 1 and n-1: m0 = 2 m1 - m2 turns row 1 into
         * 6 m1 = r1 (and likewise at the other end), so m1 and m[n-1] are known. */
        m[1] = y[2] - 2.0 * y[1] + y[0];
        m[n - 1] = y[n] - 2.0 * y[n - 1] + y[n - 2];
        lo = 2;
        hi = n - 2;
        a_lo = a_hi = 4.0;
    }
    for (int j = lo; j <= hi; j++) {
        if (j > 0 && j < n)
            d[j] = 6.0 * (y[j + 1] - 2.0 * y[j] + y[j - 1]);
        if (!clamped && j == lo)
            d[j] -= m[lo - 1];
        if (!clamped && j == hi)
            d[j] -= m[hi + 1];
    }
    /* Forward sweep: sub- and super-diagonal 1, diagonal 4 (a_lo, a_hi at the ends). */
    double diag = a_lo;
    c[lo] = (lo < hi ? 1.0 : 0.0) / diag;
    d[lo] /= diag;
    for (int j = lo + 1; j <= hi; j++) {
        diag = (j == hi ? a_hi : 4.0) - c[j - 1];
        c[j] = 1.0 / diag;
        d[j] = (d[j] - d[j - 1]) / diag;
    }
    m[hi] = d[hi];
    for (int j = hi - 1; j >= lo; j--)
        m[j] = d[j] - c[j] * m[j + 1];
    if (!clamped) {
        m[0] = 2.0 * m[1] - m[2];
        m[n] = 2.0 * m[n - 1] - m[n - 2];
    }
}

int dsg_reference_init(dsg_reference *ref, const ocp_result *res, char *err, size_t errlen)
{
    memset(ref, 0, sizeof *ref);
    ref->gait = res;
    int n = 2 * res->intervals;
    double half = 0.5 * res->T_opt, dt = half / n;
    ref->coef = malloc((size_t)n * sizeof *ref->coef);
    double *y = malloc((size_t)(n + 1) * DSG_REF_CHANNELS * sizeof *y);
    double *work = malloc((size_t)(n + 1) * 3 * sizeof *work);
    if (!ref->coef || !y || !work || n < 4) {
        free(y);
        free(work);
        dsg_reference_free(ref);
        snprintf(err, errlen, "cannot build the reference of %d intervals", res->intervals);
        return -1;
    }
    /* The collocation solution at the nodes and midpoints of the step, channel by channel. */
    for (int j = 0; j <= n; j++) {
        double x[4], u[2];
        ocp_sample(res, fmin(j * dt, half), x, u);
        for (int r = 0; r < 4; r++)
            y[r * (n + 1) + j] = x[r];
        for (int i = 0; i < 2; i++)
            y[(4 + i) * (n + 1) + j] = u[i];
    }
    double *m = work, *c = work + n + 1, *d = work + 2 * (n + 1);
    for (int r = 0; r < DSG_REF_CHANNELS; r++) {
        const double *yr = y + r * (n + 1);
        int clamped = r < 4;
        double s0 = clamped ? res->f[0][r] * dt : 0.0;
        double s1 = clamped ? res->f[res->n_points - 1][r] * dt : 0.0;
        spline_moments(n, yr, clamped, s0, s1, m, c, d);
        for (int k = 0; k < n; k++) {
            double *cf = ref->coef[k][r];
            cf[0] = yr[k];
            cf[1] = yr[k + 1] - yr[k] - (2.0 * m[k] + m[k + 1]) / 6.0;
            cf[2] = 0.5 * m[k];
            cf[3] = (m[k + 1] - m[k]) / 6.0;
        }
    }
    free(y);
    free(work);
    ref->n = n;
    return 0;
}

void dsg_reference_free(dsg_reference *ref)
{
    free(ref->coef);
    memset(ref, 0, sizeof *ref);
}

_Static_assert(DSG_REF_CHANNELS == GAITCTL_CHANNELS, "the runtime reads the reference's splines");

/* Half cycle k at phase psi: the runtime's interpolant (one formula for the tool and the
 * robot), the step's spline continued beyond its ends, legs swapped on odd half cycles. */
static void eval_half(const dsg_reference *ref, double psi, long k, double x[4], double u[2],
                      double acc[2])
{
    gaitctl_spline_eval(ref->n, (const double(*)[GAITCTL_CHANNELS][4])ref->coef,
                        ref->gait->omega_opt, psi, k, x, u, acc);
}

void dsg_reference_at(void *ctx, double psi, double x[4], double u[2], double a[2])
{
    eval_half(ctx, psi, (long)floor(psi * (1.0 / M_PI)), x, u, a);
}

void dsg_reference_half_at(void *ctx, double psi, long k, double x[4], double u[2], double a[2])
{
    eval_half(ctx, psi, k, x, u, a);
}

void dsg_reference_collocation_at(void *ctx, double psi, double x[4], double u[2], double a[2])
{
    const dsg_reference *ref = ctx;
    const ocp_result *res = ref->gait;
    double c = psi / (2.0 * M_PI), s = c - floor(c); /* = fmod(c, 1) wrapped, at less cost */
    ocp_sample(res, s * res->T_opt, x, u);
    if (!a)
        return;
    /* The interpolant's velocity slope, by central differences (a comparison only). */
    double h = 1e-7 * res->T_opt, xp[4], xm[4], up[2], um[2];
    double tp = s * res->T_opt + h, tm = s * res->T_opt - h;
    ocp_sample(res, tp >= res->T_opt ? tp - res->T_opt : tp, xp, up);
    ocp_sample(res, tm < 0.0 ? tm + res->T_opt : tm, xm, um);
    for (int i = 0; i < 2; i++)
        a[i] = (xp[2 + i] - xm[2 + i]) / (2.0 * h);
}
