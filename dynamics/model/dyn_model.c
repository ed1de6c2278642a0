#include "dyn_model.h"

#include <math.h>
#include <stdio.h>

dyn_physical dyn_physical_nominal(void)
{
    dyn_physical p = {.leg_mass = 10.0,
                      .leg_length = 1.0,
                      .gravity = 9.81,
                      .leg_stiffness = 100.0,
                      .hip_stiffness = 100.0,
                      .damping = 0.2};
    return p;
}

static int sym_pd(const double A[2][2])
{
    return A[0][0] > 0.0 && A[0][0] * A[1][1] - A[0][1] * A[1][0] > 0.0;
}

int dyn_model_from_physical(const dyn_physical *p, dyn_model *m, char *err, size_t errlen)
{
    if (!(p->leg_mass > 0.0)) {
        snprintf(err, errlen, "leg_mass must be positive (got %g)", p->leg_mass);
        return -1;
    }
    if (!(p->leg_length > 0.0)) {
        snprintf(err, errlen, "leg_length must be positive (got %g)", p->leg_length);
        return -1;
    }
    /* SPEC 2: J = m l^2/3 I, G = m g l/2 I, K = [[ks+kc, -kc], [-kc, ks+kc]]. */
    double j = p->leg_mass * p->leg_length * p->leg_length / 3.0;
    double gr = p->leg_mass * p->gravity * p->leg_length / 2.0;
    double ks = p->leg_stiffness, kc = p->hip_stiffness;
    double J[2][2] = {{j, 0.0}, {0.0, j}};
    double G[2][2] = {{gr, 0.0}, {0.0, gr}};
    double K[2][2] = {{ks + kc, -kc}, {-kc, ks + kc}};
    return dyn_model_from_matrices(J, K, G, p->damping, p->leg_length, m, err, errlen);
}

int dyn_model_from_matrices(const double J[2][2], const double K[2][2], const double G[2][2],
                            double mu, double leg_length, dyn_model *m, char *err, size_t errlen)
{
    if (J[0][1] != J[1][0] || K[0][1] != K[1][0] || G[0][1] != G[1][0]) {
        snprintf(err, errlen, "J, K and G must be symmetric");
        return -1;
    }
    if (!sym_pd(J)) {
        snprintf(err, errlen, "J must be positive definite");
        return -1;
    }
    double KG[2][2] = {{K[0][0] + G[0][0], K[0][1] + G[0][1]},
                       {K[1][0] + G[1][0], K[1][1] + G[1][1]}};
    if (!sym_pd(KG)) {
        snprintf(err, errlen, "K + G must be positive definite");
        return -1;
    }
    if (!(leg_length > 0.0)) {
        snprintf(err, errlen, "leg_length must be positive (got %g)", leg_length);
        return -1;
    }
    if (!(mu >= 0.0) || !isfinite(mu)) {
        snprintf(err, errlen, "damping must be finite and non-negative (got %g)", mu);
        return -1;
    }
    double det = J[0][0] * J[1][1] - J[0][1] * J[1][0];
    for (int i = 0; i < 2; i++) {
        for (int k = 0; k < 2; k++) {
            m->J[i][k] = J[i][k];
            m->K[i][k] = K[i][k];
            m->G[i][k] = G[i][k];
        }
    }
    m->Jinv[0][0] = J[1][1] / det;
    m->Jinv[1][1] = J[0][0] / det;
    m->Jinv[0][1] = -J[0][1] / det;
    m->Jinv[1][0] = -J[1][0] / det;
    m->mu = mu;
    m->leg_length = leg_length;
    return 0;
}

void dyn_model_accel(const dyn_model *m, const double q[2], const double dq[2], const double tau[2],
                     const double u[2], double ddq[2])
{
    /* q'' = J^-1 (tau + u - (K + G) q) - mu q'. */
    double r[2];
    for (int i = 0; i < 2; i++) {
        r[i] = tau[i] + u[i];
        for (int k = 0; k < 2; k++)
            r[i] -= (m->K[i][k] + m->G[i][k]) * q[k];
    }
    for (int i = 0; i < 2; i++)
        ddq[i] = m->Jinv[i][0] * r[0] + m->Jinv[i][1] * r[1] - m->mu * dq[i];
}

void dyn_model_field(const dyn_model *m, const double x[4], const double tau[2], const double u[2],
                     double f[4])
{
    f[0] = x[2];
    f[1] = x[3];
    dyn_model_accel(m, x, x + 2, tau, u, f + 2);
}

