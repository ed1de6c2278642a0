#include "dyn_sim_modes.h"

#include <math.h>
#include <string.h>

/* Torque of leg i with the mode held and, unless dtau_q is NULL (dtau_v then too), its
 * slopes in q_i and q_i': the contact on (its region held) or off, or the smoothed switch
 * c(v) of SPEC 2; a stuck leg's share comes from the Filippov combination (stuck_field). */
static void held_torque(const dyn_sim_modes *c, int i, double q, double v, double *tau,
                        double *dtau_q, double *dtau_v)
{
    *tau = 0.0;
    if (dtau_q)
        *dtau_q = *dtau_v = 0.0;
    double sigma = c->s->sigma_v;
    if (!(sigma > 0.0) && (c->stuck[i] || !c->contact[i]))
        return;
    double d_on = 0.0, t_on = dyn_contact_torque_on(c->k, c->region[i], q, dtau_q ? &d_on : NULL);
    if (!(sigma > 0.0)) {
        *tau = t_on;
        if (dtau_q)
            *dtau_q = d_on;
        return;
    }
    double sw, dsw, ddsw;
    dyn_contact_switch_smooth(v, sigma, &sw, &dsw, &ddsw);
    *tau = sw * t_on;
    if (dtau_q) {
        *dtau_q = sw * d_on;
        *dtau_v = dsw * t_on;
    }
}

/* The feedback's joint torques as the actuators apply them (SPEC 10.1): u <- B sat(B+ u), and
 * unless du is NULL (du_c then too) its Jacobians by the chain rule, M = B d sat(B+ u)/du
 * (zero on a saturated actuator). */
static void through_actuators(const dyn_actuation *a, int nc, double u[2], double du[2][4],
                              double *du_c)
{
    double ua[2], slope[4], M[2][2];
    dyn_actuation_apply(a, u, ua, u, du ? slope : NULL);
    if (!du)
        return;
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++) {
            double col[2] = {slope[j], dyn_actuators(a) > 1 ? slope[2 + j] : 0.0}, b[2];
            dyn_actuation_joint(a, col, b);
            M[i][j] = b[i];
        }
    double d[2][4], dc[2 * DYN_SIM_MAX_CTRL];
    memcpy(d, du, sizeof d);
    if (du_c)
        memcpy(dc, du_c, 2 * (size_t)nc * sizeof *dc);
    for (int i = 0; i < 2; i++) {
        for (int k = 0; k < 4; k++)
            du[i][k] = M[i][0] * d[0][k] + M[i][1] * d[1][k];
        for (int k = 0; du_c && k < nc; k++)
            du_c[i * nc + k] = M[i][0] * dc[k] + M[i][1] * dc[nc + k];
    }
}

/* Total applied torque: feedback plus the disturbance, with the feedback's Jacobians when
 * jac (the field's values alone skip the actuators' chain rule). */
static void applied(const dyn_sim_modes *c, double t, const double *x, int jac, double u[2],
                    double du[2][4], double *du_c)
{
    const dyn_sim_setup *s = c->s;
    u[0] = u[1] = 0.0;
    if (jac)
        memset(du, 0, 8 * sizeof(double));
    if (du_c)
        memset(du_c, 0, 2 * (size_t)s->n_ctrl * sizeof(double));
    if (s->feedback)
        s->feedback(s->feedback_ctx, t, x, x + 4, u, du, s->n_ctrl && du_c ? du_c : NULL);
    if (s->feedback && s->actuation)
        through_actuators(s->actuation, s->n_ctrl, u, jac ? du : NULL,
                          s->n_ctrl && du_c ? du_c : NULL);
    if (c->dist_on)
        for (int i = 0; i < 2; i++)
            u[i] += s->dist_u[i];
}

void dyn_sim_modes_torque(const dyn_sim_modes *c, double t, const double *x, double u[2])
{
    double du[2][4];
    applied(c, t, x, 0, u, du, NULL);
}

/* The Filippov combination of the stuck legs (SPEC 9.4): each stuck leg j carries the share
 * c_j of its contact torque that holds q_j'' = 0; f comes in with their contact off and
 * leaves with the shares added. cs (may be NULL) receives c (0 for a leg not stuck). */
