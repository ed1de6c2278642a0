#include "ocp_solve.h"

#include <IpStdCInterface.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif

/* ---- Layout: variables, defect blocks and sparsity, built once per problem size. ---- */

enum { NZ = 6 }; /* per collocation point: q1, q2, v1, v2, u1, u2 */
enum { VQ1, VQ2, VV1, VV2, VU1, VU2 };

/* One collocation point's part in a defect block: c = sum a x_p + h sum b f(z_p). */
typedef struct {
    int point;
    double a; /* coefficient of the point's state in the linear part */
    double b; /* coefficient of h f(z_p) */
} slot;

typedef struct {
    slot s[3];
    int n;
} block;

/* A Jacobian entry: row of a block, local column of a point (or the period). */
typedef struct {
    int blk, r, slot_i, col; /* col 0..5 a point variable, NZ for T */
} jac_entry;

/* A Hessian entry at one point: (local row, local col), or (T, local col). */
typedef struct {
    int point, lr, lc, with_T;
} hess_entry;

typedef struct {
    int N, P, n, m, iT;
    ocp_method method;
    block *blocks;
    int n_blocks;
    double *w_obj; /* objective weight of |u_p|^2 */
    jac_entry *jac;
    int nnz_jac;
    hess_entry *hess;
    int nnz_hess;
} layout;

static int point_var(int p, int c)
{
    return NZ * p + c;
}

static void add_slot(block *b, int p, double a, double bf)
{
    b->s[b->n++] = (slot){.point = p, .a = a, .b = bf};
}

static void layout_free(layout *L)
{
    free(L->blocks);
    free(L->w_obj);
    free(L->jac);
    free(L->hess);
    memset(L, 0, sizeof *L);
}

static int layout_build(layout *L, int N, ocp_method method)
{
    memset(L, 0, sizeof *L);
    L->N = N;
    L->method = method;
    L->P = method == OCP_HERMITE_SIMPSON ? 2 * N + 1 : N + 1;
    L->iT = NZ * L->P;
    L->n = L->iT + 1;
    L->n_blocks = method == OCP_HERMITE_SIMPSON ? 2 * N : N;
    L->m = 4 * L->n_blocks;
    L->blocks = calloc((size_t)L->n_blocks, sizeof *L->blocks);
    L->w_obj = calloc((size_t)L->P, sizeof *L->w_obj);
    if (!L->blocks || !L->w_obj)
        return -1;
    /* Objective (2/T) int_0^{T/2} |u|^2 dt by the method's quadrature, h = T/(2N): the
     * weights do not depend on T. */
    for (int k = 0; k < N; k++) {
        if (method == OCP_HERMITE_SIMPSON) {
            int p0 = 2 * k, pm = p0 + 1, p1 = p0 + 2;
            /* Separated Hermite-Simpson (Kelly 2017, eqs. 4.x). */
            block *mid = &L->blocks[2 * k], *simp = &L->blocks[2 * k + 1];
            add_slot(mid, pm, 1.0, 0.0);
            add_slot(mid, p0, -0.5, -1.0 / 8.0);
            add_slot(mid, p1, -0.5, 1.0 / 8.0);
            add_slot(simp, p0, -1.0, -1.0 / 6.0);
            add_slot(simp, pm, 0.0, -4.0 / 6.0);
            add_slot(simp, p1, 1.0, -1.0 / 6.0);
            L->w_obj[p0] += 1.0 / (6.0 * N);
            L->w_obj[pm] += 4.0 / (6.0 * N);
            L->w_obj[p1] += 1.0 / (6.0 * N);
        } else {
            block *b = &L->blocks[k];
            add_slot(b, k, -1.0, -0.5);
            add_slot(b, k + 1, 1.0, -0.5);
            L->w_obj[k] += 1.0 / (2.0 * N);
            L->w_obj[k + 1] += 1.0 / (2.0 * N);
        }
    }
    /* Jacobian pattern. Rows 0, 1 (q' = v): the state q_r and, through f, v_r. Rows 2, 3
     * (v' = f): through f every variable of the point (J^-1 mixes the legs). */
    int cap = L->n_blocks * (3 * 4 * NZ + 4);
    L->jac = malloc((size_t)cap * sizeof *L->jac);
    if (!L->jac)
        return -1;
    int e = 0;
    for (int bi = 0; bi < L->n_blocks; bi++) {
        const block *b = &L->blocks[bi];
        for (int r = 0; r < 4; r++) {
            for (int si = 0; si < b->n; si++) {
                const slot *s = &b->s[si];
                int has_f = s->b != 0.0;
                if (r < 2) {
                    if (s->a != 0.0)
                        L->jac[e++] = (jac_entry){bi, r, si, r};
                    if (has_f)
                        L->jac[e++] = (jac_entry){bi, r, si, VV1 + r};
                } else if (has_f) {
                    for (int c = 0; c < NZ; c++)
                        L->jac[e++] = (jac_entry){bi, r, si, c};
                } else if (s->a != 0.0) {
                    L->jac[e++] = (jac_entry){bi, r, si, r};
                }
            }
            L->jac[e++] = (jac_entry){bi, r, -1, NZ};
        }
    }
    L->nnz_jac = e;
    /* Hessian pattern (lower triangle): per leg (q,q), (v,q), (v,v); (u,u) from the
     * objective; the period row couples to every variable through h = T / (2N). */
    L->hess = malloc((size_t)L->P * 14 * sizeof *L->hess);
    if (!L->hess)
        return -1;
    e = 0;
    for (int p = 0; p < L->P; p++) {
        for (int i = 0; i < 2; i++) {
            L->hess[e++] = (hess_entry){p, VQ1 + i, VQ1 + i, 0};
            L->hess[e++] = (hess_entry){p, VV1 + i, VQ1 + i, 0};
            L->hess[e++] = (hess_entry){p, VV1 + i, VV1 + i, 0};
        }
        L->hess[e++] = (hess_entry){p, VU1, VU1, 0};
        L->hess[e++] = (hess_entry){p, VU2, VU2, 0};
        for (int c = 0; c < NZ; c++)
            L->hess[e++] = (hess_entry){p, -1, c, 1};
    }
    L->nnz_hess = e;
    return 0;
}

