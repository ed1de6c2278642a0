/* The Ipopt binding: bounds, the callbacks (structure from the layout, numbers from the
 * problem's evaluation) and the options of a stage. */
#include <IpStdCInterface.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ocp_mumps_lock.h"
#include "ocp_nlp_impl.h"

/* Ipopt evaluates g, its Jacobian and the Hessian at the same x: evaluate the points once
 * per new x. */
static void points_at(ocp_eval *E, const double *x, Bool new_x)
{
    if (new_x || !E->points_valid)
        ocp_eval_points(E, x);
    E->points_valid = 1;
}

/* The electrical energy per cycle of gait S, T sum_p w_p g_p (SPEC 10.2: w_p integrates
 * (2/T) int_0^{T/2}, the mirror step costs the same), with, when grad is not NULL, its
 * gradient (times `scale`) added into grad. */
static double electrical_energy(const ocp_eval *E, const ocp_seg *S, const double *x, double scale,
                                double *grad)
{
    const ocp_nlp *L = E->nlp;
    double T = ocp_period(L, (int)(S - L->seg), x), sum = 0.0;
    for (int p = 0; p < S->P; p++) {
        const double *z = x + S->x0 + OCP_NZ * p;
        double gz[OCP_NZ], hz[OCP_NZ][OCP_NZ];
        double g = ocp_electrical_point(S, z, E->smooth.sigma_p, gz, hz);
        sum += S->w_obj[p] * g;
        for (int i = 0; grad && i < OCP_NZ; i++)
            grad[S->x0 + OCP_NZ * p + i] += scale * T * S->w_obj[p] * gz[i];
    }
    if (grad)
        grad[L->ip0 + S->par[0]] += scale * L->par[S->par[0]].scale * sum;
    return T * sum;
}

static Bool cb_f(Index n, Number *x, Bool new_x, Number *obj, UserDataPtr ud)
{
    (void)n;
    ocp_eval *E = ud;
    if (new_x)
        E->points_valid = 0;
    double total = 0.0;
    if (E->nlp->objective == OCP_OBJECTIVE_ELECTRICAL) {
        for (int g = 0; g < E->nlp->n_seg; g++)
            total += E->nlp->seg[g].weight * electrical_energy(E, &E->nlp->seg[g], x, 0.0, NULL);
        *obj = total;
        return TRUE;
    }
    for (int g = 0; g < E->nlp->n_seg; g++) {
        const ocp_seg *S = &E->nlp->seg[g];
        double s = 0.0;
        for (int p = 0; p < S->P; p++) {
            const double *u = x + S->x0 + OCP_NZ * p + OCP_VU1;
            s += S->w_obj[p] * (u[0] * u[0] + u[1] * u[1]);
        }
        total += S->weight * s;
    }
    *obj = total;
    return TRUE;
}

static Bool cb_grad_f(Index n, Number *x, Bool new_x, Number *g, UserDataPtr ud)
{
    ocp_eval *E = ud;
    if (new_x)
        E->points_valid = 0;
    memset(g, 0, (size_t)n * sizeof *g);
    if (E->nlp->objective == OCP_OBJECTIVE_ELECTRICAL) {
        for (int s = 0; s < E->nlp->n_seg; s++)
            electrical_energy(E, &E->nlp->seg[s], x, E->nlp->seg[s].weight, g);
        return TRUE;
    }
    for (int s = 0; s < E->nlp->n_seg; s++) {
        const ocp_seg *S = &E->nlp->seg[s];
        for (int p = 0; p < S->P; p++)
            for (int i = 0; i < 2; i++) {
                int k = S->x0 + OCP_NZ * p + OCP_VU1 + i;
                g[k] = 2.0 * S->weight * S->w_obj[p] * x[k];
            }
    }
    return TRUE;
}

static Bool cb_g(Index n, Number *x, Bool new_x, Index m, Number *g, UserDataPtr ud)
{
    (void)n;
    (void)m;
    ocp_defects(ud, x, new_x, g);
    return TRUE;
}