void dyn_model_field_jac(const dyn_model *m, const double tau_q[2], const double tau_v[2],
                         double f_x[4][4], double f_u[4][2])
{
    for (int r = 0; r < 4; r++)
        for (int k = 0; k < 4; k++)
            f_x[r][k] = (r < 2 && k == r + 2) ? 1.0 : 0.0;
    for (int i = 0; i < 2; i++) {
        for (int k = 0; k < 2; k++) {
            /* d/dq_k and d/dq_k' of J^-1 (tau + u - (K + G) q) - mu q'. */
            double kg = m->Jinv[i][0] * (m->K[0][k] + m->G[0][k]) +
                        m->Jinv[i][1] * (m->K[1][k] + m->G[1][k]);
            f_x[2 + i][k] = m->Jinv[i][k] * tau_q[k] - kg;
            f_x[2 + i][2 + k] = m->Jinv[i][k] * tau_v[k] - (i == k ? m->mu : 0.0);
        }
    }
    if (!f_u)
        return;
    for (int i = 0; i < 2; i++)
        for (int k = 0; k < 2; k++) {
            f_u[i][k] = 0.0;
            f_u[2 + i][k] = m->Jinv[i][k];
        }
}

void dyn_model_stiffen(const dyn_model *m, double d_ks, double d_kc, dyn_model *out)
{
    *out = *m;
    for (int i = 0; i < 2; i++)
        for (int k = 0; k < 2; k++)
            out->K[i][k] += (i == k ? d_ks : 0.0) + (i == k ? d_kc : -d_kc);
}

void dyn_model_field_stiffness(const dyn_model *m, const double x[4], double f_ks[4],
                               double f_kc[4], double fq_ks[2][2], double fq_kc[2][2])
{
    /* dK/dk_s = I, dK/dk_c = D: df/dk = (0; -J^-1 (dK/dk) q). */
    const double D[2][2] = {{1.0, -1.0}, {-1.0, 1.0}};
    double Dq[2] = {x[0] - x[1], x[1] - x[0]};
    f_ks[0] = f_ks[1] = f_kc[0] = f_kc[1] = 0.0;
    for (int i = 0; i < 2; i++) {
        f_ks[2 + i] = -(m->Jinv[i][0] * x[0] + m->Jinv[i][1] * x[1]);
        f_kc[2 + i] = -(m->Jinv[i][0] * Dq[0] + m->Jinv[i][1] * Dq[1]);
        for (int k = 0; k < 2; k++) {
            if (fq_ks)
                fq_ks[i][k] = -m->Jinv[i][k];
            if (fq_kc)
                fq_kc[i][k] = -(m->Jinv[i][0] * D[0][k] + m->Jinv[i][1] * D[1][k]);
        }
    }
}

void dyn_model_inverse(const dyn_model *m, const double q[2], const double dq[2],
                       const double ddq[2], const double tau[2], double u[2])
{
    for (int i = 0; i < 2; i++) {
        u[i] = -tau[i];
        for (int k = 0; k < 2; k++)
            u[i] += m->J[i][k] * (ddq[k] + m->mu * dq[k]) + (m->K[i][k] + m->G[i][k]) * q[k];
    }
}

double dyn_model_energy(const dyn_model *m, const double q[2], const double dq[2])
{
    double e = 0.0;
    for (int i = 0; i < 2; i++)
        for (int k = 0; k < 2; k++)
            e += 0.5 * (dq[i] * m->J[i][k] * dq[k] + q[i] * (m->K[i][k] + m->G[i][k]) * q[k]);
    return e;
}

double dyn_gait_direction(const dyn_model *m, const double z[2], double Jz[2])
{
    Jz[0] = m->J[0][0] * z[0] + m->J[0][1] * z[1];
    Jz[1] = m->J[1][0] * z[0] + m->J[1][1] * z[1];
    return z[0] * Jz[0] + z[1] * Jz[1];
}

void dyn_gait_coordinate(const dyn_model *m, const double z[2], const double x[4], double *eta,
                         double *deta)
{
    double Jz[2], zJz = dyn_gait_direction(m, z, Jz);
    dyn_gait_coordinate_along(Jz, zJz, x, eta, deta);
}

void dyn_gait_coordinate_along(const double Jz[2], double zJz, const double x[4], double *eta,
                               double *deta)
{
    *eta = (Jz[0] * x[0] + Jz[1] * x[1]) / zJz;
    *deta = (Jz[0] * x[2] + Jz[1] * x[3]) / zJz;
}

void dyn_mirror_pair(const double u[2], double v[2])
{
    double u0 = u[0];
    v[0] = u[1];
    v[1] = u0;
}

void dyn_mirror(const double x[4], double y[4])
{
    dyn_mirror_pair(x, y);
    dyn_mirror_pair(x + 2, y + 2);
}