static void stuck_field(const dyn_sim_modes *c, const double *x, double *f, double cs[2])
{
    const dyn_model *m = c->s->model;
    double d[2][2] = {{0.0, 0.0}, {0.0, 0.0}}, share[2] = {0.0, 0.0}; /* d[j]: q'' per unit c_j */
    for (int j = 0; j < 2; j++) {
        if (!c->stuck[j])
            continue;
        double tau = dyn_contact_torque_on(c->k, c->region[j], x[j], NULL);
        for (int k = 0; k < 2; k++)
            d[j][k] = m->Jinv[k][j] * tau;
    }
    if (c->stuck[0] && c->stuck[1]) {
        double det = d[0][0] * d[1][1] - d[1][0] * d[0][1];
        share[0] = (-f[2] * d[1][1] + f[3] * d[1][0]) / det;
        share[1] = (-f[3] * d[0][0] + f[2] * d[0][1]) / det;
    } else {
        for (int j = 0; j < 2; j++)
            if (c->stuck[j])
                share[j] = -f[2 + j] / d[j][j];
    }
    for (int j = 0; j < 2; j++)
        for (int k = 0; k < 2; k++)
            f[2 + k] += share[j] * d[j][k];
    for (int j = 0; j < 2; j++) {
        if (c->stuck[j])
            f[j] = f[2 + j] = 0.0; /* held at q_j' = 0 exactly */
        if (cs)
            cs[j] = share[j];
    }
}

static void field_values(const dyn_sim_modes *c, double t, const double *x, double *f)
{
    const dyn_sim_setup *s = c->s;
    double u[2], du[2][4];
    applied(c, t, x, 0, u, du, NULL);
    double tau[2];
    for (int i = 0; i < 2; i++)
        held_torque(c, i, x[i], x[2 + i], &tau[i], NULL, NULL);
    dyn_model_field(s->model, x, tau, u, f);
    if (c->stuck[0] || c->stuck[1])
        stuck_field(c, x, f, NULL);
    if (s->n_ctrl)
        s->ctrl(s->feedback_ctx, t, x, x + 4, f + 4, NULL);
}

void dyn_sim_modes_stick_share(const dyn_sim_modes *c, double t, const double *x, double cs[2])
{
    double f[DYN_SIM_NX], u[2], du[2][4], tau[2];
    applied(c, t, x, 0, u, du, NULL);
    for (int i = 0; i < 2; i++)
        held_torque(c, i, x[i], x[2 + i], &tau[i], NULL, NULL);
    dyn_model_field(c->s->model, x, tau, u, f);
    cs[0] = cs[1] = 0.0;
    if (c->stuck[0] || c->stuck[1])
        stuck_field(c, x, f, cs);
}

void dyn_sim_modes_switch(const dyn_sim_modes *c, double t, const double *x, double sw[2])
{
    double cs[2] = {0.0, 0.0}, dsw, ddsw;
    if (c->stuck[0] || c->stuck[1])
        dyn_sim_modes_stick_share(c, t, x, cs);
    for (int i = 0; i < 2; i++) {
        if (c->s->sigma_v > 0.0)
            dyn_contact_switch_smooth(x[2 + i], c->s->sigma_v, &sw[i], &dsw, &ddsw);
        else
            sw[i] = c->stuck[i] ? cs[i] : c->contact[i];
    }
}