static Bool cb_jac_g(Index n, Number *x, Bool new_x, Index m, Index nele, Index *iRow, Index *jCol,
                     Number *values, UserDataPtr ud)
{
    (void)n;
    (void)m;
    (void)nele;
    ocp_eval *E = ud;
    const ocp_nlp *L = E->nlp;
    if (!values) {
        for (int e = 0; e < L->nnz_jac; e++) {
            const ocp_jac_entry *j = &L->jac[e];
            const ocp_seg *S = &L->seg[j->seg];
            iRow[e] = S->g0 + 4 * j->blk + j->r;
            jCol[e] = j->col >= OCP_NZ
                          ? L->ip0 + S->par[j->col - OCP_NZ]
                          : S->x0 + OCP_NZ * S->blocks[j->blk].s[j->slot_i].point + j->col;
        }
        return TRUE;
    }
    points_at(E, x, new_x);
    for (int sg = 0, e = 0; sg < L->n_seg; sg++) {
        const ocp_seg *S = &L->seg[sg];
        double h = S->h, dh = L->par[S->par[0]].scale / (2.0 * L->N);
        for (; e < S->jac_end; e++) {
            const ocp_jac_entry *j = &L->jac[e];
            const ocp_block *b = &S->blocks[j->blk];
            if (j->col >= OCP_NZ) {
                int lp = j->col - OCP_NZ;
                double v = 0.0;
                /* d/dT of h sum b f, or h sum b df/dp. */
                if (lp == 0) {
                    for (int si = 0; si < b->n; si++)
                        v += b->s[si].b * S->f[4 * b->s[si].point + j->r];
                    values[e] = dh * v;
                } else {
                    for (int si = 0; si < b->n; si++)
                        v += b->s[si].b * S->fp[4 * S->np * b->s[si].point + S->np * j->r + lp];
                    values[e] = h * L->par[S->par[lp]].scale * v;
                }
                continue;
            }
            const ocp_slot *s = &b->s[j->slot_i];
            double v = h * s->b * S->fz[24 * s->point + 6 * j->r + j->col];
            if (j->col == j->r)
                v += s->a;
            values[e] = v;
        }
    }
    return TRUE;
}

/* nu_k = sum_i mu_{2+i} (J^-1)_ik: the multipliers seen by leg k's contact torque. */
static double leg_weight(const ocp_seg *S, const double *mu, int k)
{
    return mu[2] * S->model.Jinv[0][k] + mu[3] * S->model.Jinv[1][k];
}

/* mu . d2 f/(dp dz_lc) at point p for the free parameter lp of gait S. */
static double param_point_curvature(const ocp_nlp *L, const ocp_seg *S, int p, int lp, int lc)
{
    const double *mu = S->mu_acc + 4 * p;
    int key = L->par[S->par[lp]].key, k = lc & 1, is_v = lc >= OCP_VV1;
    if (key == OCP_KEY_LEG_STIFFNESS)
        return is_v ? 0.0 : -leg_weight(S, mu, k);
    if (key == OCP_KEY_HIP_STIFFNESS)
        return is_v ? 0.0 : -(leg_weight(S, mu, k) - leg_weight(S, mu, 1 - k));
    int c = key == OCP_KEY_F_W ? DYN_TP_F : key == OCP_KEY_GAMMA ? DYN_TP_GAMMA : DYN_TP_DELTA;
    return leg_weight(S, mu, k) * S->tp[2 * p + k].H[is_v ? DYN_TP_V : DYN_TP_Q][c];
}

/* sum over gaits and points of h mu . d2 f/(dp_a dp_b), scaled (contact parameters only). */
static double param_param_curvature(const ocp_nlp *L, int ga, int gb)
{
    double total = 0.0;
    for (int s = 0; s < L->n_seg; s++) {
        const ocp_seg *S = &L->seg[s];
        int la = -1, lb = -1;
        for (int lp = 1; lp < S->np; lp++) {
            if (S->par[lp] == ga)
                la = lp;
            if (S->par[lp] == gb)
                lb = lp;
        }
        if (la < 0 || lb < 0)
            continue;
        int ka = L->par[ga].key, kb = L->par[gb].key;
        int ca = ka == OCP_KEY_F_W ? DYN_TP_F : ka == OCP_KEY_GAMMA ? DYN_TP_GAMMA : DYN_TP_DELTA;
        int cb = kb == OCP_KEY_F_W ? DYN_TP_F : kb == OCP_KEY_GAMMA ? DYN_TP_GAMMA : DYN_TP_DELTA;
        double v = 0.0;
        for (int p = 0; p < S->P; p++) {
            const double *mu = S->mu_acc + 4 * p;
            for (int k = 0; k < 2; k++)
                v += leg_weight(S, mu, k) * S->tp[2 * p + k].H[ca][cb];
        }
        total += S->h * v;
    }
    return total * L->par[ga].scale * L->par[gb].scale;
}