/* ---- Dynamics at the points: f, its Jacobian and the contact's second derivatives. ---- */

typedef struct {
    const ocp_problem *prob;
    const layout *L;
    dyn_smoothing smooth;
    int exact;        /* 1: exact contact (2), for the defect report */
    double fixed_T;   /* > 0: the period is a parameter */
    double *f;        /* P x 4 */
    double *fz;       /* P x 4 x 6 */
    double *tq;       /* P x 2 x 3: tau_qq, tau_qv, tau_vv per leg */
    double *mu_acc;   /* P x 4: multiplier sums for the Hessian */
    int points_valid; /* f, fz, tq hold the values at the current x */
    int last_iter;
} eval_ctx;

static void eval_points(eval_ctx *E, const double *x)
{
    const dyn_model *m = E->prob->model;
    const dyn_contact *c = E->prob->contact;
    for (int p = 0; p < E->L->P; p++) {
        const double *z = x + NZ * p;
        dyn_tau_d d[2];
        for (int i = 0; i < 2; i++) {
            if (E->exact) {
                d[i] = (dyn_tau_d){.tau = dyn_contact_torque(c, z[VQ1 + i], z[VV1 + i])};
            } else {
                dyn_contact_smooth(c, &E->smooth, z[VQ1 + i], z[VV1 + i], &d[i]);
            }
        }
        double *f = E->f + 4 * p, *fz = E->fz + 24 * p, *tq = E->tq + 6 * p;
        const double tau[2] = {d[0].tau, d[1].tau}, tau_q[2] = {d[0].tau_q, d[1].tau_q},
                     tau_v[2] = {d[0].tau_v, d[1].tau_v};
        double f_x[4][4], f_u[4][2];
        dyn_model_field(m, z, tau, z + VU1, f);
        dyn_model_field_jac(m, tau_q, tau_v, f_x, f_u);
        for (int r = 0; r < 4; r++) {
            for (int k = 0; k < 4; k++)
                fz[6 * r + k] = f_x[r][k];
            fz[6 * r + VU1] = f_u[r][0];
            fz[6 * r + VU2] = f_u[r][1];
        }
        for (int i = 0; i < 2; i++) {
            tq[3 * i + 0] = d[i].tau_qq;
            tq[3 * i + 1] = d[i].tau_qv;
            tq[3 * i + 2] = d[i].tau_vv;
        }
    }
}

/* Ipopt evaluates g, its Jacobian and the Hessian at the same x: evaluate the points once
 * per new x. */
static void points_at(eval_ctx *E, const double *x, Bool new_x)
{
    if (new_x || !E->points_valid)
        eval_points(E, x);
    E->points_valid = 1;
}

static double period_of(const eval_ctx *E, const double *x)
{
    return E->fixed_T > 0.0 ? E->fixed_T : x[E->L->iT];
}

/* ---- Ipopt callbacks: structure was laid out above; these only fill numbers. ---- */

static Bool cb_f(Index n, Number *x, Bool new_x, Number *obj, UserDataPtr ud)
{
    (void)n;
    eval_ctx *E = ud;
    if (new_x)
        E->points_valid = 0;
    double s = 0.0;
    for (int p = 0; p < E->L->P; p++) {
        const double *u = x + NZ * p + VU1;
        s += E->L->w_obj[p] * (u[0] * u[0] + u[1] * u[1]);
    }
    *obj = s;
    return TRUE;
}

static Bool cb_grad_f(Index n, Number *x, Bool new_x, Number *g, UserDataPtr ud)
{
    eval_ctx *E = ud;
    if (new_x)
        E->points_valid = 0;
    memset(g, 0, (size_t)n * sizeof *g);
    for (int p = 0; p < E->L->P; p++)
        for (int i = 0; i < 2; i++)
            g[NZ * p + VU1 + i] = 2.0 * E->L->w_obj[p] * x[NZ * p + VU1 + i];
    return TRUE;
}

static void defects(eval_ctx *E, const double *x, Bool new_x, double *g)
{
    const layout *L = E->L;
    double h = period_of(E, x) / (2.0 * L->N);
    points_at(E, x, new_x);
    for (int bi = 0; bi < L->n_blocks; bi++) {
        const block *b = &L->blocks[bi];
        for (int r = 0; r < 4; r++) {
            double v = 0.0;
            for (int si = 0; si < b->n; si++) {
                const slot *s = &b->s[si];
                v += s->a * x[NZ * s->point + r] + h * s->b * E->f[4 * s->point + r];
            }
            g[4 * bi + r] = v;
        }
    }
}

