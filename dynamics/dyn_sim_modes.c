#include "dyn_sim_modes.h"

#include <math.h>
#include <string.h>

/* Exact contact torque (2) and d tau / dq with the mode held. */
static void held_torque(const dyn_sim_modes *c, int i, double q, double *tau, double *dtau)
{
    const dyn_contact *k = c->k;
    *tau = *dtau = 0.0;
    if (k->type == DYN_GAIT_FREE || !c->contact[i] || c->region[i] == DYN_REGION_FLIGHT)
        return;
    double l = k->leg_length, sq = sin(q), cq = cos(q);
    if (c->region[i] == DYN_REGION_SATURATED) {
        *tau = l * sq * k->F_max;
        *dtau = l * cq * k->F_max;
        return;
    }
    double h = 2.0 * sin(0.5 * q) * sin(0.5 * q);
    double phi = k->gamma * l * (k->eps - h), dphi = -k->gamma * l * sq;
    *tau = l * sq * phi;
    *dtau = l * (cq * phi + sq * dphi);
}

/* Total applied torque: feedback plus the disturbance, with the feedback's Jacobians. */
static void applied(const dyn_sim_modes *c, double t, const double *x, double u[2], double du[2][4],
                    double *du_c)
{
    const dyn_sim_setup *s = c->s;
    u[0] = u[1] = 0.0;
    memset(du, 0, 8 * sizeof(double));
    if (du_c)
        memset(du_c, 0, 2 * (size_t)s->n_ctrl * sizeof(double));
    if (s->feedback)
        s->feedback(s->feedback_ctx, t, x, x + 4, u, du, s->n_ctrl && du_c ? du_c : NULL);
    if (c->dist_on)
        for (int i = 0; i < 2; i++)
            u[i] += s->dist_u[i];
}

void dyn_sim_modes_torque(const dyn_sim_modes *c, double t, const double *x, double u[2])
{
    double du[2][4];
    applied(c, t, x, u, du, NULL);
}

void dyn_sim_modes_field(const dyn_sim_modes *c, double t, const double *x, double *f, double *J)
{
    const dyn_sim_setup *s = c->s;
    const dyn_model *m = s->model;
    int n = c->n, nc = s->n_ctrl;
    double u[2], du[2][4], du_c[2 * DYN_SIM_MAX_CTRL];
    applied(c, t, x, u, du, J ? du_c : NULL);
    double tau[2], dtau[2];
    for (int i = 0; i < 2; i++)
        held_torque(c, i, x[i], &tau[i], &dtau[i]);
    dyn_model_field(m, x, tau, u, f);
    double cjac[DYN_SIM_MAX_CTRL * DYN_SIM_NX];
    if (nc)
        s->ctrl(s->feedback_ctx, t, x, x + 4, f + 4, J ? cjac : NULL);
    if (!J)
        return;
    /* The plant's own Jacobian, then the chain rule through the feedback u(x, xc). */
    const double zero[2] = {0.0, 0.0};
    double f_x[4][4], f_u[4][2];
    dyn_model_field_jac(m, dtau, zero, f_x, f_u);
    memset(J, 0, (size_t)(n * n) * sizeof(double));
    for (int r = 0; r < 4; r++) {
        for (int k = 0; k < n; k++) {
            double v = k < 4 ? f_x[r][k] : 0.0;
            for (int j = 0; j < 2; j++)
                v += f_u[r][j] * (k < 4 ? du[j][k] : du_c[j * nc + (k - 4)]);
            J[r * n + k] = v;
        }
    }
    for (int r = 0; r < nc; r++)
        memcpy(J + (4 + r) * n, cjac + r * n, (size_t)n * sizeof(double));
}

void dyn_sim_modes_roots(const dyn_sim_modes *c, const double *x, double *g)
{
    const dyn_contact *k = c->k;
    for (int i = 0; i < 2; i++) {
        /* The boundaries of the force law matter only while the contact is on: a leg
         * swinging forward crosses them without a kink (its region is set again from the
         * state when its contact comes on). */
        int contact = k->type != DYN_GAIT_FREE && c->contact[i], sat = c->has_sat && c->contact[i];
        g[DYN_ROOT_V + i] = x[2 + i];
        g[DYN_ROOT_XC + 2 * i] = contact ? x[i] - k->x_contact : 1.0;
        g[DYN_ROOT_XC + 2 * i + 1] = contact ? x[i] + k->x_contact : 1.0;
        g[DYN_ROOT_XS + 2 * i] = sat ? x[i] - k->x_sat : 1.0;
        g[DYN_ROOT_XS + 2 * i + 1] = sat ? x[i] + k->x_sat : 1.0;
    }
    g[DYN_ROOT_GAIT] = x[0] - x[1];
    g[DYN_ROOT_CTRL] = c->s->ctrl_root ? c->s->ctrl_root(c->s->feedback_ctx, x, x + 4) : 1.0;
}