/* Adds obj_factor times the Hessian of the electrical energy T sum_p w_p g_p: within a point
 * T w_p d2 g_p, between T and a point w_p dg_p (times T's scale); T itself enters linearly.
 * A gait's entries of one point come together (ocp_layout.c). */
static void electrical_curvature(const ocp_eval *E, const double *x, double obj_factor,
                                 double *values)
{
    const ocp_nlp *L = E->nlp;
    for (int sg = 0, e = 0; sg < L->n_seg; sg++) {
        const ocp_seg *S = &L->seg[sg];
        double T = ocp_period(L, sg, x), sT = L->par[S->par[0]].scale;
        double gz[OCP_NZ], hz[OCP_NZ][OCP_NZ];
        int at = -1;
        for (; e < S->hess_end; e++) {
            const ocp_hess_entry *he = &L->hess[e];
            int zz = he->kind == OCP_H_ZZ || he->kind == OCP_H_OBJ;
            if (!zz && !(he->kind == OCP_H_PZ && he->lp == 0))
                continue;
            if (he->point != at) {
                ocp_electrical_point(S, x + S->x0 + OCP_NZ * he->point, E->smooth.sigma_p, gz, hz);
                at = he->point;
            }
            double w = obj_factor * S->weight * S->w_obj[he->point];
            values[e] += zz ? w * T * hz[he->lr][he->lc] : w * sT * gz[he->lc];
        }
    }
}

/* The Hessian's sparsity pattern, entry by entry from the layout (ocp_layout.c). */
static void hessian_structure(const ocp_nlp *L, Index *iRow, Index *jCol)
{
    for (int e = 0; e < L->nnz_hess; e++) {
        const ocp_hess_entry *h = &L->hess[e];
        const ocp_seg *S = &L->seg[h->seg];
        switch (h->kind) {
        case OCP_H_ZZ:
        case OCP_H_OBJ:
            iRow[e] = S->x0 + OCP_NZ * h->point + h->lr;
            jCol[e] = S->x0 + OCP_NZ * h->point + h->lc;
            break;
        case OCP_H_PZ:
            iRow[e] = L->ip0 + S->par[h->lp];
            jCol[e] = S->x0 + OCP_NZ * h->point + h->lc;
            break;
        case OCP_H_PT:
            iRow[e] = L->ip0 + S->par[h->lp];
            jCol[e] = L->ip0 + S->par[0];
            break;
        case OCP_H_PP:
            iRow[e] = L->ip0 + h->gp;
            jCol[e] = L->ip0 + h->gq;
            break;
        }
    }
}

/* mu_acc[p][r] = sum over the blocks that use f(z_p) of lambda_{b,r} b. */
static void accumulate_multipliers(const ocp_nlp *L, const Number *lambda)
{
    for (int s = 0; s < L->n_seg; s++) {
        ocp_seg *S = &L->seg[s];
        memset(S->mu_acc, 0, (size_t)S->P * 4 * sizeof *S->mu_acc);
        for (int bi = 0; bi < S->n_blocks; bi++) {
            const ocp_block *b = &S->blocks[bi];
            for (int si = 0; si < b->n; si++)
                for (int r = 0; r < 4; r++)
                    S->mu_acc[4 * b->s[si].point + r] += lambda[S->g0 + 4 * bi + r] * b->s[si].b;
        }
    }
}

/* The Hessian entries e .. S->hess_end-1 of gait S (its points and its parameters), from
 * the accumulated multipliers; h the step, dh its derivative in the scaled period. */