static Bool cb_g(Index n, Number *x, Bool new_x, Index m, Number *g, UserDataPtr ud)
{
    (void)n;
    (void)m;
    defects(ud, x, new_x, g);
    return TRUE;
}

static Bool cb_jac_g(Index n, Number *x, Bool new_x, Index m, Index nele, Index *iRow, Index *jCol,
                     Number *values, UserDataPtr ud)
{
    (void)n;
    (void)m;
    (void)nele;
    eval_ctx *E = ud;
    const layout *L = E->L;
    if (!values) {
        for (int e = 0; e < L->nnz_jac; e++) {
            const jac_entry *j = &L->jac[e];
            iRow[e] = 4 * j->blk + j->r;
            jCol[e] =
                j->col == NZ ? L->iT : point_var(L->blocks[j->blk].s[j->slot_i].point, j->col);
        }
        return TRUE;
    }
    points_at(E, x, new_x);
    double h = period_of(E, x) / (2.0 * L->N);
    double dh = E->fixed_T > 0.0 ? 0.0 : 1.0 / (2.0 * L->N);
    for (int e = 0; e < L->nnz_jac; e++) {
        const jac_entry *j = &L->jac[e];
        const block *b = &L->blocks[j->blk];
        if (j->col == NZ) {
            double v = 0.0;
            for (int si = 0; si < b->n; si++)
                v += b->s[si].b * E->f[4 * b->s[si].point + j->r];
            values[e] = dh * v;
            continue;
        }
        const slot *s = &b->s[j->slot_i];
        double v = h * s->b * E->fz[24 * s->point + 6 * j->r + j->col];
        if (j->col == j->r)
            v += s->a;
        values[e] = v;
    }
    return TRUE;
}

static Bool cb_h(Index n, Number *x, Bool new_x, Number obj_factor, Index m, Number *lambda,
                 Bool new_lambda, Index nele, Index *iRow, Index *jCol, Number *values,
                 UserDataPtr ud)
{
    (void)n;
    (void)m;
    (void)nele;
    (void)new_lambda;
    eval_ctx *E = ud;
    const layout *L = E->L;
    if (!values) {
        for (int e = 0; e < L->nnz_hess; e++) {
            const hess_entry *h = &L->hess[e];
            iRow[e] = h->with_T ? L->iT : point_var(h->point, h->lr);
            jCol[e] = point_var(h->point, h->lc);
        }
        return TRUE;
    }
    points_at(E, x, new_x);
    double h = period_of(E, x) / (2.0 * L->N);
    double dh = E->fixed_T > 0.0 ? 0.0 : 1.0 / (2.0 * L->N);
    /* mu_acc[p][r] = sum over the blocks that use f(z_p) of lambda_{b,r} b. */
    memset(E->mu_acc, 0, (size_t)L->P * 4 * sizeof *E->mu_acc);
    for (int bi = 0; bi < L->n_blocks; bi++) {
        const block *b = &L->blocks[bi];
        for (int si = 0; si < b->n; si++)
            for (int r = 0; r < 4; r++)
                E->mu_acc[4 * b->s[si].point + r] += lambda[4 * bi + r] * b->s[si].b;
    }
    const dyn_model *md = E->prob->model;
    for (int e = 0; e < L->nnz_hess; e++) {
        const hess_entry *he = &L->hess[e];
        const double *mu = E->mu_acc + 4 * he->point;
        if (he->with_T) {
            const double *fz = E->fz + 24 * he->point;
            double v = 0.0;
            for (int r = 0; r < 4; r++)
                v += mu[r] * fz[6 * r + he->lc];
            values[e] = dh * v;
        } else if (he->lr >= VU1) {
            values[e] = obj_factor * 2.0 * L->w_obj[he->point];
        } else {
            /* Only tau_k(q_k, v_k) is nonlinear: d2 f_{2+i} = Jinv_ik d2 tau_k. */
            int k = he->lc >= VV1 ? he->lc - VV1 : he->lc - VQ1;
            int which = he->lr < VV1 ? 0 : (he->lc < VV1 ? 1 : 2);
            double t2 = E->tq[6 * he->point + 3 * k + which];
            values[e] = h * t2 * (mu[2] * md->Jinv[0][k] + mu[3] * md->Jinv[1][k]);
        }
    }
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
    ((eval_ctx *)ud)->last_iter = iter_count;
    return TRUE;
}

/* ---- Options, guess, solve ---- */

ocp_options ocp_options_default(void)
{
    ocp_options o = {.intervals = 100,
                     .method = OCP_HERMITE_SIMPSON,
                     .hessian = OCP_HESSIAN_EXACT,
                     .u_max = 500.0,
                     .max_iter = 500,
                     .stage_tol = 1e-6,
                     .coarse_intervals = 25,
                     .tol = 1e-8,
                     .period_min = NAN,
                     .period_max = NAN,
                     .fixed_period = 0.0,
                     .n_stages = 2,
                     .print_level = 0,
                     .derivative_test = 0,
                     .ipopt_output_file = NULL};
    /* Measured (see the README): the natural-oscillation guess is close enough that one
     * wide stage suffices before the narrow one; narrower than 0.005 rad/s, 0.1 N buys a
     * smaller exact-model defect (2e-7 against 2e-6) for 60% more time. */
    o.schedule[0] = (dyn_smoothing){.sigma_v = 0.05, .sigma_f = 1.0};
    o.schedule[1] = (dyn_smoothing){.sigma_v = 0.005, .sigma_f = 0.1};
    return o;
}