int dyn_sim_modes_contact_event(const dyn_sim_modes *c, const int *found)
{
    if (c->k->type == DYN_GAIT_FREE)
        return 0;
    for (int r = 0; r < DYN_ROOT_GAIT; r++)
        if (found[r])
            return 1;
    return 0;
}

static int region_of(const dyn_sim_modes *c, double q)
{
    const dyn_contact *k = c->k;
    double a = fabs(q);
    if (k->type == DYN_GAIT_FREE || a >= k->x_contact)
        return DYN_REGION_FLIGHT;
    if (k->x_sat > 0.0 && a < k->x_sat)
        return DYN_REGION_SATURATED;
    return DYN_REGION_SPRING;
}

void dyn_sim_modes_init(dyn_sim_modes *c, const dyn_sim_setup *s)
{
    memset(c, 0, sizeof *c);
    c->s = s;
    c->k = s->contact;
    c->n = 4 + s->n_ctrl;
    c->has_sat = c->k->type != DYN_GAIT_FREE && c->k->x_sat > 0.0 && c->k->x_sat < c->k->x_contact;
}

/* Acceleration of leg i with its contact forced on or off, the other modes as they are. */
static double accel_with(dyn_sim_modes *c, double t, const double *x, int i, int on)
{
    int save = c->contact[i];
    double f[DYN_SIM_NX];
    c->contact[i] = on;
    dyn_sim_modes_field(c, t, x, f, NULL);
    c->contact[i] = save;
    return f[2 + i];
}

void dyn_sim_modes_start(dyn_sim_modes *c, double t, const double *x)
{
    dyn_sim_modes_update(c, x, NULL);
    /* A root function that is zero at the start is never reported as crossing, so a leg on
     * a switching surface takes the mode of the side it is moving to: at rest, contact
     * on if it then swings backward; on a boundary of the force law, the region ahead. */
    double dir[2];
    for (int i = 0; i < 2; i++) {
        if (x[2 + i] == 0.0) {
            c->region[i] = region_of(c, x[i]);
            c->contact[i] = accel_with(c, t, x, i, 1) < 0.0;
        }
    }
    for (int i = 0; i < 2; i++) {
        dir[i] = x[2 + i] != 0.0 ? x[2 + i] : accel_with(c, t, x, i, c->contact[i]);
        double ahead = x[i] + (dir[i] > 0.0 ? 1.0 : -1.0) * 1e-12 * (1.0 + fabs(x[i]));
        c->region[i] = region_of(c, ahead);
    }
}

void dyn_sim_modes_update(dyn_sim_modes *c, const double *x, const int *found)
{
    const dyn_contact *k = c->k;
    int inside = k->x_sat >= k->x_contact ? DYN_REGION_SATURATED : DYN_REGION_SPRING;
    for (int i = 0; i < 2; i++) {
        c->contact[i] = x[2 + i] < 0.0;
        c->region[i] = region_of(c, x[i]);
        if (!found)
            continue;
        const int *fc = found + DYN_ROOT_XC + 2 * i, *fs = found + DYN_ROOT_XS + 2 * i;
        if (found[DYN_ROOT_V + i])
            c->contact[i] = found[DYN_ROOT_V + i] < 0;
        if (fc[0])
            c->region[i] = fc[0] > 0 ? DYN_REGION_FLIGHT : inside;
        if (fc[1])
            c->region[i] = fc[1] > 0 ? inside : DYN_REGION_FLIGHT;
        if (fs[0])
            c->region[i] = fs[0] > 0 ? DYN_REGION_SPRING : DYN_REGION_SATURATED;
        if (fs[1])
            c->region[i] = fs[1] > 0 ? DYN_REGION_SATURATED : DYN_REGION_SPRING;
    }
}

int dyn_sim_modes_sticks(dyn_sim_modes *c, double t, const double *x, int i)
{
    int save = c->contact[i];
    double f[DYN_SIM_NX];
    c->contact[i] = 1;
    dyn_sim_modes_field(c, t, x, f, NULL);
    double a_on = f[2 + i];
    c->contact[i] = 0;
    dyn_sim_modes_field(c, t, x, f, NULL);
    double a_off = f[2 + i];
    c->contact[i] = save;
    return a_on > 0.0 && a_off < 0.0;
}
