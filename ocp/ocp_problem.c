/* The problem of SPEC 4: equation (1) with the smoothed contact (from dynamics/, the one place
 * of both) and its first and second derivatives in state, control and parameters, the
 * boundary values and the natural-oscillation guess. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ocp_nlp_impl.h"

int ocp_eval_alloc(ocp_nlp *nlp)
{
    for (int g = 0; g < nlp->n_seg; g++) {
        ocp_seg *S = &nlp->seg[g];
        size_t P = (size_t)S->P;
        S->f = malloc(P * 4 * sizeof *S->f);
        S->fz = malloc(P * 24 * sizeof *S->fz);
        S->tq = malloc(P * 6 * sizeof *S->tq);
        S->fp = calloc(P * 4 * (size_t)S->np, sizeof *S->fp);
        S->mu_acc = malloc(P * 4 * sizeof *S->mu_acc);
        S->tp = S->has_contact ? calloc(P * 2, sizeof *S->tp) : NULL;
        if (!S->f || !S->fz || !S->tq || !S->fp || !S->mu_acc || (S->has_contact && !S->tp))
            return -1;
    }
    return 0;
}

void ocp_eval_free(ocp_nlp *nlp)
{
    for (int g = 0; nlp->seg && g < nlp->n_seg; g++) {
        ocp_seg *S = &nlp->seg[g];
        free(S->f);
        free(S->fz);
        free(S->tq);
        free(S->fp);
        free(S->mu_acc);
        free(S->tp);
        S->f = S->fz = S->tq = S->fp = S->mu_acc = NULL;
        S->tp = NULL;
    }
}

double ocp_electrical_point(const ocp_seg *S, const double *z, double sigma_p, double grad[OCP_NZ],
                            double hess[OCP_NZ][OCP_NZ])
{
    memset(grad, 0, OCP_NZ * sizeof *grad);
    memset(hess, 0, OCP_NZ * OCP_NZ * sizeof **hess);
    double c = S->prob->copper, g = 0.0;
    int hip = S->prob->actuation == DYN_ACT_HIP;
    for (int k = 0; k < (hip ? 1 : 2); k++) {
        int iu = OCP_VU1 + k;
        double u = z[iu];
        /* The actuator's rate: q_k' for legs, q1' - q2' for hip (d w / d v = dw[.]). */
        double w = hip ? z[OCP_VV1] - z[OCP_VV2] : z[OCP_VV1 + k];
        const double dw[2] = {hip ? 1.0 : (k == 0), hip ? -1.0 : (k == 1)};
        double sp, s1, s2;
        dyn_softplus(u * w, sigma_p, &sp, &s1, &s2);
        g += c * u * u + sp;
        grad[iu] += 2.0 * c * u + s1 * w;
        hess[iu][iu] += 2.0 * c + s2 * w * w;
        for (int a = 0; a < 2; a++) {
            grad[OCP_VV1 + a] += s1 * u * dw[a];
            /* d2 sp(u w) / du dv_a = (s2 u w + s1) dw_a; / dv_a dv_b = s2 u^2 dw_a dw_b. */
            hess[iu][OCP_VV1 + a] += (s2 * u * w + s1) * dw[a];
            for (int b = 0; b <= a; b++)
                hess[OCP_VV1 + a][OCP_VV1 + b] += s2 * u * u * dw[a] * dw[b];
        }
    }
    return g;
}

double ocp_problem_base(const ocp_problem *prob, int key)
{
    switch (key) {
    case OCP_KEY_LEG_STIFFNESS:
        return prob->leg_stiffness;
    case OCP_KEY_HIP_STIFFNESS:
        return prob->hip_stiffness;
    case OCP_KEY_F_W:
        return prob->contact->F_max;
    case OCP_KEY_GAMMA:
        return prob->contact->gamma;
    case OCP_KEY_DELTA:
        return prob->contact->delta;
    default:
        return NAN;
    }
}

double ocp_period(const ocp_nlp *nlp, int s, const double *x)
{
    int j = nlp->seg[s].par[0];
    return nlp->par[j].scale * x[nlp->ip0 + j];
}