static void gait_hessian(const ocp_nlp *L, const ocp_seg *S, int e, double obj_factor,
                         Number *values)
{
    double h = S->h, dh = L->par[S->par[0]].scale / (2.0 * L->N);
    for (; e < S->hess_end; e++) {
        const ocp_hess_entry *he = &L->hess[e];
        const double *mu = S->mu_acc + 4 * he->point;
        if (he->kind == OCP_H_ZZ && he->lr < OCP_VU1) {
            /* Only tau_k(q_k, v_k) is nonlinear: d2 f_{2+i} = Jinv_ik d2 tau_k. */
            int k = he->lc >= OCP_VV1 ? he->lc - OCP_VV1 : he->lc - OCP_VQ1;
            int which = he->lr < OCP_VV1 ? 0 : (he->lc < OCP_VV1 ? 1 : 2);
            double t2 = S->tq[6 * he->point + 3 * k + which];
            values[e] = h * t2 * (mu[2] * S->model.Jinv[0][k] + mu[3] * S->model.Jinv[1][k]);
        } else if (he->kind == OCP_H_ZZ || he->kind == OCP_H_OBJ) {
            /* The objective's curvature; the electrical one is added below. */
            values[e] = L->objective == OCP_OBJECTIVE_ELECTRICAL
                            ? 0.0
                            : obj_factor * 2.0 * S->weight * S->w_obj[he->point];
        } else if (he->kind == OCP_H_PZ && he->lp == 0) {
            const double *fz = S->fz + 24 * he->point;
            double v = 0.0;
            for (int r = 0; r < 4; r++)
                v += mu[r] * fz[6 * r + he->lc];
            values[e] = dh * v;
        } else if (he->kind == OCP_H_PZ) {
            values[e] = h * L->par[S->par[he->lp]].scale *
                        param_point_curvature(L, S, he->point, he->lp, he->lc);
        } else {
            double v = 0.0;
            for (int p = 0; p < S->P; p++)
                for (int r = 2; r < 4; r++)
                    v += S->mu_acc[4 * p + r] * S->fp[4 * S->np * p + S->np * r + he->lp];
            values[e] = dh * L->par[S->par[he->lp]].scale * v;
        }
    }
}

static Bool cb_h(Index n, Number *x, Bool new_x, Number obj_factor, Index m, Number *lambda,
                 Bool new_lambda, Index nele, Index *iRow, Index *jCol, Number *values,
                 UserDataPtr ud)
{
    (void)n;
    (void)m;
    (void)nele;
    (void)new_lambda;
    ocp_eval *E = ud;
    const ocp_nlp *L = E->nlp;
    if (!values) {
        hessian_structure(L, iRow, jCol);
        return TRUE;
    }
    points_at(E, x, new_x);
    accumulate_multipliers(L, lambda);
    /* A gait's entries come together, the gaits in order, then the shared parameters'. */
    int e = 0;
    for (int sg = 0; sg < L->n_seg; sg++) {
        gait_hessian(L, &L->seg[sg], e, obj_factor, values);
        e = L->seg[sg].hess_end;
    }
    for (; e < L->nnz_hess; e++)
        values[e] = param_param_curvature(L, L->hess[e].gp, L->hess[e].gq);
    if (L->objective == OCP_OBJECTIVE_ELECTRICAL)
        electrical_curvature(E, x, obj_factor, values);
    return TRUE;
}

static Bool cb_iter(Index alg_mod, Index iter_count, Number obj_value, Number inf_pr, Number inf_du,
                    Number mu, Number d_norm, Number regularization_size, Number alpha_du,
                    Number alpha_pr, Index ls_trials, UserDataPtr ud)
{
    (void)alg_mod;
    (void)obj_value;
    (void)inf_pr;
    (void)inf_du;
    (void)mu;
    (void)d_norm;
    (void)regularization_size;
    (void)alpha_du;
    (void)alpha_pr;
    (void)ls_trials;
    ocp_eval *E = ud;
    E->last_iter = iter_count;
    if (E->opt && E->opt->progress && E->opt->progress_ms > 0.0) {
        double now = ocp_clock_ms();
        if (now >= E->next_ms) {
            E->opt->progress(E->opt->progress_ctx, E->stage, E->opt->n_stages, iter_count,
                             now - E->t0_ms);
            E->next_ms = now + E->opt->progress_ms;
        }
    }
    int halt = ocp_halt_code(E->stop, E->deadline_ms);
    if (halt)
        E->halted = halt;
    return E->halted ? FALSE : TRUE;
}

