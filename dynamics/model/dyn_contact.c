#include "dyn_contact.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

const char *dyn_gait_type_name(dyn_gait_type t)
{
    switch (t) {
    case DYN_GAIT_WALKING:
        return "walking";
    case DYN_GAIT_JOGGING:
        return "jogging";
    case DYN_GAIT_FREE:
        return "free";
    }
    return "?";
}

/* 1 - cos x without cancellation for small x. */
static double one_minus_cos(double x)
{
    double s = sin(0.5 * x);
    return 2.0 * s * s;
}

static int check_common(double alpha, double delta, double leg_length, char *err, size_t errlen)
{
    if (!(alpha > 0.0 && alpha < M_PI / 2)) {
        snprintf(err, errlen, "alpha must lie in (0, pi/2) (got %g)", alpha);
        return -1;
    }
    if (!(delta > 0.0 && delta <= 1.0)) {
        snprintf(err, errlen, "delta must lie in (0, 1] (got %g)", delta);
        return -1;
    }
    if (!(leg_length > 0.0)) {
        snprintf(err, errlen, "leg_length must be positive (got %g)", leg_length);
        return -1;
    }
    return 0;
}

static void fill_geometry(dyn_contact *c)
{
    c->x_contact = c->delta * c->alpha;
    c->eps = one_minus_cos(c->x_contact);
    c->x_sat = 0.0;
    if (isinf(c->F_max))
        return;
    if (isinf(c->gamma)) {
        c->x_sat = c->x_contact;
        return;
    }
    /* gamma l (cos x - cos x_c) = F  <=>  1 - cos x = eps - F / (gamma l). */
    double r = c->eps - c->F_max / (c->gamma * c->leg_length);
    if (r > 0.0)
        c->x_sat = 2.0 * asin(sqrt(0.5 * r));
}

int dyn_contact_walking(double alpha, double F_w, double gamma, double leg_length, dyn_contact *c,
                        char *err, size_t errlen)
{
    if (check_common(alpha, 1.0, leg_length, err, errlen))
        return -1;
    if (!(F_w > 0.0) || isinf(F_w)) {
        snprintf(err, errlen, "F_w must be positive and finite (got %g)", F_w);
        return -1;
    }
    if (!(gamma > 0.0)) {
        snprintf(err, errlen, "gamma must be positive (got %g)", gamma);
        return -1;
    }
    *c = (dyn_contact){.type = DYN_GAIT_WALKING,
                       .alpha = alpha,
                       .delta = 1.0,
                       .gamma = gamma,
                       .F_max = F_w,
                       .leg_length = leg_length};
    fill_geometry(c);
    return 0;
}

int dyn_contact_jogging(double alpha, double delta, double gamma, double leg_length, dyn_contact *c,
                        char *err, size_t errlen)
{
    if (check_common(alpha, delta, leg_length, err, errlen))
        return -1;
    if (!(gamma > 0.0) || isinf(gamma)) {
        snprintf(err, errlen, "gamma must be positive and finite (got %g)", gamma);
        return -1;
    }
    *c = (dyn_contact){.type = DYN_GAIT_JOGGING,
                       .alpha = alpha,
                       .delta = delta,
                       .gamma = gamma,
                       .F_max = INFINITY,
                       .leg_length = leg_length};
    fill_geometry(c);
    return 0;
}

/* integral_{-x_c}^{x_c} l (cos x - cos x_c) dx / 2 = l (sin x_c - x_c cos x_c). */
static double unit_spring_half_area(double x_c, double leg_length)
{
    return leg_length * (sin(x_c) - x_c * cos(x_c));
}

