#include "dyn_actuation.h"

#include <math.h>
#include <string.h>

dyn_actuation dyn_actuation_default(void)
{
    return (dyn_actuation){.type = DYN_ACT_LEGS, .u_max = INFINITY};
}

const char *dyn_actuation_name(dyn_actuation_type t)
{
    return t == DYN_ACT_HIP ? "hip" : "legs";
}

int dyn_actuators(const dyn_actuation *a)
{
    return a->type == DYN_ACT_HIP ? 1 : 2;
}

void dyn_actuation_joint(const dyn_actuation *a, const double *u, double tau[2])
{
    if (a->type == DYN_ACT_HIP) {
        tau[0] = u[0];
        tau[1] = -u[0];
    } else {
        tau[0] = u[0];
        tau[1] = u[1];
    }
}

void dyn_actuation_apply(const dyn_actuation *a, const double tau[2], double *u, double tau_out[2],
                         double *slope)
{
    int n = dyn_actuators(a);
    double v[2];
    if (a->type == DYN_ACT_HIP) {
        /* Least squares min |B u - tau|^2: u = (B'B)^-1 B' tau = (tau1 - tau2) / 2, the
         * component of tau along [1, -1] / 2; the rest (tau1 + tau2, along [1, 1]) pushes
         * the legs against the trunk, which one motor between them cannot. */
        v[0] = 0.5 * (tau[0] - tau[1]);
        if (slope) {
            slope[0] = 0.5;
            slope[1] = -0.5;
        }
    } else {
        v[0] = tau[0];
        v[1] = tau[1];
        if (slope) {
            slope[0] = slope[3] = 1.0;
            slope[1] = slope[2] = 0.0;
        }
    }
    for (int k = 0; k < n; k++) {
        if (fabs(v[k]) > a->u_max) {
            v[k] = copysign(a->u_max, v[k]);
            if (slope)
                slope[2 * k] = slope[2 * k + 1] = 0.0;
        }
        u[k] = v[k];
    }
    dyn_actuation_joint(a, v, tau_out);
}

double dyn_actuation_sq(const dyn_actuation *a, const double tau[2])
{
    dyn_actuation free = *a;
    double u[2] = {0.0, 0.0}, applied[2];
    free.u_max = INFINITY;
    dyn_actuation_apply(&free, tau, u, applied, NULL);
    return u[0] * u[0] + (dyn_actuators(a) > 1 ? u[1] * u[1] : 0.0);
}

void dyn_actuation_rates(const dyn_actuation *a, const double dq[2], double *w)
{
    if (a->type == DYN_ACT_HIP) {
        w[0] = dq[0] - dq[1];
    } else {
        w[0] = dq[0];
        w[1] = dq[1];
    }
}

void dyn_energy_begin(dyn_energy *e, const dyn_actuation *a)
{
    memset(e, 0, sizeof *e);
    e->act = *a;
}

/* Integral over [0, h] of max(p, 0) for p linear from p0 to p1. */
static double positive_part(double p0, double p1, double h)
{
    if (p0 >= 0.0 && p1 >= 0.0)
        return 0.5 * h * (p0 + p1);
    if (p0 <= 0.0 && p1 <= 0.0)
        return 0.0;
    /* One sign change, at s = p0 / (p0 - p1) of the interval: the positive triangle. */
    double pp = p0 > 0.0 ? p0 : p1;
    return 0.5 * h * pp * pp / fabs(p0 - p1);
}

/* fmax(a, b), inline (the resonance curves add millions of samples): b when it is larger
 * or a is NaN. */
static double larger(double a, double b)
{
    return b > a || isnan(a) ? b : a;
}

/* An actuator within 1e-6 of its bound is on it (Ipopt stops that close to an active one). */
static int on_bound(const dyn_actuation *a, double u)
{
    return isfinite(a->u_max) && fabs(u) >= a->u_max * (1.0 - 1e-6);
}

void dyn_energy_add(dyn_energy *e, double t, const double dq[2], const double *u)
{
    int n = dyn_actuators(&e->act);
    double w[2];
    dyn_actuation_rates(&e->act, dq, w);
    int bound = 0;
    for (int k = 0; k < n; k++) {
        e->u_peak = larger(e->u_peak, fabs(u[k]));
        bound |= on_bound(&e->act, u[k]);
    }
    if (e->n > 0) {
        double h = t - e->t;
        int bound0 = 0;
        for (int k = 0; k < n; k++) {
            double p0 = e->u[k] * e->w[k], p1 = u[k] * w[k];
            e->work_pos += positive_part(p0, p1, h);
            e->work_net += 0.5 * h * (p0 + p1);
            e->u2 += 0.5 * h * (e->u[k] * e->u[k] + u[k] * u[k]);
            bound0 |= on_bound(&e->act, e->u[k]);
        }
        e->t_bound += 0.5 * h * (bound0 + bound);
        e->duration += h;
    }
    e->n++;
    e->t = t;
    for (int k = 0; k < n; k++) {
        e->u[k] = u[k];
        e->w[k] = w[k];
    }
}

double dyn_energy_copper(const dyn_energy *e)
{
    const dyn_motor *m = &e->act.motor;
    if (!(m->torque_constant > 0.0))
        return 0.0;
    double c = m->gear_ratio * m->torque_constant;
    return m->resistance * e->u2 / (c * c);
}

double dyn_energy_cot(double work, double leg_mass, double gravity, double leg_length, double alpha)
{
    return work / (2.0 * leg_mass * gravity * 4.0 * leg_length * sin(alpha));
}
