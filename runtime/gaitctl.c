/* The sampled entrainment controller (gaitctl.h). C99 and libm only. */
#include "gaitctl.h"

#include <math.h>
#include <stddef.h>

/* M_PI is POSIX, not C99. */
#define GAITCTL_PI 3.14159265358979323846

void gaitctl_spline_eval(int n, const double (*coef)[GAITCTL_CHANNELS][4], double omega_ref,
                         double psi, long k, double x[4], double u[2], double a[2])
{
    double tau = (psi * (1.0 / GAITCTL_PI) - (double)k) * n;
    int j = (int)floor(tau);
    j = j < 0 ? 0 : j >= n ? n - 1 : j;
    double w = tau - j, y[GAITCTL_CHANNELS];
    const double(*cf)[4] = coef[j];
    for (int r = 0; r < GAITCTL_CHANNELS; r++)
        y[r] = cf[r][0] + w * (cf[r][1] + w * (cf[r][2] + w * cf[r][3]));
    /* The second step is the first with the legs swapped (the mirror S of SPEC 4). */
    int ia = (int)(k & 1), ib = !ia;
    x[0] = y[ia];
    x[1] = y[ib];
    x[2] = y[2 + ia];
    x[3] = y[2 + ib];
    u[0] = y[4 + ia];
    u[1] = y[4 + ib];
    if (!a)
        return;
    /* The velocity splines' slope: d/dt = omega_ref d/dpsi = omega_ref (n / pi) d/dw. */
    double s = omega_ref * n * (1.0 / GAITCTL_PI), dv[2];
    for (int i = 0; i < 2; i++) {
        const double *c = cf[2 + i];
        dv[i] = s * (c[1] + w * (2.0 * c[2] + 3.0 * w * c[3]));
    }
    a[0] = dv[ia];
    a[1] = dv[ib];
}

void gaitctl_reference(const struct gaitctl_gait *g, double psi, long k, double x[4], double u[2],
                       double a[2])
{
    gaitctl_spline_eval(g->n, g->coef, g->omega_ref, psi, k, x, u, a);
}

static double clamp(double v, double lim)
{
    if (!(lim > 0.0))
        return v;
    return v > lim ? lim : v < -lim ? -lim : v;
}

void gaitctl_actuate(const struct gaitctl_gait *g, const double u_joint[2], double *u)
{
    if (g->actuation == GAITCTL_HIP) {
        /* Least squares: B = (1, -1)^T, B^+ = (1, -1) / 2. */
        u[0] = clamp(0.5 * (u_joint[0] - u_joint[1]), g->u_max);
        return;
    }
    u[0] = clamp(u_joint[0], g->u_max);
    u[1] = clamp(u_joint[1], g->u_max);
}

int gaitctl_init(struct gaitctl *c, const struct gaitctl_gait *g)
{
    if (!c || !g || !g->coef || g->n < 1 || !(g->omega_ref > 0.0) || !(g->zJz != 0.0) ||
        !(g->effort_norm > 0.0) || (g->actuation != GAITCTL_LEGS && g->actuation != GAITCTL_HIP))
        return GAITCTL_EINVAL;
    c->gait = g;
    c->psi = 0.0;
    c->omega = g->omega_ref;
    c->dpsi = c->domega = 0.0;
    c->started = 0;
    return GAITCTL_OK;
}

int gaitctl_reset(struct gaitctl *c, double psi, double omega)
{
    if (!c || !c->gait || !isfinite(psi) || !(omega > 0.0) || !isfinite(omega))
        return GAITCTL_EINVAL;
    c->psi = psi;
    c->omega = omega;
    c->started = 0;
    return GAITCTL_OK;
}

/* The gait coordinate (eta, eta') of a state. */
static void gait_coordinate(const struct gaitctl_gait *g, const double x[4], double *eta,
                            double *deta)
{
    *eta = (g->Jz[0] * x[0] + g->Jz[1] * x[1]) / g->zJz;
    *deta = (g->Jz[0] * x[2] + g->Jz[1] * x[3]) / g->zJz;
}

/* sin of the phase lead of the measured gait mode over the reference: the cross product of
 * the two phase-plane points (eta, -eta'/omega), normalised. */