int dyn_contact_jogging_matched(double alpha, double delta, double area, double leg_length,
                                dyn_contact *c, char *err, size_t errlen)
{
    if (check_common(alpha, delta, leg_length, err, errlen))
        return -1;
    if (!(area > 0.0) || isinf(area)) {
        snprintf(err, errlen, "the area to match must be positive and finite (got %g)", area);
        return -1;
    }
    /* Unsaturated jogging force: I = 2 gamma l (sin x_c - x_c cos x_c). */
    double gamma = area / (2.0 * unit_spring_half_area(delta * alpha, leg_length));
    return dyn_contact_jogging(alpha, delta, gamma, leg_length, c, err, errlen);
}

int dyn_contact_free(double alpha, double leg_length, dyn_contact *c, char *err, size_t errlen)
{
    if (check_common(alpha, 1.0, leg_length, err, errlen))
        return -1;
    *c = (dyn_contact){.type = DYN_GAIT_FREE,
                       .alpha = alpha,
                       .delta = 1.0,
                       .gamma = 0.0,
                       .F_max = 0.0,
                       .leg_length = leg_length};
    c->x_contact = alpha;
    c->eps = one_minus_cos(alpha);
    return 0;
}

double dyn_contact_area(const dyn_contact *c)
{
    if (c->type == DYN_GAIT_FREE)
        return 0.0;
    double xc = c->x_contact, xs = c->x_sat, l = c->leg_length;
    if (isinf(c->gamma))
        return 2.0 * c->F_max * xc;
    /* Saturated on |x| < xs, spring between xs and xc. */
    double spring = l * (sin(xc) - sin(xs) - cos(xc) * (xc - xs));
    double flat = isinf(c->F_max) ? 0.0 : c->F_max * xs;
    return 2.0 * (flat + c->gamma * spring);
}

double dyn_contact_peak_force(const dyn_contact *c)
{
    switch (c->type) {
    case DYN_GAIT_WALKING:
        return c->F_max;
    case DYN_GAIT_JOGGING:
        return c->gamma * c->eps * c->leg_length;
    case DYN_GAIT_FREE:
        return 0.0;
    }
    return 0.0;
}

dyn_region dyn_contact_region(const dyn_contact *c, double q)
{
    double a = fabs(q);
    if (c->type == DYN_GAIT_FREE || a >= c->x_contact)
        return DYN_REGION_FLIGHT;
    if (c->x_sat > 0.0 && a < c->x_sat)
        return DYN_REGION_SATURATED;
    return DYN_REGION_SPRING;
}

double dyn_contact_force_on(const dyn_contact *c, dyn_region r, double q, double *dphi)
{
    if (dphi)
        *dphi = 0.0;
    if (c->type == DYN_GAIT_FREE || r == DYN_REGION_FLIGHT)
        return 0.0;
    if (r == DYN_REGION_SATURATED)
        return c->F_max;
    /* (2): phi = gamma (eps l - h(q)), h = l (1 - cos q). */
    double l = c->leg_length;
    if (dphi)
        *dphi = -c->gamma * l * sin(q);
    return c->gamma * l * (c->eps - one_minus_cos(q));
}

double dyn_contact_force(const dyn_contact *c, double q)
{
    return dyn_contact_force_on(c, dyn_contact_region(c, q), q, NULL);
}

double dyn_contact_torque_on(const dyn_contact *c, dyn_region r, double q, double *dtau)
{
    double l = c->leg_length, dphi = 0.0, phi = dyn_contact_force_on(c, r, q, dtau ? &dphi : NULL);
    if (dtau)
        *dtau = 0.0;
    if (c->type == DYN_GAIT_FREE || r == DYN_REGION_FLIGHT)
        return 0.0;
    double sq = sin(q);
    /* d/dq (l sin q phi) = l (cos q phi + sin q phi'), phi' = 0 on the saturation. */
    if (dtau) {
        double cq = cos(q);
        *dtau = r == DYN_REGION_SATURATED ? l * cq * phi : l * (cq * phi + sq * dphi);
    }
    return l * sq * phi;
}

int dyn_contact_switch(double v)
{
    return v < 0.0;
}