static const char *status_name(int s)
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

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return 1e3 * (double)ts.tv_sec + 1e-6 * (double)ts.tv_nsec;
}

/* The quasi-linear natural oscillation q = alpha z cos(w t), torque by inverse dynamics. */
static void natural_guess(const ocp_problem *prob, const layout *L, const dyn_smoothing *s,
                          double T, double *x)
{
    double w = 2.0 * M_PI / T, a = prob->contact->alpha;
    double z[2] = {1.0, prob->mode[1] / prob->mode[0]};
    for (int p = 0; p < L->P; p++) {
        double t = 0.5 * T * p / (L->P - 1);
        double *zp = x + NZ * p, q[2], dq[2], ddq[2], tau[2];
        for (int i = 0; i < 2; i++) {
            q[i] = a * z[i] * cos(w * t);
            dq[i] = -a * z[i] * w * sin(w * t);
            ddq[i] = -w * w * q[i];
            dyn_tau_d d;
            dyn_contact_smooth(prob->contact, s, q[i], dq[i], &d);
            tau[i] = d.tau;
        }
        double u[2];
        dyn_model_inverse(prob->model, q, dq, ddq, tau, u);
        for (int i = 0; i < 2; i++) {
            zp[VQ1 + i] = q[i];
            zp[VV1 + i] = dq[i];
            zp[VU1 + i] = u[i];
        }
    }
    x[L->iT] = T;
}

/* The natural guess with its period inside the bracket (a fixed period is a bracket of
 * width zero). */
static void start_guess(const ocp_problem *prob, const layout *L, const ocp_options *opt,
                        double T_guess, double T_lo, double T_hi, double *x)
{
    natural_guess(prob, L, &opt->schedule[0], T_guess, x);
    x[L->iT] = fmin(fmax(x[L->iT], T_lo), T_hi);
}

/* Hermite-Simpson's own interpolant on an interval of length h at s in [0, 1] (Kelly
 * 2017): the state is cubic, its derivative the quadratic through f_k, f_m, f_k+1; the
 * control is the quadratic through u_k, u_m, u_k+1. */
static double hs_state(double x0, double f0, double fm, double f1, double h, double s)
{
    return x0 + h * (f0 * s + 0.5 * (-3.0 * f0 + 4.0 * fm - f1) * s * s +
                     (2.0 * f0 - 4.0 * fm + 2.0 * f1) * s * s * s / 3.0);
}

static double hs_control(double u0, double um, double u1, double s)
{
    return u0 * (2.0 * s - 1.0) * (s - 1.0) + um * 4.0 * s * (1.0 - s) + u1 * s * (2.0 * s - 1.0);
}

static int warm_alloc(ocp_warm *w, int n, int m)
{
    w->n = n;
    w->m = m;
    w->x = calloc((size_t)n, sizeof *w->x);
    w->z_L = calloc((size_t)n, sizeof *w->z_L);
    w->z_U = calloc((size_t)n, sizeof *w->z_U);
    w->lambda = calloc((size_t)m, sizeof *w->lambda);
    return (w->x && w->z_L && w->z_U && w->lambda) ? 0 : -1;
}

static void warm_free(ocp_warm *w)
{
    free(w->x);
    free(w->z_L);
    free(w->z_U);
    free(w->lambda);
    memset(w, 0, sizeof *w);
}

void ocp_warm_free(ocp_warm *w)
{
    warm_free(w);
}

int ocp_warm_copy(ocp_warm *dst, const ocp_warm *src)
{
    warm_free(dst);
    if (warm_alloc(dst, src->n, src->m)) {
        warm_free(dst);
        return -1;
    }
    memcpy(dst->x, src->x, (size_t)src->n * sizeof *dst->x);
    memcpy(dst->z_L, src->z_L, (size_t)src->n * sizeof *dst->z_L);
    memcpy(dst->z_U, src->z_U, (size_t)src->n * sizeof *dst->z_U);
    memcpy(dst->lambda, src->lambda, (size_t)src->m * sizeof *dst->lambda);
    return 0;
}

void ocp_result_free(ocp_result *res)
{
    free(res->t);
    free(res->x);
    free(res->u);
    free(res->f);
    warm_free(&res->warm);
    memset(res, 0, sizeof *res);
}