void dyn_sim_modes_field(const dyn_sim_modes *c, double t, const double *x, double *f, double *J)
{
    const dyn_sim_setup *s = c->s;
    const dyn_model *m = s->model;
    int n = c->n, nc = s->n_ctrl;
    if (!J) {
        field_values(c, t, x, f);
        return;
    }
    if (c->stuck[0] || c->stuck[1]) {
        /* The shares depend on the whole state: central differences (for BDF's Newton
         * matrix only). */
        field_values(c, t, x, f);
        double xp[DYN_SIM_NX], fp[DYN_SIM_NX], fm[DYN_SIM_NX];
        for (int k = 0; k < n; k++) {
            memcpy(xp, x, (size_t)n * sizeof *xp);
            double h = 1e-7 * (1.0 + fabs(x[k]));
            xp[k] = x[k] + h;
            field_values(c, t, xp, fp);
            xp[k] = x[k] - h;
            field_values(c, t, xp, fm);
            for (int r = 0; r < n; r++)
                J[r * n + k] = (fp[r] - fm[r]) / (2.0 * h);
        }
        return;
    }
    double u[2], du[2][4], du_c[2 * DYN_SIM_MAX_CTRL];
    applied(c, t, x, 1, u, du, du_c);
    double tau[2], dtau[2], dtau_v[2];
    for (int i = 0; i < 2; i++)
        held_torque(c, i, x[i], x[2 + i], &tau[i], &dtau[i], &dtau_v[i]);
    dyn_model_field(m, x, tau, u, f);
    double cjac[DYN_SIM_MAX_CTRL * DYN_SIM_NX];
    if (nc)
        s->ctrl(s->feedback_ctx, t, x, x + 4, f + 4, cjac);
    /* The plant's own Jacobian, then the chain rule through the feedback u(x, xc). */
    double f_x[4][4], f_u[4][2];
    dyn_model_field_jac(m, dtau, dtau_v, f_x, f_u);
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

void dyn_sim_modes_roots(const dyn_sim_modes *c, double t, const double *x, double *g)
{
    const dyn_contact *k = c->k;
    int smooth = c->s->sigma_v > 0.0;
    double cs[2] = {0.0, 0.0};
    if (c->stuck[0] || c->stuck[1])
        dyn_sim_modes_stick_share(c, t, x, cs);
    for (int i = 0; i < 2; i++) {
        /* The boundaries of the force law matter only while the contact is on: a leg
         * swinging forward crosses them without a kink (its region is set again from the
         * state when its contact comes on). A stuck leg does not move: its root is its
         * share c_i reaching 0 or 1. */
        int on = k->type != DYN_GAIT_FREE && !c->stuck[i] && (c->contact[i] || smooth);
        int sat = c->has_sat && on;
        double q = x[i], a = fabs(q), sq = c->side[i] * q;
        g[DYN_ROOT_V + i] = c->stuck[i] ? fmin(cs[i], 1.0 - cs[i]) : x[2 + i];
        g[DYN_ROOT_XC + i] = on ? (c->region[i] == DYN_REGION_FLIGHT ? sq : a) - k->x_contact : 1.0;
        g[DYN_ROOT_XS + i] = sat ? (c->region[i] == DYN_REGION_SATURATED ? a : sq) - k->x_sat : 1.0;
    }
    g[DYN_ROOT_GAIT] = x[0] - x[1];
    g[DYN_ROOT_CTRL] = c->s->ctrl_root ? c->s->ctrl_root(c->s->feedback_ctx, x, x + 4) : 1.0;
}

int dyn_sim_modes_contact_event(const dyn_sim_modes *c, const int *found)
{
    if (c->k->type == DYN_GAIT_FREE)
        return 0;
    for (int r = 0; r < DYN_N_ROOTS; r++)
        if (found[r] && r != DYN_ROOT_GAIT && r != DYN_ROOT_CTRL)
            return 1;
    return 0;
}

/* The region of leg i and the side of q_i it is on. */
static void set_region(dyn_sim_modes *c, int i, int region, double q)
{
    c->region[i] = region;
    c->side[i] = q < 0.0 ? -1 : 1;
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
    int save = c->contact[i], save_stuck = c->stuck[i];
    double f[DYN_SIM_NX];
    c->contact[i] = on;
    c->stuck[i] = 0;
    field_values(c, t, x, f);
    c->contact[i] = save;
    c->stuck[i] = save_stuck;
    return f[2 + i];
}

/* The same, or where the state is about to be when it is 0 now (a leg at rest under a
 * torque that is itself just passing zero): the sign is that of the velocity to come. */
static double accel_ahead(dyn_sim_modes *c, double t, const double *x, int i, int on)
{
    double a = accel_with(c, t, x, i, on);
    if (a != 0.0)
        return a;
    int save = c->contact[i], save_stuck = c->stuck[i];
    double f[DYN_SIM_NX] = {0.0}, xh[DYN_SIM_NX] = {0.0}, h = 1e-6 * (1.0 + fabs(t));
    c->contact[i] = on;
    c->stuck[i] = 0;
    field_values(c, t, x, f);
    c->contact[i] = save;
    c->stuck[i] = save_stuck;
    for (int k = 0; k < c->n; k++)
        xh[k] = x[k] + h * f[k];
    return accel_with(c, t + h, xh, i, on);
}

/* Leg i at q_i' = 0 sticks when the two fields point against each other: contact on
 * pushes it forward, contact off pulls it back. */
static int sticks(dyn_sim_modes *c, double t, const double *x, int i)
{
    if (c->k->type == DYN_GAIT_FREE || c->s->sigma_v > 0.0 || c->region[i] == DYN_REGION_FLIGHT)
        return 0;
    return accel_with(c, t, x, i, 1) > 0.0 && accel_with(c, t, x, i, 0) < 0.0;
}

void dyn_sim_modes_start(dyn_sim_modes *c, double t, double *x)
{
    dyn_sim_modes_update(c, t, x, NULL);
    /* A root function that is zero at the start is never reported as crossing, so a leg on
     * a switching surface takes the mode of the side it is moving to: at rest, stuck, or
     * contact on if it then swings backward; on a boundary of the force law, the region
     * ahead. */
    for (int i = 0; i < 2; i++) {
        if (x[2 + i] == 0.0) {
            set_region(c, i, dyn_contact_region(c->k, x[i]), x[i]);
            c->contact[i] = accel_ahead(c, t, x, i, 1) < 0.0;
        }
    }
    for (int i = 0; i < 2; i++) {
        double dir = x[2 + i] != 0.0 ? x[2 + i] : accel_ahead(c, t, x, i, c->contact[i]);
        double ahead = x[i] + (dir > 0.0 ? 1.0 : -1.0) * 1e-12 * (1.0 + fabs(x[i]));
        set_region(c, i, dyn_contact_region(c->k, ahead), ahead);
    }
    for (int i = 0; i < 2; i++)
        if (x[2 + i] == 0.0 && sticks(c, t, x, i))
            c->stuck[i] = 1;
}

int dyn_sim_modes_update(dyn_sim_modes *c, double t, double *x, const int *found)
{
    const dyn_contact *k = c->k;
    int inside = k->x_sat >= k->x_contact ? DYN_REGION_SATURATED : DYN_REGION_SPRING;
    int left[2] = {0, 0};
    double cs[2] = {0.0, 0.0};
    if (found && (c->stuck[0] || c->stuck[1]))
        dyn_sim_modes_stick_share(c, t, x, cs);
    for (int i = 0; i < 2; i++) {
        if (c->stuck[i]) {
            /* Leaving the stuck mode: c_i at 1 swings back with the contact on, at 0
             * forward with it off. */
            if (found && found[DYN_ROOT_V + i]) {
                c->stuck[i] = 0;
                c->contact[i] = cs[i] > 0.5;
                left[i] = 1;
            }
            continue;
        }
        c->contact[i] = dyn_contact_switch(x[2 + i]);
        set_region(c, i, dyn_contact_region(c->k, x[i]), x[i]);
        if (!found)
            continue;
        int fc = found[DYN_ROOT_XC + i], fs = found[DYN_ROOT_XS + i];
        if (found[DYN_ROOT_V + i])
            c->contact[i] = found[DYN_ROOT_V + i] < 0;
        if (fc)
            c->region[i] = fc > 0 ? DYN_REGION_FLIGHT : inside;
        if (fs)
            c->region[i] = fs > 0 ? DYN_REGION_SPRING : DYN_REGION_SATURATED;
    }
    /* A leg whose velocity has just reversed into a sliding mode sticks: held at rest. */
    int stuck = 0;
    for (int i = 0; found && i < 2; i++) {
        if (!left[i] && found[DYN_ROOT_V + i] && sticks(c, t, x, i)) {
            c->stuck[i] = 1;
            x[2 + i] = 0.0;
            stuck++;
        }
    }
    return stuck;
}
