/* Separated Hermite-Simpson collocation (Kelly 2017): per interval a midpoint block and a
 * Simpson block, Simpson quadrature, a cubic state and a quadratic control. */
#include <math.h>

#include "ocp_method_impl.h"

static int hs_points(int N)
{
    return 2 * N + 1;
}

static int hs_blocks(int N)
{
    return 2 * N;
}

static void add_slot(ocp_block *b, int p, double a, double bf)
{
    b->s[b->n++] = (ocp_slot){.point = p, .a = a, .b = bf};
}

static void hs_build(int N, ocp_block *blocks, double *w)
{
    for (int k = 0; k < N; k++) {
        int p0 = 2 * k, pm = p0 + 1, p1 = p0 + 2;
        ocp_block *mid = &blocks[2 * k], *simp = &blocks[2 * k + 1];
        add_slot(mid, pm, 1.0, 0.0);
        add_slot(mid, p0, -0.5, -1.0 / 8.0);
        add_slot(mid, p1, -0.5, 1.0 / 8.0);
        add_slot(simp, p0, -1.0, -1.0 / 6.0);
        add_slot(simp, pm, 0.0, -4.0 / 6.0);
        add_slot(simp, p1, 1.0, -1.0 / 6.0);
        w[p0] += 1.0 / (6.0 * N);
        w[pm] += 4.0 / (6.0 * N);
        w[p1] += 1.0 / (6.0 * N);
    }
}

/* The state is cubic, its derivative the quadratic through f_k, f_m, f_k+1; the control is
 * the quadratic through u_k, u_m, u_k+1. */
static double hs_state(double x0, double f0, double fm, double f1, double h, double s)
{
    return x0 + h * (f0 * s + 0.5 * (-3.0 * f0 + 4.0 * fm - f1) * s * s +
                     (2.0 * f0 - 4.0 * fm + 2.0 * f1) * s * s * s / 3.0);
}

static double hs_control(double u0, double um, double u1, double s)
{
    return u0 * (2.0 * s - 1.0) * (s - 1.0) + um * 4.0 * s * (1.0 - s) + u1 * s * (2.0 * s - 1.0);
}

static void hs_interpolate(const double *x, int xs_, const double *f, const double *u, int us_,
                           int k, double h, double s, double xs[4], double us[2])
{
    int p0 = 2 * k, pm = p0 + 1, p1 = p0 + 2;
    for (int r = 0; r < 4; r++)
        xs[r] = hs_state(x[xs_ * p0 + r], f[4 * p0 + r], f[4 * pm + r], f[4 * p1 + r], h, s);
    for (int i = 0; i < 2; i++)
        us[i] = hs_control(u[us_ * p0 + i], u[us_ * pm + i], u[us_ * p1 + i], s);
}

/* Multipliers are samples of smooth functions of time at the interval centres: linear
 * interpolation between the coarse centres (extrapolation at the ends). The Simpson
 * multipliers (the costate) are mesh-independent, the midpoint ones scale with h. */
static void hs_refine_multipliers(int Nc, const double *lc, int Nf, double *lf)
{
    for (int k = 0; k < Nf; k++) {
        double c = (k + 0.5) * Nc / Nf - 0.5; /* fine centre in coarse-centre units */
        int k0 = (int)floor(c);
        if (k0 < 0)
            k0 = 0;
        if (k0 > Nc - 2)
            k0 = Nc - 2;
        double wb = c - k0;
        for (int r = 0; r < 4; r++) {
            for (int b = 0; b < 2; b++) {
                double a0 = lc[4 * (2 * k0 + b) + r], a1 = lc[4 * (2 * k0 + 2 + b) + r];
                double v = a0 + wb * (a1 - a0);
                lf[4 * (2 * k + b) + r] = b == 0 ? v * Nc / Nf : v;
            }
        }
    }
}

const ocp_method_type ocp_hermite_simpson = {.name = "hermite-simpson",
                                             .points = hs_points,
                                             .blocks = hs_blocks,
                                             .build = hs_build,
                                             .interpolate = hs_interpolate,
                                             .refine_multipliers = hs_refine_multipliers};