void dyn_contact_switch_smooth(double v, double sigma_v, double *c, double *dc, double *ddc)
{
    double th = tanh(v / sigma_v), sech2 = 1.0 - th * th;
    *c = 0.5 * (1.0 - th);
    *dc = -0.5 * sech2 / sigma_v;
    *ddc = th * sech2 / (sigma_v * sigma_v);
}

double dyn_contact_torque(const dyn_contact *c, double q, double v)
{
    if (!dyn_contact_switch(v))
        return 0.0;
    return dyn_contact_torque_on(c, dyn_contact_region(c, q), q, NULL);
}

double dyn_contact_leg_force(const dyn_contact *c, double q, double sw)
{
    /* No contact is 0, not 0 times a force (which may be -0 in a file). */
    return sw > 0.0 ? sw * dyn_contact_force(c, q) : 0.0;
}

void dyn_softplus(double a, double w, double *f, double *df, double *ddf)
{
    double e = exp(-fabs(a) / w);
    *f = fmax(a, 0.0) + w * log1p(e);
    double s = a >= 0.0 ? 1.0 / (1.0 + e) : e / (1.0 + e);
    *df = s;
    *ddf = s * (1.0 - s) / w;
}

static void softplus(double a, double w, double *f, double *df, double *ddf)
{
    dyn_softplus(a, w, f, df, ddf);
}

void dyn_contact_smooth(const dyn_contact *c, const dyn_smoothing *s, double q, double v,
                        dyn_tau_d *d)
{
    *d = (dyn_tau_d){0};
    if (c->type == DYN_GAIT_FREE)
        return;
    double l = c->leg_length, g = c->gamma;
    /* Spring force before the max and min: a = gamma (eps l - h(q)). */
    double da, a = dyn_contact_force_on(c, DYN_REGION_SPRING, q, &da), dda = -g * l * cos(q);
    double p, sp1, sp2;
    softplus(a, s->sigma_f, &p, &sp1, &sp2);
    double dp = sp1 * da, ddp = sp2 * da * da + sp1 * dda;
    double phi = p, dphi = dp, ddphi = ddp;
    if (!isinf(c->F_max)) {
        /* min(p, F) = p - max(p - F, 0). */
        double r, r1, r2;
        softplus(p - c->F_max, s->sigma_f, &r, &r1, &r2);
        phi = p - r;
        dphi = dp * (1.0 - r1);
        ddphi = ddp * (1.0 - r1) - r2 * dp * dp;
    }
    double sq = sin(q), cq = cos(q);
    double G = l * sq * phi;
    double dG = l * (cq * phi + sq * dphi);
    double ddG = l * (-sq * phi + 2.0 * cq * dphi + sq * ddphi);
    double cv, dcv, ddcv;
    dyn_contact_switch_smooth(v, s->sigma_v, &cv, &dcv, &ddcv);
    d->tau = G * cv;
    d->tau_q = dG * cv;
    d->tau_v = G * dcv;
    d->tau_qq = ddG * cv;
    d->tau_qv = dG * dcv;
    d->tau_vv = G * ddcv;
}

void dyn_contact_reparam(const dyn_contact *c, double F_max, double gamma, double delta,
                         dyn_contact *out)
{
    *out = *c;
    if (c->type == DYN_GAIT_FREE)
        return;
    out->gamma = gamma;
    if (c->type == DYN_GAIT_WALKING)
        out->F_max = F_max;
    else
        out->delta = delta;
    fill_geometry(out);
}

/* Gradient and Hessian of softplus(b) given those of b (n variables). */
static void softplus_chain(double b, const double *bg, const double bH[DYN_TP_N][DYN_TP_N],
                           double w, double *f, double *fg, double fH[DYN_TP_N][DYN_TP_N])
{
    double s1, s2;
    softplus(b, w, f, &s1, &s2);
    for (int i = 0; i < DYN_TP_N; i++) {
        fg[i] = s1 * bg[i];
        for (int k = 0; k < DYN_TP_N; k++)
            fH[i][k] = s2 * bg[i] * bg[k] + s1 * bH[i][k];
    }
}