static IpoptProblem make_ipopt(const layout *L, const ocp_problem *prob, const ocp_options *o,
                               double T_lo, double T_hi)
{
    double *xl = malloc((size_t)L->n * sizeof *xl), *xu = malloc((size_t)L->n * sizeof *xu);
    double *gl = calloc((size_t)L->m, sizeof *gl), *gu = calloc((size_t)L->m, sizeof *gu);
    IpoptProblem ip = NULL;
    if (xl && xu && gl && gu) {
        double a = prob->contact->alpha;
        for (int p = 0; p < L->P; p++) {
            for (int i = 0; i < 2; i++) {
                xl[NZ * p + VQ1 + i] = -M_PI / 2;
                xu[NZ * p + VQ1 + i] = M_PI / 2;
                xl[NZ * p + VV1 + i] = -1e20;
                xu[NZ * p + VV1 + i] = 1e20;
                xl[NZ * p + VU1 + i] = -o->u_max;
                xu[NZ * p + VU1 + i] = o->u_max;
            }
        }
        /* SPEC 4: q(0) = (alpha, -alpha), q'(0) = 0, x(T/2) = S x(0). */
        const double x0[4] = {a, -a, 0.0, 0.0}, xN[4] = {-a, a, 0.0, 0.0};
        for (int r = 0; r < 4; r++) {
            xl[r] = xu[r] = x0[r];
            xl[NZ * (L->P - 1) + r] = xu[NZ * (L->P - 1) + r] = xN[r];
        }
        xl[L->iT] = T_lo;
        xu[L->iT] = T_hi;
        ip = CreateIpoptProblem(L->n, xl, xu, L->m, gl, gu, L->nnz_jac, L->nnz_hess, 0, cb_f, cb_g,
                                cb_grad_f, cb_jac_g, cb_h);
    }
    free(xl);
    free(xu);
    free(gl);
    free(gu);
    return ip;
}

static void set_options(IpoptProblem ip, const ocp_options *o, int stage, int max_iter)
{
    AddIpoptNumOption(ip, "tol", o->tol);
    AddIpoptIntOption(ip, "max_iter", max_iter);
    AddIpoptIntOption(ip, "print_level", o->print_level);
    AddIpoptStrOption(ip, "sb", "yes");
    AddIpoptStrOption(ip, "mu_strategy", "adaptive");
    /* The least-squares multiplier estimate costs a factorization as large as an
     * iteration's and did not reduce the iteration count on any gait measured. */
    AddIpoptNumOption(ip, "constr_mult_init_max", 0.0);
    /* MUMPS does most of the work (7 factorisations, 2 analyses and 12 solves of the KKT
     * matrix per gait at N = 100). Measured on the nominal walking gait by
     * instruction counts (callgrind; wall times on this machine vary by 30 %), from
     * Ipopt's defaults: a workspace of 10 % over MUMPS' estimate instead of 1000 % (mostly
     * page faults at this size) and QAMD ordering, -11 %; no iterative refinement unless
     * the residual asks for it, -12 %; no MC64 permutation or scaling (the KKT matrix is
     * well scaled: the optimum and iterations are unchanged), -5 %; Mehrotra's probing
     * for the barrier parameter, -3 %. Ipopt grows the workspace if MUMPS needs more. */
    AddIpoptIntOption(ip, "mumps_mem_percent", 10);
    AddIpoptIntOption(ip, "mumps_pivot_order", 6);
    AddIpoptIntOption(ip, "mumps_permuting_scaling", 0);
    AddIpoptIntOption(ip, "mumps_scaling", 0);
    AddIpoptIntOption(ip, "min_refinement_steps", 0);
    AddIpoptStrOption(ip, "mu_oracle", "probing");
    AddIpoptStrOption(ip, "hessian_approximation",
                      o->hessian == OCP_HESSIAN_EXACT ? "exact" : "limited-memory");
    if (o->ipopt_output_file) {
        AddIpoptStrOption(ip, "output_file", (char *)o->ipopt_output_file);
        AddIpoptIntOption(ip, "file_print_level", 5);
    }
    if (o->derivative_test && stage == 0) {
        AddIpoptStrOption(ip, "derivative_test", "second-order");
        AddIpoptNumOption(ip, "derivative_test_tol", 1e-4);
        AddIpoptNumOption(ip, "point_perturbation_radius", 0.0);
    }
    if (stage > 0) {
        AddIpoptStrOption(ip, "warm_start_init_point", "yes");
        AddIpoptNumOption(ip, "warm_start_bound_push", 1e-9);
        AddIpoptNumOption(ip, "warm_start_bound_frac", 1e-9);
        AddIpoptNumOption(ip, "warm_start_slack_bound_push", 1e-9);
        AddIpoptNumOption(ip, "warm_start_slack_bound_frac", 1e-9);
        AddIpoptNumOption(ip, "warm_start_mult_bound_push", 1e-9);
        AddIpoptStrOption(ip, "mu_strategy", "monotone");
        /* The start is a solved problem next to this one: its barrier is already spent,
         * and restarting at 1e-6 only costs the iterations that bring it back down
         * (one per stage at the default schedule, one in seven along a sweep). */
        AddIpoptNumOption(ip, "mu_init", 1e-9);
    }
}

/* Largest defect of the solution with the exact contact torque (2). */
static double exact_defect(eval_ctx *E, const double *x)
{
    double *g = calloc((size_t)E->L->m, sizeof *g);
    if (!g)
        return NAN;
    int save = E->exact;
    E->exact = 1;
    defects(E, x, TRUE, g);
    E->exact = save;
    E->points_valid = 0;
    double mx = 0.0;
    for (int i = 0; i < E->L->m; i++)
        mx = fmax(mx, fabs(g[i]));
    free(g);
    return mx;
}