/* The NLP in units of the gait: each gait's angles divided by its alpha, velocities by
 * alpha omega (omega_ql), torques by the torque alpha j omega^2 that moves the legs at that
 * amplitude (j the mean of J's diagonal), each defect by the scale of the state it constrains,
 * the objective by alpha^2 (its weighted mean over the gaits). Without contact the problem is
 * then the same at every amplitude, and Ipopt's tolerances are relative to the gait; the
 * parameter block has its own scale (ocp_param). */
/* The callbacks with plain types (ocp_reopt_nlp). */
int ocp_ipopt_eval_f(void *ud, const double *x, int new_x, double *obj)
{
    return cb_f(0, (Number *)x, new_x, obj, ud);
}

int ocp_ipopt_eval_grad_f(void *ud, const double *x, int new_x, double *grad)
{
    return cb_grad_f(((ocp_eval *)ud)->nlp->n, (Number *)x, new_x, grad, ud);
}

int ocp_ipopt_eval_g(void *ud, const double *x, int new_x, double *g)
{
    return cb_g(0, (Number *)x, new_x, 0, g, ud);
}

int ocp_ipopt_eval_jac_g(void *ud, const double *x, int new_x, int *iRow, int *jCol, double *values)
{
    return cb_jac_g(0, (Number *)x, new_x, 0, 0, iRow, jCol, values, ud);
}

int ocp_ipopt_eval_h(void *ud, const double *x, int new_x, double obj_factor, const double *lambda,
                     int new_lambda, int *iRow, int *jCol, double *values)
{
    return cb_h(0, (Number *)x, new_x, obj_factor, 0, (Number *)lambda, new_lambda, 0, iRow, jCol,
                values, ud);
}

int ocp_ipopt_iteration(void *ud, int iter)
{
    return cb_iter(0, iter, 0, 0, 0, 0, 0, 0, 0, 0, 0, ud);
}

void ocp_ipopt_scaling(const ocp_nlp *L, double *obj_scale, double *xs, double *gs)
{
    double wa2 = 0.0, w = 0.0;
    for (int s = 0; s < L->n_seg; s++) {
        const ocp_seg *S = &L->seg[s];
        const dyn_model *md = S->prob->model;
        double a = S->prob->contact->alpha, om = S->prob->omega_guess;
        double j = 0.5 * (md->J[0][0] + md->J[1][1]);
        const double sc[OCP_NZ] = {a, a, a * om, a * om, a * j * om * om, a * j * om * om};
        for (int p = 0; p < S->P; p++)
            for (int i = 0; i < OCP_NZ; i++)
                xs[S->x0 + OCP_NZ * p + i] = 1.0 / sc[i];
        for (int i = 0; i < 4 * S->n_blocks; i++)
            gs[S->g0 + i] = 1.0 / sc[i % 4];
        wa2 += S->weight * a * a;
        w += S->weight;
    }
    for (int j = 0; j < L->n_par; j++)
        xs[L->ip0 + j] = 1.0;
    *obj_scale = w / wa2;
}

static int gait_scaling(const ocp_nlp *L, IpoptProblem ip)
{
    double *xs = malloc((size_t)L->n * sizeof *xs), *gs = malloc((size_t)L->m * sizeof *gs);
    int st = -1;
    if (xs && gs) {
        double obj;
        ocp_ipopt_scaling(L, &obj, xs, gs);
        st = SetIpoptProblemScaling(ip, obj, xs, gs) ? 0 : -1;
    }
    free(xs);
    free(gs);
    return st;
}