void dyn_contact_smooth_param(const dyn_contact *c, const dyn_smoothing *s, double q, double v,
                              dyn_tau_dp *d)
{
    memset(d, 0, sizeof *d);
    if (c->type == DYN_GAIT_FREE)
        return;
    enum { Q = DYN_TP_Q, V = DYN_TP_V, GA = DYN_TP_GAMMA, F = DYN_TP_F, DE = DYN_TP_DELTA };
    double l = c->leg_length, g = c->gamma, al = c->alpha;
    /* a = gamma l (eps(delta) - h(q)/l), eps = 1 - cos(delta alpha). */
    double e1 = al * sin(c->delta * al), e2 = al * al * cos(c->delta * al);
    double hq = one_minus_cos(q), sq = sin(q), cq = cos(q);
    double ag[DYN_TP_N] = {0}, aH[DYN_TP_N][DYN_TP_N] = {{0}};
    double a = dyn_contact_force_on(c, DYN_REGION_SPRING, q, &ag[Q]);
    ag[GA] = l * (c->eps - hq);
    ag[DE] = g * l * e1;
    aH[Q][Q] = -g * l * cq;
    aH[Q][GA] = aH[GA][Q] = -l * sq;
    aH[GA][DE] = aH[DE][GA] = l * e1;
    aH[DE][DE] = g * l * e2;
    double p, pg[DYN_TP_N], pH[DYN_TP_N][DYN_TP_N];
    softplus_chain(a, ag, aH, s->sigma_f, &p, pg, pH);
    double phi = p, fg[DYN_TP_N], fH[DYN_TP_N][DYN_TP_N];
    memcpy(fg, pg, sizeof fg);
    memcpy(fH, pH, sizeof fH);
    if (!isinf(c->F_max)) {
        /* min(p, F) = p - softplus(p - F). */
        double bg[DYN_TP_N], r, rg[DYN_TP_N], rH[DYN_TP_N][DYN_TP_N];
        memcpy(bg, pg, sizeof bg);
        bg[F] -= 1.0;
        softplus_chain(p - c->F_max, bg, pH, s->sigma_f, &r, rg, rH);
        phi = p - r;
        for (int i = 0; i < DYN_TP_N; i++) {
            fg[i] = pg[i] - rg[i];
            for (int k = 0; k < DYN_TP_N; k++)
                fH[i][k] = pH[i][k] - rH[i][k];
        }
    }
    /* G = l sin(q) phi, tau = G c(v) with the smoothed switch c. */
    double G = l * sq * phi, Gg[DYN_TP_N], GH[DYN_TP_N][DYN_TP_N];
    for (int i = 0; i < DYN_TP_N; i++) {
        Gg[i] = l * (sq * fg[i] + (i == Q ? cq * phi : 0.0));
        for (int k = 0; k < DYN_TP_N; k++)
            GH[i][k] = l * (sq * fH[i][k] + (i == Q ? cq * fg[k] : 0.0) +
                            (k == Q ? cq * fg[i] : 0.0) - (i == Q && k == Q ? sq * phi : 0.0));
    }
    double cv, dcv, ddcv;
    dyn_contact_switch_smooth(v, s->sigma_v, &cv, &dcv, &ddcv);
    d->tau = G * cv;
    for (int i = 0; i < DYN_TP_N; i++) {
        d->g[i] = i == V ? G * dcv : Gg[i] * cv;
        for (int k = 0; k < DYN_TP_N; k++) {
            if (i == V && k == V)
                d->H[i][k] = G * ddcv;
            else if (i == V)
                d->H[i][k] = Gg[k] * dcv;
            else if (k == V)
                d->H[i][k] = Gg[i] * dcv;
            else
                d->H[i][k] = GH[i][k] * cv;
        }
    }
}