/* The model and the contact of gait S at the parameter values held in S->value. */
static void segment_robot(ocp_seg *S, const ocp_nlp *nlp)
{
    const ocp_problem *pr = S->prob;
    if (!S->has_stiffness && !S->has_contact) {
        S->model = *pr->model;
        S->contact = *pr->contact;
        return;
    }
    double v[OCP_N_KEYS];
    for (int k = 0; k < OCP_N_KEYS; k++)
        v[k] = ocp_problem_base(pr, k);
    for (int lp = 1; lp < S->np; lp++)
        v[nlp->par[S->par[lp]].key] = S->value[lp];
    dyn_model_stiffen(pr->model, v[OCP_KEY_LEG_STIFFNESS] - pr->leg_stiffness,
                      v[OCP_KEY_HIP_STIFFNESS] - pr->hip_stiffness, &S->model);
    if (S->has_contact)
        dyn_contact_reparam(pr->contact, v[OCP_KEY_F_W], v[OCP_KEY_GAMMA], v[OCP_KEY_DELTA],
                            &S->contact);
    else
        S->contact = *pr->contact;
}

static void segment_values(ocp_seg *S, const ocp_nlp *nlp, const double *x)
{
    for (int lp = 0; lp < S->np; lp++)
        S->value[lp] = nlp->par[S->par[lp]].scale * x[nlp->ip0 + S->par[lp]];
    S->h = S->value[0] / (2.0 * nlp->N);
    segment_robot(S, nlp);
}

/* The contact parameter a key stands for in dyn_tau_dp. */
static int contact_var(int key)
{
    return key == OCP_KEY_F_W ? DYN_TP_F : key == OCP_KEY_GAMMA ? DYN_TP_GAMMA : DYN_TP_DELTA;
}

/* df/dp of the free parameters at point p (the period's column stays zero: T enters the
 * defects through h, not through f). */
static void point_param_field(ocp_seg *S, const ocp_nlp *nlp, int p, const double *z)
{
    double f_ks[4] = {0}, f_kc[4] = {0};
    if (S->has_stiffness)
        dyn_model_field_stiffness(&S->model, z, f_ks, f_kc, NULL, NULL);
    double *fp = S->fp + 4 * S->np * p;
    for (int lp = 1; lp < S->np; lp++) {
        int key = nlp->par[S->par[lp]].key;
        for (int r = 0; r < 4; r++) {
            double v;
            if (key == OCP_KEY_LEG_STIFFNESS) {
                v = f_ks[r];
            } else if (key == OCP_KEY_HIP_STIFFNESS) {
                v = f_kc[r];
            } else if (r < 2) {
                v = 0.0;
            } else {
                /* f_{2+i} = sum_k J^-1_ik tau_k + ...: tau_k depends on the parameter. */
                int c = contact_var(key);
                const dyn_tau_dp *t = S->tp + 2 * p;
                v = S->model.Jinv[r - 2][0] * t[0].g[c] + S->model.Jinv[r - 2][1] * t[1].g[c];
            }
            fp[S->np * r + lp] = v;
        }
    }
}

void ocp_eval_points(ocp_eval *E, const double *x)
{
    const ocp_nlp *nlp = E->nlp;
    for (int g = 0; g < nlp->n_seg; g++) {
        ocp_seg *S = &nlp->seg[g];
        segment_values(S, nlp, x);
        const dyn_model *m = &S->model;
        const dyn_contact *c = &S->contact;
        for (int p = 0; p < S->P; p++) {
            const double *z = x + S->x0 + OCP_NZ * p;
            dyn_tau_d d[2];
            for (int i = 0; i < 2; i++) {
                if (E->exact) {
                    d[i] =
                        (dyn_tau_d){.tau = dyn_contact_torque(c, z[OCP_VQ1 + i], z[OCP_VV1 + i])};
                } else {
                    dyn_contact_smooth(c, &E->smooth, z[OCP_VQ1 + i], z[OCP_VV1 + i], &d[i]);
                }
            }
            double *f = S->f + 4 * p, *fz = S->fz + 24 * p, *tq = S->tq + 6 * p;
            const double tau[2] = {d[0].tau, d[1].tau}, tau_q[2] = {d[0].tau_q, d[1].tau_q},
                         tau_v[2] = {d[0].tau_v, d[1].tau_v};
            double f_x[4][4], f_u[4][2];
            const double *u = z + OCP_VU1, u_hip[2] = {u[0], -u[0]};
            int hip = S->prob->actuation == DYN_ACT_HIP;
            dyn_model_field(m, z, tau, hip ? u_hip : u, f);
            dyn_model_field_jac(m, tau_q, tau_v, f_x, f_u);
            for (int r = 0; r < 4; r++) {
                for (int k = 0; k < 4; k++)
                    fz[6 * r + k] = f_x[r][k];
                /* f_u B: for hip the motor's column, u2 (fixed at 0) acts nowhere. */
                fz[6 * r + OCP_VU1] = hip ? f_u[r][0] - f_u[r][1] : f_u[r][0];
                fz[6 * r + OCP_VU2] = hip ? 0.0 : f_u[r][1];
            }
            for (int i = 0; i < 2; i++) {
                tq[3 * i + 0] = d[i].tau_qq;
                tq[3 * i + 1] = d[i].tau_qv;
                tq[3 * i + 2] = d[i].tau_vv;
            }
            if (E->exact || S->np == 1)
                continue;
            if (S->has_contact)
                for (int i = 0; i < 2; i++)
                    dyn_contact_smooth_param(c, &E->smooth, z[OCP_VQ1 + i], z[OCP_VV1 + i],
                                             &S->tp[2 * p + i]);
            point_param_field(S, nlp, p, z);
        }
    }
}