void ocp_ipopt_bounds(const ocp_nlp *L, double u_max, double *xl, double *xu)
{
    for (int s = 0; s < L->n_seg; s++) {
        const ocp_seg *S = &L->seg[s];
        double *sl = xl + S->x0, *su = xu + S->x0;
        for (int p = 0; p < S->P; p++) {
            for (int i = 0; i < 2; i++) {
                sl[OCP_NZ * p + OCP_VQ1 + i] = -M_PI / 2;
                su[OCP_NZ * p + OCP_VQ1 + i] = M_PI / 2;
                sl[OCP_NZ * p + OCP_VV1 + i] = -1e20;
                su[OCP_NZ * p + OCP_VV1 + i] = 1e20;
                /* A hip motor's second control is fixed at 0 (ocp_problem). */
                int none = i == 1 && S->prob->actuation == DYN_ACT_HIP;
                sl[OCP_NZ * p + OCP_VU1 + i] = none ? 0.0 : -u_max;
                su[OCP_NZ * p + OCP_VU1 + i] = none ? 0.0 : u_max;
            }
        }
        double x0[4], xN[4];
        ocp_problem_boundary(S->prob, x0, xN);
        for (int r = 0; r < 4; r++) {
            sl[r] = su[r] = x0[r];
            sl[OCP_NZ * (S->P - 1) + r] = su[OCP_NZ * (S->P - 1) + r] = xN[r];
        }
    }
    for (int j = 0; j < L->n_par; j++) {
        xl[L->ip0 + j] = L->par[j].lo / L->par[j].scale;
        xu[L->ip0 + j] = L->par[j].hi / L->par[j].scale;
    }
}

void *ocp_ipopt_create(const ocp_nlp *L, double u_max)
{
    double *xl = malloc((size_t)L->n * sizeof *xl), *xu = malloc((size_t)L->n * sizeof *xu);
    double *gl = calloc((size_t)L->m, sizeof *gl), *gu = calloc((size_t)L->m, sizeof *gu);
    IpoptProblem ip = NULL;
    if (xl && xu && gl && gu) {
        ocp_ipopt_bounds(L, u_max, xl, xu);
        ip = CreateIpoptProblem(L->n, xl, xu, L->m, gl, gu, L->nnz_jac, L->nnz_hess, 0, cb_f, cb_g,
                                cb_grad_f, cb_jac_g, cb_h);
    }
    free(xl);
    free(xu);
    free(gl);
    free(gu);
    if (ip && gait_scaling(L, ip)) {
        FreeIpoptProblem(ip);
        ip = NULL;
    }
    if (ip)
        SetIntermediateCallback(ip, cb_iter);
    return ip;
}

void ocp_ipopt_set_options(const ocp_ipopt_setter *ip, const ocp_options *o, int stage,
                           int max_iter)
{
    /* Only these options count: Ipopt would otherwise read ./ipopt.opt wherever the tool
     * is run (IpoptSolve initialises from option_file_name). */
    ip->str(ip->h, "option_file_name", "");
    ip->num(ip->h, "tol", o->tol);
    ip->integer(ip->h, "max_iter", max_iter);
    ip->integer(ip->h, "print_level", o->print_level);
    ip->str(ip->h, "sb", "yes");
    ip->str(ip->h, "mu_strategy", "adaptive");
    /* gait_scaling: tol and acceptable_tol then hold on the problem in units of the gait;
     * the absolute checks on the unscaled one (constr_viol_tol 1e-4, dual_inf_tol 1,
     * compl_inf_tol 1e-4) are looser than those at every amplitude the config allows. */
    ip->str(ip->h, "nlp_scaling_method", "user-scaling");
    /* The least-squares multiplier estimate costs a factorization as large as an
     * iteration's and did not reduce the iteration count on any gait measured. */
    ip->num(ip->h, "constr_mult_init_max", 0.0);
    /* MUMPS does most of the work (7 factorisations, 2 analyses and 12 solves of the KKT
     * matrix per gait at N = 100). Measured on the nominal walking gait by
     * instruction counts (callgrind; wall times on this machine vary by 30 %), from
     * Ipopt's defaults: a workspace of 10 % over MUMPS' estimate instead of 1000 % (mostly
     * page faults at this size) and QAMD ordering, -11 %; no iterative refinement unless
     * the residual asks for it, -12 %; no MC64 permutation or scaling (the KKT matrix is
     * well scaled: the optimum and iterations are unchanged), -5 %; Mehrotra's probing
     * for the barrier parameter, -3 %. Ipopt grows the workspace if MUMPS needs more. */
    ip->integer(ip->h, "mumps_mem_percent", 10);
    ip->integer(ip->h, "mumps_pivot_order", 6);
    ip->integer(ip->h, "mumps_permuting_scaling", 0);
    ip->integer(ip->h, "mumps_scaling", 0);
    ip->integer(ip->h, "min_refinement_steps", 0);
    ip->str(ip->h, "mu_oracle", "probing");
    ip->str(ip->h, "hessian_approximation",
            o->hessian == OCP_HESSIAN_EXACT ? "exact" : "limited-memory");
    if (o->ipopt_output_file) {
        ip->str(ip->h, "output_file", o->ipopt_output_file);
        ip->integer(ip->h, "file_print_level", 5);
    }
    if (o->derivative_test && stage == 0) {
        ip->str(ip->h, "derivative_test", "second-order");
        ip->num(ip->h, "derivative_test_tol", 1e-4);
        ip->num(ip->h, "point_perturbation_radius", 0.0);
    }
    if (stage > 0) {
        ip->str(ip->h, "warm_start_init_point", "yes");
        ip->num(ip->h, "warm_start_bound_push", 1e-9);
        ip->num(ip->h, "warm_start_bound_frac", 1e-9);
        ip->num(ip->h, "warm_start_slack_bound_push", 1e-9);
        ip->num(ip->h, "warm_start_slack_bound_frac", 1e-9);
        ip->num(ip->h, "warm_start_mult_bound_push", 1e-9);
        ip->str(ip->h, "mu_strategy", "monotone");
        /* The start is a solved problem next to this one: its barrier is already spent,
         * and restarting at 1e-6 only costs the iterations that bring it back down
         * (one per stage at the default schedule, one in seven along a sweep). */
        ip->num(ip->h, "mu_init", 1e-9);
    }
}

