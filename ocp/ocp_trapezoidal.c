/* Trapezoidal collocation: one block per interval, trapezoidal quadrature, a quadratic state
 * (its derivative linear between the knots) and a linear control. */
#include <stddef.h>

#include "ocp_method_impl.h"

static int trap_points(int N)
{
    return N + 1;
}

static int trap_blocks(int N)
{
    return N;
}

static void trap_build(int N, ocp_block *blocks, double *w)
{
    for (int k = 0; k < N; k++) {
        ocp_block *b = &blocks[k];
        b->s[b->n++] = (ocp_slot){.point = k, .a = -1.0, .b = -0.5};
        b->s[b->n++] = (ocp_slot){.point = k + 1, .a = 1.0, .b = -0.5};
        w[k] += 1.0 / (2.0 * N);
        w[k + 1] += 1.0 / (2.0 * N);
    }
}

static void trap_interpolate(const double *x, int xs_, const double *f, const double *u, int us_,
                             int k, double h, double s, double xs[4], double us[2])
{
    for (int r = 0; r < 4; r++) {
        double f0 = f[4 * k + r], f1 = f[4 * (k + 1) + r];
        xs[r] = x[xs_ * k + r] + h * (f0 * s + 0.5 * (f1 - f0) * s * s);
    }
    for (int i = 0; i < 2; i++)
        us[i] = u[us_ * k + i] * (1.0 - s) + u[us_ * (k + 1) + i] * s;
}

const ocp_method_type ocp_trapezoidal = {.name = "trapezoidal",
                                         .points = trap_points,
                                         .blocks = trap_blocks,
                                         .build = trap_build,
                                         .interpolate = trap_interpolate,
                                         .refine_multipliers = NULL};