void ocp_defects(ocp_eval *E, const double *x, int new_x, double *g)
{
    const ocp_nlp *nlp = E->nlp;
    if (new_x || !E->points_valid)
        ocp_eval_points(E, x);
    E->points_valid = 1;
    for (int s = 0; s < nlp->n_seg; s++) {
        const ocp_seg *S = &nlp->seg[s];
        double h = S->h;
        const double *xs = x + S->x0;
        for (int bi = 0; bi < S->n_blocks; bi++) {
            const ocp_block *b = &S->blocks[bi];
            for (int r = 0; r < 4; r++) {
                double v = 0.0;
                for (int si = 0; si < b->n; si++) {
                    const ocp_slot *sl = &b->s[si];
                    v += sl->a * xs[OCP_NZ * sl->point + r] + h * sl->b * S->f[4 * sl->point + r];
                }
                g[S->g0 + 4 * bi + r] = v;
            }
        }
    }
}

void ocp_problem_boundary(const ocp_problem *prob, double x0[4], double xN[4])
{
    /* SPEC 4: q(0) = (alpha, -alpha), q'(0) = 0, x(T/2) = S x(0). */
    double a = prob->contact->alpha;
    const double b0[4] = {a, -a, 0.0, 0.0};
    memcpy(x0, b0, sizeof b0);
    dyn_mirror(x0, xN);
}

/* The quasi-linear natural oscillation q = alpha z cos(w t), torque by inverse dynamics on
 * the robot at the parameters' guesses. */
void ocp_natural_guess(const ocp_nlp *nlp, const dyn_smoothing *s, double *x)
{
    for (int j = 0; j < nlp->n_par; j++) {
        const ocp_param *p = &nlp->par[j];
        x[nlp->ip0 + j] = fmin(fmax(p->guess, p->lo), p->hi) / p->scale;
    }
    for (int g = 0; g < nlp->n_seg; g++) {
        ocp_seg *S = &nlp->seg[g];
        segment_values(S, nlp, x);
        const ocp_problem *prob = S->prob;
        double T = nlp->par[S->par[0]].guess;
        double w = 2.0 * M_PI / T, a = prob->contact->alpha;
        double z[2] = {1.0, prob->mode[1] / prob->mode[0]};
        for (int p = 0; p < S->P; p++) {
            double t = 0.5 * T * p / (S->P - 1);
            double *zp = x + S->x0 + OCP_NZ * p, q[2], dq[2], ddq[2], tau[2];
            for (int i = 0; i < 2; i++) {
                q[i] = a * z[i] * cos(w * t);
                dq[i] = -a * z[i] * w * sin(w * t);
                ddq[i] = -w * w * q[i];
                dyn_tau_d d;
                dyn_contact_smooth(&S->contact, s, q[i], dq[i], &d);
                tau[i] = d.tau;
            }
            double u[2];
            dyn_model_inverse(&S->model, q, dq, ddq, tau, u);
            if (prob->actuation == DYN_ACT_HIP) {
                /* The motor torque closest to the inverse dynamics' (least squares). */
                u[0] = 0.5 * (u[0] - u[1]);
                u[1] = 0.0;
            }
            for (int i = 0; i < 2; i++) {
                zp[OCP_VQ1 + i] = q[i];
                zp[OCP_VV1 + i] = dq[i];
                zp[OCP_VU1 + i] = u[i];
            }
        }
    }
}