static int eval_alloc(eval_ctx *E, const layout *L)
{
    E->f = malloc((size_t)L->P * 4 * sizeof *E->f);
    E->fz = malloc((size_t)L->P * 24 * sizeof *E->fz);
    E->tq = malloc((size_t)L->P * 6 * sizeof *E->tq);
    E->mu_acc = malloc((size_t)L->P * 4 * sizeof *E->mu_acc);
    return E->f && E->fz && E->tq && E->mu_acc ? 0 : -1;
}

static void eval_free(eval_ctx *E)
{
    free(E->f);
    free(E->fz);
    free(E->tq);
    free(E->mu_acc);
    E->f = E->fz = E->tq = E->mu_acc = NULL;
}

/* The first (widest) stage on a coarse mesh (opt->coarse_intervals), its solution carried
 * over to the full one, primal and dual: the wide-smoothing problem is smooth, so a coarse
 * mesh resolves it, and its iterations cost next to nothing. Measured over the six
 * built-in gaits at N = 100 to 800 (iterations weighted by mesh size): 25 coarse intervals
 * cost 42 % of the continuation on the full mesh, and 22 % (N = 100) to 39 % (N = 800)
 * less than half the mesh; 20 needs one fine iteration more on most gaits, 30 to 40 gain
 * nothing. Hermite-Simpson only: the fine points come from the coarse cubic of the
 * interval that holds them, the Simpson multipliers (the costate, mesh-independent) by
 * linear interpolation between the coarse interval centres, and the midpoint multipliers,
 * which scale with h, scaled by the ratio of the meshes. Returns the Ipopt status of the
 * coarse solve (its iterations in *iters), or -1 without memory. */
enum { COARSE_MAX_ITER = 50 };

static int coarse_stage(const ocp_problem *prob, const ocp_options *opt, const layout *L,
                        double T_guess, double T_lo, double T_hi, ocp_warm *w, int *iters)
{
    layout C;
    eval_ctx E = {.prob = prob, .L = &C, .fixed_T = opt->fixed_period};
    ocp_warm cw = {0};
    double *g = NULL;
    int rs = -1;
    if (layout_build(&C, opt->coarse_intervals, OCP_HERMITE_SIMPSON) || warm_alloc(&cw, C.n, C.m) ||
        eval_alloc(&E, &C) || !(g = malloc((size_t)C.m * sizeof *g)))
        goto done;
    start_guess(prob, &C, opt, T_guess, T_lo, T_hi, cw.x);
    E.smooth = opt->schedule[0];
    IpoptProblem ip = make_ipopt(&C, prob, opt, T_lo, T_hi);
    if (!ip)
        goto done;
    /* A coarse mesh that resolves the gait needs 5 to 6 iterations (every built-in and
     * swept gait); one that takes many more does not resolve it, and the full mesh is
     * cheaper than its struggle. */
    set_options(ip, opt, 0, opt->max_iter < COARSE_MAX_ITER ? opt->max_iter : COARSE_MAX_ITER);
    SetIntermediateCallback(ip, cb_iter);
    AddIpoptNumOption(ip, "tol", fmax(opt->tol, opt->stage_tol));
    double obj;
    rs = IpoptSolve(ip, cw.x, g, &obj, cw.lambda, cw.z_L, cw.z_U, &E);
    FreeIpoptProblem(ip);
    *iters = E.last_iter;
    E.points_valid = 0;
    eval_points(&E, cw.x);
    double h = period_of(&E, cw.x) / (2.0 * C.N);
    for (int p = 0; p < L->P; p++) {
        double *z = w->x + NZ * p, *zl = w->z_L + NZ * p, *zu = w->z_U + NZ * p;
        /* Fine point p lies at s in coarse interval k. */
        double at = (double)p * C.N / (2.0 * L->N);
        int k = (int)floor(at);
        if (k >= C.N)
            k = C.N - 1;
        double sq = at - k;
        int p0 = 2 * k, pm = p0 + 1, p1 = p0 + 2;
        int cp = sq < 0.25 ? p0 : sq < 0.75 ? pm : p1; /* nearest coarse point */
        memcpy(zl, cw.z_L + NZ * cp, NZ * sizeof *zl);
        memcpy(zu, cw.z_U + NZ * cp, NZ * sizeof *zu);
        for (int r = 0; r < 4; r++)
            z[r] = hs_state(cw.x[NZ * p0 + r], E.f[4 * p0 + r], E.f[4 * pm + r], E.f[4 * p1 + r], h,
                            sq);
        for (int i = 0; i < 2; i++)
            z[VU1 + i] = hs_control(cw.x[NZ * p0 + VU1 + i], cw.x[NZ * pm + VU1 + i],
                                    cw.x[NZ * p1 + VU1 + i], sq);
    }
    w->x[L->iT] = cw.x[C.iT];
    w->z_L[L->iT] = cw.z_L[C.iT];
    w->z_U[L->iT] = cw.z_U[C.iT];
    /* Multipliers are samples of smooth functions of time at the interval centres:
     * linear interpolation between the coarse centres (extrapolation at the ends). */
    for (int k = 0; k < L->N; k++) {
        double c = (k + 0.5) * C.N / L->N - 0.5; /* fine centre in coarse-centre units */
        int k0 = (int)floor(c);
        if (k0 < 0)
            k0 = 0;
        if (k0 > C.N - 2)
            k0 = C.N - 2;
        double wb = c - k0;
        for (int r = 0; r < 4; r++) {
            for (int b = 0; b < 2; b++) {
                double a0 = cw.lambda[4 * (2 * k0 + b) + r],
                       a1 = cw.lambda[4 * (2 * k0 + 2 + b) + r];
                double v = a0 + wb * (a1 - a0);
                /* The midpoint (Hermite) multipliers scale with h. */
                w->lambda[4 * (2 * k + b) + r] = b == 0 ? v * C.N / L->N : v;
            }
        }
    }
done:
    free(g);
    eval_free(&E);
    warm_free(&cw);
    layout_free(&C);
    return rs;
}