static void c_num(void *h, const char *k, double v)
{
    AddIpoptNumOption(h, (char *)k, v);
}

static void c_int(void *h, const char *k, int v)
{
    AddIpoptIntOption(h, (char *)k, v);
}

static void c_str(void *h, const char *k, const char *v)
{
    AddIpoptStrOption(h, (char *)k, (char *)v);
}

void ocp_ipopt_options(void *ip, const ocp_options *o, int stage, int max_iter)
{
    const ocp_ipopt_setter set = {.h = ip, .num = c_num, .integer = c_int, .str = c_str};
    ocp_ipopt_set_options(&set, o, stage, max_iter);
}

void ocp_ipopt_set_tol(void *ip, double tol)
{
    AddIpoptNumOption(ip, "tol", tol);
}

int ocp_ipopt_solve(void *ip, ocp_eval *E, double *x, double *g, double *obj, double *lambda,
                    double *z_L, double *z_U)
{
    E->last_iter = 0;
    E->points_valid = 0;
    ocp_mumps_enter();
    int st = IpoptSolve(ip, x, g, obj, lambda, z_L, z_U, E);
    ocp_mumps_leave();
    return st;
}

void ocp_ipopt_free(void *ip)
{
    ocp_mumps_enter();
    FreeIpoptProblem(ip);
    ocp_mumps_leave();
}

int ocp_ipopt_solved(int s)
{
    return s == Solve_Succeeded || s == Solved_To_Acceptable_Level;
}

const char *ocp_ipopt_status_name(int s)
{
    switch (s) {
    case Solve_Succeeded:
        return "Solve_Succeeded";
    case Solved_To_Acceptable_Level:
        return "Solved_To_Acceptable_Level";
    case Infeasible_Problem_Detected:
        return "Infeasible_Problem_Detected";
    case Search_Direction_Becomes_Too_Small:
        return "Search_Direction_Becomes_Too_Small";
    case Diverging_Iterates:
        return "Diverging_Iterates";
    case User_Requested_Stop:
        return "User_Requested_Stop";
    case Feasible_Point_Found:
        return "Feasible_Point_Found";
    case Maximum_Iterations_Exceeded:
        return "Maximum_Iterations_Exceeded";
    case Restoration_Failed:
        return "Restoration_Failed";
    case Error_In_Step_Computation:
        return "Error_In_Step_Computation";
    case Maximum_CpuTime_Exceeded:
        return "Maximum_CpuTime_Exceeded";
    case Not_Enough_Degrees_Of_Freedom:
        return "Not_Enough_Degrees_Of_Freedom";
    case Invalid_Problem_Definition:
        return "Invalid_Problem_Definition";
    case Invalid_Option:
        return "Invalid_Option";
    case Invalid_Number_Detected:
        return "Invalid_Number_Detected";
    default:
        return "Internal_Error";
    }
}