static double phase_error(const struct gaitctl_gait *g, const double x[4], const double xr[4],
                          double omega)
{
    double eta, deta, eta_r, deta_r;
    gait_coordinate(g, x, &eta, &deta);
    gait_coordinate(g, xr, &eta_r, &deta_r);
    double mx = eta, my = -deta / omega, rx = eta_r, ry = -deta_r / g->omega_ref;
    double f2 = g->amp_floor * g->amp_floor;
    double nm = sqrt(mx * mx + my * my + f2), nr = sqrt(rx * rx + ry * ry + f2);
    return (my * rx - mx * ry) / (nm * nr);
}

/* d u / d omega of the torque that holds the design model on the reference played at
 * omega: the way the frequency moves the effort. */
static void effort_direction(const struct gaitctl_gait *g, const double xr[4], const double ar[2],
                             double omega, double d_u[2])
{
    double d[2], w = g->omega_ref;
    for (int i = 0; i < 2; i++)
        d[i] = 2.0 * omega * ar[i] / (w * w) + g->mu * xr[2 + i] / w;
    for (int i = 0; i < 2; i++)
        d_u[i] = g->J[i][0] * d[0] + g->J[i][1] * d[1];
}

/* omega' for a drive, bounded smoothly by freq_rate_max (slope 1 at zero drive). */
static double freq_rate(const struct gaitctl_gait *g, double drive)
{
    double r = g->freq_rate_max;
    return r > 0.0 ? r * tanh(drive / r) : drive;
}

static int finite4(const double q[2], const double dq[2])
{
    return isfinite(q[0]) && isfinite(q[1]) && isfinite(dq[0]) && isfinite(dq[1]);
}

int gaitctl_step(struct gaitctl *c, double dt, const double q[2], const double dq[2], double *u)
{
    if (!c || !c->gait || !q || !dq || !u)
        return GAITCTL_EINVAL;
    const struct gaitctl_gait *g = c->gait;
    int n_u = g->actuation == GAITCTL_HIP ? 1 : 2;
    int code = !(dt > 0.0) || !isfinite(dt) ? GAITCTL_EDT
               : !finite4(q, dq)            ? GAITCTL_ENOTFINITE
                                            : GAITCTL_OK;
    if (code != GAITCTL_OK) {
        for (int i = 0; i < n_u; i++)
            u[i] = 0.0;
        return code;
    }
    /* The drive held since the last sample, integrated exactly. */
    double psi = c->psi, omega = c->omega;
    if (c->started) {
        psi += (c->dpsi + 0.5 * c->domega * dt) * dt;
        omega += c->domega * dt;
    }
    double x[4] = {q[0], q[1], dq[0], dq[1]}, xr[4], uff[2], ar[2];
    gaitctl_reference(g, psi, (long)floor(psi * (1.0 / GAITCTL_PI)), xr, uff, ar);
    double rate = omega / g->omega_ref, uj[2];
    for (int i = 0; i < 2; i++)
        uj[i] = uff[i] + g->kp * (xr[i] - x[i]) + g->kd * (rate * xr[2 + i] - x[2 + i]);
    double e = phase_error(g, x, xr, omega);
    double drive = g->k_freq * e;
    if (g->k_effort > 0.0) {
        /* The effort's frequency step from this sample's torque, less the reference's own
         * (zero on the gait at every instant). */
        double gu[2], gr[2];
        effort_direction(g, xr, ar, omega, gu);
        effort_direction(g, xr, ar, g->omega_ref, gr);
        double s =
            (uj[0] * gu[0] + uj[1] * gu[1] - uff[0] * gr[0] - uff[1] * gr[1]) / g->effort_norm;
        drive -= g->k_effort * g->omega_ref / (2.0 * GAITCTL_PI) * s;
    }
    c->psi = psi;
    c->omega = omega;
    c->dpsi = omega + g->k_phase * e;
    c->domega = freq_rate(g, drive);
    c->started = 1;
    gaitctl_actuate(g, uj, u);
    return GAITCTL_OK;
}

double gaitctl_phase(const struct gaitctl *c)
{
    return c->psi;
}

double gaitctl_frequency(const struct gaitctl *c)
{
    return c->omega;
}