/* MUMPS allocates its workspace at every factorisation and frees it after, and glibc
 * hands the freed top of the heap back to the kernel once it passes 128 kB: each
 * factorisation then page-faults it in again. Measured by perf on the nominal walking
 * gait: 204 page faults a solve at N = 100 (and 3100 at N = 800), 10 to 20 % of the wall
 * time; 10 (and 170) when the heap keeps up to 32 MB free and grows 16 MB at a time.
 * Process-wide, set once: the tool is single-threaded. */
static void keep_heap(void)
{
#ifdef __GLIBC__
    static int done;
    if (!done) {
        mallopt(M_TOP_PAD, 16 << 20);
        mallopt(M_TRIM_THRESHOLD, 32 << 20);
        done = 1;
    }
#endif
}

int ocp_solve(const ocp_problem *prob, const ocp_options *opt, const ocp_warm *warm,
              ocp_result *res, char *err, size_t errlen)
{
    keep_heap();
    memset(res, 0, sizeof *res);
    res->T_opt = res->omega_opt = res->effort_rms = res->objective = NAN;
    res->defect_exact = NAN;
    if (opt->n_stages < 1 || opt->n_stages > OCP_MAX_STAGES || opt->intervals < 2) {
        snprintf(err, errlen, "invalid optimiser options (stages %d, intervals %d)", opt->n_stages,
                 opt->intervals);
        return -1;
    }
    layout L;
    eval_ctx E = {.prob = prob, .L = &L, .fixed_T = opt->fixed_period};
    if (layout_build(&L, opt->intervals, opt->method) || warm_alloc(&res->warm, L.n, L.m)) {
        layout_free(&L);
        snprintf(err, errlen, "out of memory laying out N = %d", opt->intervals);
        return -1;
    }
    double *g = malloc((size_t)L.m * sizeof *g);
    int st = 0;
    if (eval_alloc(&E, &L) || !g) {
        snprintf(err, errlen, "out of memory for N = %d", opt->intervals);
        st = -1;
    }
    double T_guess = 2.0 * M_PI / prob->omega_guess;
    double T_lo = isnan(opt->period_min) ? 0.5 * T_guess : opt->period_min;
    double T_hi = isnan(opt->period_max) ? 2.0 * T_guess : opt->period_max;
    if (opt->fixed_period > 0.0)
        T_lo = T_hi = T_guess = opt->fixed_period;
    ocp_warm *w = &res->warm;
    int have_warm = warm && warm->n == L.n && warm->m == L.m;
    if (!st) {
        if (have_warm) {
            memcpy(w->x, warm->x, (size_t)L.n * sizeof *w->x);
            memcpy(w->z_L, warm->z_L, (size_t)L.n * sizeof *w->z_L);
            memcpy(w->z_U, warm->z_U, (size_t)L.n * sizeof *w->z_U);
            memcpy(w->lambda, warm->lambda, (size_t)L.m * sizeof *w->lambda);
            w->x[L.iT] = fmin(fmax(w->x[L.iT], T_lo), T_hi);
        } else {
            start_guess(prob, &L, opt, T_guess, T_lo, T_hi, w->x);
        }
    }
    double t0 = now_ms();
    /* A warm start from a solved neighbour skips the wide stages. */
    int first = have_warm ? opt->n_stages - 1 : 0, from_coarse = 0;
    if (!st && !have_warm && opt->coarse_intervals >= 2 && opt->method == OCP_HERMITE_SIMPSON &&
        opt->n_stages >= 2 && 2 * opt->coarse_intervals <= L.N) {
        int it = 0;
        int rs = coarse_stage(prob, opt, &L, T_guess, T_lo, T_hi, w, &it);
        res->stage_iterations[0] = it;
        res->iterations += it;
        if (rs == Solve_Succeeded || rs == Solved_To_Acceptable_Level) {
            first = 1; /* the full mesh starts at the second stage, warm */
            from_coarse = 1;
        } else {
            /* The coarse stage failed: the full mesh does it from the natural guess. */
            start_guess(prob, &L, opt, T_guess, T_lo, T_hi, w->x);
        }
    }
    for (;;) {
        for (int s = first; s < opt->n_stages && !st; s++) {
            E.smooth = opt->schedule[s];
            E.points_valid = 0;
            IpoptProblem ip = make_ipopt(&L, prob, opt, T_lo, T_hi);
            if (!ip) {
                snprintf(err, errlen, "Ipopt refused the problem (N = %d)", opt->intervals);
                st = -1;
                break;
            }
            set_options(ip, opt, s - first + (have_warm || first > 0 ? 1 : 0), opt->max_iter);
            SetIntermediateCallback(ip, cb_iter);
            /* A wide stage only prepares the next one: solving it tighter than its own
             * smoothing error buys nothing (one iteration less at the default schedule). */
            if (s < opt->n_stages - 1)
                AddIpoptNumOption(ip, "tol", fmax(opt->tol, opt->stage_tol));
            E.last_iter = 0;
            double obj = NAN;
            enum ApplicationReturnStatus rs =
                IpoptSolve(ip, w->x, g, &obj, w->lambda, w->z_L, w->z_U, &E);
            FreeIpoptProblem(ip);
            res->stage_iterations[s] += E.last_iter;
            res->iterations += E.last_iter;
            res->n_stages_run = s + 1;
            res->status = rs;
            res->objective = obj;
            if (rs != Solve_Succeeded && rs != Solved_To_Acceptable_Level)
                break;
        }
        if (st || !from_coarse || res->status == Solve_Succeeded ||
            res->status == Solved_To_Acceptable_Level)
            break;
        /* The coarse optimum led the full mesh astray (a gait the coarse mesh does not
         * resolve): the whole continuation again on the full mesh, from the natural guess. */
        from_coarse = 0;
        first = 0;
        start_guess(prob, &L, opt, T_guess, T_lo, T_hi, w->x);
    }
    res->solve_ms = now_ms() - t0;
    if (!st) {
        int ok = res->status == Solve_Succeeded || res->status == Solved_To_Acceptable_Level;
        if (ok)
            snprintf(res->status_text, sizeof res->status_text, "ok");
        else
            snprintf(res->status_text, sizeof res->status_text, "ipopt:%s",
                     status_name(res->status));
        double T = period_of(&E, w->x);
        /* An optimum on the period bracket is the bracket's, not the gait's. */
        if (ok && opt->fixed_period <= 0.0 &&
            (T <= T_lo * (1.0 + 1e-6) || T >= T_hi * (1.0 - 1e-6)))
            snprintf(res->status_text, sizeof res->status_text, "ocp:period_at_bound");
        res->T_opt = T;
        res->omega_opt = 2.0 * M_PI / T;
        res->effort_rms = sqrt(fmax(res->objective, 0.0));
        res->method = opt->method;
        res->intervals = opt->intervals;
        res->n_points = L.P;
        res->defect_exact = exact_defect(&E, w->x);
        res->t = malloc((size_t)L.P * sizeof *res->t);
        res->x = malloc((size_t)L.P * sizeof *res->x);
        res->u = malloc((size_t)L.P * sizeof *res->u);
        res->f = malloc((size_t)L.P * sizeof *res->f);
        if (!res->t || !res->x || !res->u || !res->f) {
            snprintf(err, errlen, "out of memory storing the solution");
            st = -1;
        } else {
            E.exact = 0;
            eval_points(&E, w->x);
            for (int p = 0; p < L.P; p++) {
                res->t[p] = 0.5 * T * p / (L.P - 1);
                for (int r = 0; r < 4; r++) {
                    res->x[p][r] = w->x[NZ * p + r];
                    res->f[p][r] = E.f[4 * p + r];
                }
                res->u[p][0] = w->x[NZ * p + VU1];
                res->u[p][1] = w->x[NZ * p + VU2];
            }
        }
    }
    free(g);
    eval_free(&E);
    layout_free(&L);
    if (st)
        ocp_result_free(res);
    return st;
}

