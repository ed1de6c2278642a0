#include "dyn_freq.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "dyn_lapack.h"

int dyn_modes_solve(const dyn_model *m, double N, dyn_modes *out, char *err, size_t errlen)
{
    /* Column-major A = K + G - N I, B = J. */
    double a[4], b[4], w[2], work[16];
    for (int i = 0; i < 2; i++) {
        for (int k = 0; k < 2; k++) {
            a[i + 2 * k] = m->K[i][k] + m->G[i][k] - (i == k ? N : 0.0);
            b[i + 2 * k] = m->J[i][k];
        }
    }
    int itype = 1, n = 2, lwork = 16, info = 0;
    dsygv_(&itype, "V", "U", &n, a, &n, b, &n, w, work, &lwork, &info);
    if (info != 0) {
        snprintf(err, errlen, "LAPACK dsygv failed (info %d)", info);
        return -1;
    }
    for (int k = 0; k < 2; k++) {
        out->omega[k] = w[k] > 0.0 ? sqrt(w[k]) : NAN;
        double z0 = a[0 + 2 * k], z1 = a[1 + 2 * k];
        double s = fmax(fabs(z0), fabs(z1));
        if (z0 < 0.0)
            s = -s;
        out->z[k][0] = z0 / s;
        out->z[k][1] = z1 / s;
    }
    /* With a double eigenvalue any basis is valid: take the symmetric pair. */
    if (fabs(w[1] - w[0]) <= 1e-12 * fabs(w[1])) {
        out->z[0][0] = 1.0;
        out->z[0][1] = 1.0;
        out->z[1][0] = 1.0;
        out->z[1][1] = -1.0;
    }
    out->gait = out->z[0][0] * out->z[0][1] < 0.0 ? 0 : 1;
    if (!(out->z[out->gait][0] * out->z[out->gait][1] < 0.0)) {
        snprintf(err, errlen, "the model has no anti-phase (gait) mode");
        return -1;
    }
    return 0;
}

int dyn_gauss_legendre(int n, double *x, double *w)
{
    if (n < 1 || n > 64)
        return -1;
    /* Jacobi matrix of the Legendre recurrence: off-diagonal k / sqrt(4 k^2 - 1). */
    double d[64], e[64], z[64 * 64], work[2 * 64];
    for (int k = 0; k < n; k++) {
        d[k] = 0.0;
        double kk = k + 1.0;
        e[k] = kk / sqrt(4.0 * kk * kk - 1.0);
    }
    int info = 0, ldz = n;
    dstev_("V", &n, d, e, z, &ldz, work, &info);
    if (info != 0)
        return -1;
    for (int k = 0; k < n; k++) {
        x[k] = d[k];
        w[k] = 2.0 * z[k * n] * z[k * n];
    }
    return 0;
}

enum { DF_NODES = 24, DF_SUBDIV = 4 };

static double df_integrand(const dyn_contact *c, double th)
{
    /* tau(alpha sin th, cos th) sin th; only the sign of the velocity matters. */
    return dyn_contact_torque(c, c->alpha * sin(th), cos(th)) * sin(th);
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

double dyn_describing_function(const dyn_contact *c)
{
    if (c->type == DYN_GAIT_FREE)
        return 0.0;
    double gx[DF_NODES], gw[DF_NODES];
    if (dyn_gauss_legendre(DF_NODES, gx, gw))
        return NAN;
    /* Contact acts while cos th < 0: th in (pi/2, 3 pi/2), where q = alpha sin th runs from
     * alpha to -alpha and th = pi - asin(q / alpha). Kinks: contact and saturation edges. */
    double brk[6];
    int nb = 0;
    brk[nb++] = 0.5 * M_PI;
    brk[nb++] = 1.5 * M_PI;
    double edges[2] = {c->x_contact, c->x_sat};
    for (int k = 0; k < 2; k++) {
        double s = edges[k] / c->alpha;
        if (s > 0.0 && s < 1.0) {
            brk[nb++] = M_PI - asin(s);
            brk[nb++] = M_PI + asin(s);
        }
    }
    qsort(brk, (size_t)nb, sizeof brk[0], cmp_double);
    double sum = 0.0;
    for (int b = 0; b + 1 < nb; b++) {
        double h = (brk[b + 1] - brk[b]) / DF_SUBDIV;
        for (int sdv = 0; sdv < DF_SUBDIV; sdv++) {
            double lo = brk[b] + sdv * h, mid = lo + 0.5 * h;
            for (int k = 0; k < DF_NODES; k++)
                sum += 0.5 * h * gw[k] * df_integrand(c, mid + 0.5 * h * gx[k]);
        }
    }
    return sum / (M_PI * c->alpha);
}