void ocp_sample(const ocp_result *res, double t, double x[4], double u[2])
{
    double half = 0.5 * res->T_opt;
    int mirror = 0;
    t = fmod(t, res->T_opt);
    if (t < 0.0)
        t += res->T_opt;
    if (t > half) {
        t -= half;
        mirror = 1;
    }
    int N = res->intervals;
    double h = half / N;
    int k = (int)floor(t / h);
    if (k >= N)
        k = N - 1;
    if (k < 0)
        k = 0;
    double tau = t - k * h, s = tau / h;
    double xs[4], us[2];
    if (res->method == OCP_HERMITE_SIMPSON) {
        int p0 = 2 * k, pm = p0 + 1, p1 = p0 + 2;
        for (int r = 0; r < 4; r++)
            xs[r] = hs_state(res->x[p0][r], res->f[p0][r], res->f[pm][r], res->f[p1][r], h, s);
        for (int i = 0; i < 2; i++)
            us[i] = hs_control(res->u[p0][i], res->u[pm][i], res->u[p1][i], s);
    } else {
        for (int r = 0; r < 4; r++) {
            double f0 = res->f[k][r], f1 = res->f[k + 1][r];
            xs[r] = res->x[k][r] + h * (f0 * s + 0.5 * (f1 - f0) * s * s);
        }
        for (int i = 0; i < 2; i++)
            us[i] = res->u[k][i] * (1.0 - s) + res->u[k + 1][i] * s;
    }
    if (mirror) {
        /* The second step is the first with the legs swapped (S). */
        x[0] = xs[1];
        x[1] = xs[0];
        x[2] = xs[3];
        x[3] = xs[2];
        u[0] = us[1];
        u[1] = us[0];
    } else {
        memcpy(x, xs, sizeof xs);
        memcpy(u, us, sizeof us);
    }
}
