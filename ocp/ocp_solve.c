/* The solver: the continuation in the smoothing widths (SPEC 4), its coarse first stage and
 * warm starts, the result and its interpolant. The problem is in ocp_problem.c, the methods
 * in ocp_hermite_simpson.c and ocp_trapezoidal.c, the Ipopt binding in ocp_ipopt.c. */
#include "ocp_solve.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include "ocp_nlp_impl.h"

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
                     .ipopt_output_file = NULL,
                     .time_budget = 120.0};
    /* Measured (see the README): the natural-oscillation guess is close enough that one
     * wide stage suffices before the narrow one; narrower than 0.005 rad/s, 0.1 N buys a
     * smaller exact-model defect (2e-7 against 2e-6) for 60% more time. */
    o.schedule[0] = (dyn_smoothing){.sigma_v = 0.05, .sigma_f = 1.0, .sigma_p = 1.0};
    o.schedule[1] = (dyn_smoothing){.sigma_v = 0.005, .sigma_f = 0.1, .sigma_p = 0.1};
    return o;
}

const char *ocp_key_name(ocp_key k)
{
    static const char *const names[OCP_N_KEYS] = {"leg_stiffness", "hip_stiffness", "F_w", "gamma",
                                                  "delta"};
    return (int)k >= 0 && k < OCP_N_KEYS ? names[k] : "?";
}

const char *ocp_halted(const ocp_options *o)
{
    static const char *const why[] = {NULL, "ocp:stopped", "ocp:time_budget"};
    return why[ocp_halt_code(o->stop, o->deadline_ms)];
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

int ocp_warm_combine(ocp_warm *dst, int k, const ocp_warm *const *w, const double *c)
{
    for (int j = 1; j < k; j++)
        if (w[j]->n != w[0]->n || w[j]->m != w[0]->m)
            return ocp_warm_copy(dst, w[0]);
    if (dst->n != w[0]->n || dst->m != w[0]->m || !dst->x) {
        warm_free(dst);
        if (warm_alloc(dst, w[0]->n, w[0]->m)) {
            warm_free(dst);
            return -1;
        }
    }
    for (int i = 0; i < dst->n; i++) {
        double x = 0.0, zl = 0.0, zu = 0.0;
        for (int j = 0; j < k; j++) {
            x += c[j] * w[j]->x[i];
            zl += c[j] * w[j]->z_L[i];
            zu += c[j] * w[j]->z_U[i];
        }
        dst->x[i] = x;
        /* A bound multiplier is not negative; Ipopt's warm start pushes a zero off. */
        dst->z_L[i] = fmax(zl, 0.0);
        dst->z_U[i] = fmax(zu, 0.0);
    }
    for (int i = 0; i < dst->m; i++) {
        double l = 0.0;
        for (int j = 0; j < k; j++)
            l += c[j] * w[j]->lambda[i];
        dst->lambda[i] = l;
    }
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

/* The starting point of a solve: the natural-oscillation guess. */
static void start_guess(const ocp_nlp *nlp, const ocp_options *opt, double *x)
{
    ocp_natural_guess(nlp, &opt->schedule[0], x);
}

/* The coarse first stage (opt->coarse_intervals): the widest stage on a coarse mesh, its
 * solution carried over to the full one, primal and dual: the wide-smoothing problem is
 * smooth, so a coarse mesh resolves it, and its iterations cost next to nothing. Measured
 * over the six built-in gaits at N = 100 to 800 (iterations weighted by mesh size): 25
 * coarse intervals cost 42 % of the continuation on the full mesh, and 22 % (N = 100) to
 * 39 % (N = 800) less than half the mesh; 20 needs one fine iteration more on most gaits,
 * 30 to 40 gain nothing. The fine points come from the method's interpolant on the coarse
 * interval that holds them, the bound multipliers from the nearest coarse point, the
 * defect multipliers from the method's refinement, the parameter block as it is. Returns
 * the Ipopt status of the coarse solve (its iterations in *iters), or -1 without memory. */
enum { COARSE_MAX_ITER = 50 };

static int coarse_stage(const ocp_nlp_spec *spec, const ocp_options *opt, const ocp_nlp *F,
                        ocp_warm *w, int *iters)
{
    ocp_nlp C;
    ocp_eval E = {.nlp = &C, .stop = opt->stop, .deadline_ms = opt->deadline_ms};
    ocp_warm cw = {0};
    double *g = NULL;
    int rs = -1;
    if (ocp_nlp_build(&C, spec, opt->coarse_intervals, F->method) || warm_alloc(&cw, C.n, C.m) ||
        ocp_eval_alloc(&C) || !(g = malloc((size_t)C.m * sizeof *g)))
        goto done;
    start_guess(&C, opt, cw.x);
    E.smooth = opt->schedule[0];
    void *ip = ocp_ipopt_create(&C, opt->u_max);
    if (!ip)
        goto done;
    /* A coarse mesh that resolves the gait needs 5 to 6 iterations (every built-in and
     * swept gait); one that takes many more does not resolve it, and the full mesh is
     * cheaper than its struggle. */
    ocp_ipopt_options(ip, opt, 0,
                      opt->max_iter < COARSE_MAX_ITER ? opt->max_iter : COARSE_MAX_ITER);
    ocp_ipopt_set_tol(ip, fmax(opt->tol, opt->stage_tol));
    double obj;
    rs = ocp_ipopt_solve(ip, &E, cw.x, g, &obj, cw.lambda, cw.z_L, cw.z_U);
    ocp_ipopt_free(ip);
    *iters = E.last_iter;
    E.points_valid = 0;
    ocp_eval_points(&E, cw.x);
    for (int s = 0; s < C.n_seg; s++) {
        const ocp_seg *Cs = &C.seg[s], *Fs = &F->seg[s];
        double h = ocp_period(&C, s, cw.x) / (2.0 * C.N);
        int per = (Cs->P - 1) / C.N; /* points per interval */
        const double *cx = cw.x + Cs->x0;
        for (int p = 0; p < Fs->P; p++) {
            double *z = w->x + Fs->x0 + OCP_NZ * p, *zl = w->z_L + Fs->x0 + OCP_NZ * p,
                   *zu = w->z_U + Fs->x0 + OCP_NZ * p;
            /* Fine point p lies at sq in coarse interval k. */
            double at = (double)p * C.N / (double)(Fs->P - 1);
            int k = (int)floor(at);
            if (k >= C.N)
                k = C.N - 1;
            double sq = at - k;
            int cp = k * per + (int)floor(sq * per + 0.5); /* nearest coarse point */
            memcpy(zl, cw.z_L + Cs->x0 + OCP_NZ * cp, OCP_NZ * sizeof *zl);
            memcpy(zu, cw.z_U + Cs->x0 + OCP_NZ * cp, OCP_NZ * sizeof *zu);
            double xs[4], us[2];
            C.method->interpolate(cx, OCP_NZ, Cs->f, cx + OCP_VU1, OCP_NZ, k, h, sq, xs, us);
            memcpy(z, xs, sizeof xs);
            memcpy(z + OCP_VU1, us, sizeof us);
        }
        C.method->refine_multipliers(C.N, cw.lambda + Cs->g0, F->N, w->lambda + Fs->g0);
    }
    for (int j = 0; j < C.n_par; j++) {
        w->x[F->ip0 + j] = cw.x[C.ip0 + j];
        w->z_L[F->ip0 + j] = cw.z_L[C.ip0 + j];
        w->z_U[F->ip0 + j] = cw.z_U[C.ip0 + j];
    }
done:
    free(g);
    warm_free(&cw);
    ocp_nlp_free(&C);
    return rs;
}

/* MUMPS allocates its workspace at every factorisation and frees it after, and glibc
 * hands the freed top of the heap back to the kernel once it passes 128 kB: each
 * factorisation then page-faults it in again (docs/benchmarks.md). The heap keeps 32 MB
 * free and grows 16 MB at a time: process-wide, set once (gaitdesign.h says so). */
static void set_heap(void)
{
#ifdef __GLIBC__
    mallopt(M_TOP_PAD, 16 << 20);
    mallopt(M_TRIM_THRESHOLD, 32 << 20);
#endif
}

static void keep_heap(void)
{
    static pthread_once_t once = PTHREAD_ONCE_INIT;
    pthread_once(&once, set_heap);
}

/* Largest defect of gait s with the exact contact torque (2), at the solution x. */
static double exact_defect(ocp_eval *E, const double *x, int s, double *g)
{
    E->exact = 1;
    ocp_defects(E, x, 1, g);
    E->exact = 0;
    E->points_valid = 0;
    const ocp_seg *S = &E->nlp->seg[s];
    double mx = 0.0;
    for (int i = 0; i < 4 * S->n_blocks; i++)
        mx = fmax(mx, fabs(g[S->g0 + i]));
    return mx;
}

/* An optimum on a bound of a free parameter (to Ipopt's distance from it). */
static int on_bound(const ocp_param *p, double v)
{
    double tol = 1e-6 * fmax(p->hi - p->lo, 1e-12 * p->scale);
    return p->lo < p->hi && (v <= p->lo + tol || v >= p->hi - tol);
}

int ocp_store_results(ocp_eval *E, const ocp_options *opt, const double *x, double obj,
                      ocp_result *res, double *g)
{
    const ocp_nlp *nlp = E->nlp;
    for (int s = 0; s < nlp->n_seg; s++)
        res[s].defect_exact = exact_defect(E, x, s, g);
    E->exact = 0;
    ocp_eval_points(E, x);
    for (int s = 0; s < nlp->n_seg; s++) {
        const ocp_seg *S = &nlp->seg[s];
        ocp_result *r = &res[s];
        const ocp_param *pt = &nlp->par[S->par[0]];
        double T = ocp_period(nlp, s, x);
        if (s > 0) {
            r->status = res[0].status;
            r->iterations = res[0].iterations;
            r->n_stages_run = res[0].n_stages_run;
            r->solve_ms = res[0].solve_ms;
            memcpy(r->stage_iterations, res[0].stage_iterations, sizeof r->stage_iterations);
        }
        int ok = ocp_ipopt_solved(r->status);
        if (ok)
            snprintf(r->status_text, sizeof r->status_text, "ok");
        else
            snprintf(r->status_text, sizeof r->status_text, "ipopt:%s",
                     ocp_ipopt_status_name(r->status));
        /* An optimum on the period bracket is the bracket's, not the gait's. */
        if (ok && pt->lo < pt->hi && (T <= pt->lo * (1.0 + 1e-6) || T >= pt->hi * (1.0 - 1e-6)))
            snprintf(r->status_text, sizeof r->status_text, "ocp:period_at_bound");
        if (!ok && E->halted)
            snprintf(r->status_text, sizeof r->status_text, "%s",
                     E->halted == 1 ? "ocp:stopped" : "ocp:time_budget");
        if (nlp->n_seg == 1 && nlp->objective == OCP_OBJECTIVE_EFFORT) {
            r->objective = obj;
        } else {
            double o = 0.0;
            for (int p = 0; p < S->P; p++) {
                const double *u = x + S->x0 + OCP_NZ * p + OCP_VU1;
                o += S->w_obj[p] * (u[0] * u[0] + u[1] * u[1]);
            }
            r->objective = o;
        }
        r->T_opt = T;
        r->omega_opt = 2.0 * M_PI / T;
        r->effort_rms = sqrt(fmax(r->objective, 0.0));
        if (nlp->objective == OCP_OBJECTIVE_ELECTRICAL)
            r->objective = nlp->n_seg == 1 ? obj : NAN; /* J per cycle */
        r->method = opt->method;
        r->actuation = S->prob->actuation;
        r->intervals = opt->intervals;
        r->n_points = S->P;
        r->n_free = S->np - 1;
        for (int lp = 1; lp < S->np; lp++) {
            const ocp_param *p = &nlp->par[S->par[lp]];
            r->free[lp - 1] = (ocp_free){.key = (ocp_key)p->key, .lo = p->lo, .hi = p->hi};
            r->free_value[lp - 1] = S->value[lp];
            r->free_at_bound[lp - 1] = on_bound(p, S->value[lp]);
        }
        r->t = malloc((size_t)S->P * sizeof *r->t);
        r->x = malloc((size_t)S->P * sizeof *r->x);
        r->u = malloc((size_t)S->P * sizeof *r->u);
        r->f = malloc((size_t)S->P * sizeof *r->f);
        if (!r->t || !r->x || !r->u || !r->f)
            return -1;
        for (int p = 0; p < S->P; p++) {
            const double *z = x + S->x0 + OCP_NZ * p;
            r->t[p] = 0.5 * T * p / (S->P - 1);
            for (int k = 0; k < 4; k++) {
                r->x[p][k] = z[k];
                r->f[p][k] = S->f[4 * p + k];
            }
            const double uh[1] = {z[OCP_VU1]};
            dyn_actuation act = {.type = S->prob->actuation};
            dyn_actuation_joint(&act, S->prob->actuation == DYN_ACT_HIP ? uh : z + OCP_VU1,
                                r->u[p]);
        }
    }
    return 0;
}

/* res[0 .. n_seg-1] before a solve: nothing stored, the numbers NaN. */
static void results_reset(const ocp_nlp_spec *spec, ocp_result *res)
{
    for (int s = 0; s < spec->n_seg; s++) {
        memset(&res[s], 0, sizeof res[s]);
        res[s].T_opt = res[s].omega_opt = res[s].effort_rms = res[s].objective = NAN;
        res[s].defect_exact = NAN;
    }
}

/* The starting point in w: a warm start of the same size (its parameters clamped into this
 * problem's bounds), else the natural guess. Returns whether the start is warm. */
static int start_point(const ocp_nlp *L, const ocp_options *opt, const ocp_warm *warm, ocp_warm *w)
{
    if (!(warm && warm->n == L->n && warm->m == L->m)) {
        start_guess(L, opt, w->x);
        return 0;
    }
    memcpy(w->x, warm->x, (size_t)L->n * sizeof *w->x);
    memcpy(w->z_L, warm->z_L, (size_t)L->n * sizeof *w->z_L);
    memcpy(w->z_U, warm->z_U, (size_t)L->n * sizeof *w->z_U);
    memcpy(w->lambda, warm->lambda, (size_t)L->m * sizeof *w->lambda);
    /* The neighbour's parameters, inside this problem's bounds. */
    for (int j = 0; j < L->n_par; j++) {
        const ocp_param *p = &L->par[j];
        double *v = &w->x[L->ip0 + j];
        *v = fmin(fmax(*v, p->lo / p->scale), p->hi / p->scale);
    }
    return 1;
}

/* The coarse first stage (coarse_stage), when the options and the mesh allow one, into
 * res->warm. Returns 1 when it solved (the full mesh starts at the second stage), 0 when
 * it did not run or failed (the start is the natural guess again). */
static int coarse_start(const ocp_nlp_spec *spec, const ocp_options *opt, const ocp_nlp *L,
                        ocp_result *res)
{
    if (!(opt->coarse_intervals >= 2 && L->method->refine_multipliers && opt->n_stages >= 2 &&
          2 * opt->coarse_intervals <= L->N))
        return 0;
    int it = 0;
    int rs = coarse_stage(spec, opt, L, &res->warm, &it);
    res->stage_iterations[0] = it;
    res->iterations += it;
    if (ocp_ipopt_solved(rs))
        return 1;
    /* The coarse stage failed: the full mesh does it from the natural guess. */
    start_guess(L, opt, res->warm.x);
    return 0;
}

/* Stages first .. n_stages-1 on the full mesh from res->warm, each from the last one's
 * solution, until one fails; the objective of the last in *obj. Returns -1 when Ipopt
 * refuses the problem. */
static int run_stages(const ocp_nlp *L, ocp_eval *E, const ocp_options *opt, int first,
                      int warm_started, double *g, ocp_result *res, double *obj, char *err,
                      size_t errlen)
{
    ocp_warm *w = &res->warm;
    for (int s = first; s < opt->n_stages; s++) {
        E->smooth = opt->schedule[s];
        E->stage = s;
        void *ip = ocp_ipopt_create(L, opt->u_max);
        if (!ip) {
            snprintf(err, errlen, "Ipopt refused the problem (N = %d)", opt->intervals);
            return -1;
        }
        ocp_ipopt_options(ip, opt, s - first + (warm_started || first > 0 ? 1 : 0), opt->max_iter);
        /* A wide stage only prepares the next one: solving it tighter than its own
         * smoothing error buys nothing (one iteration less at the default schedule). */
        if (s < opt->n_stages - 1)
            ocp_ipopt_set_tol(ip, fmax(opt->tol, opt->stage_tol));
        *obj = NAN;
        int rs = ocp_ipopt_solve(ip, E, w->x, g, obj, w->lambda, w->z_L, w->z_U);
        ocp_ipopt_free(ip);
        res->stage_iterations[s] += E->last_iter;
        res->iterations += E->last_iter;
        res->n_stages_run = s + 1;
        res->status = rs;
        if (!ocp_ipopt_solved(rs))
            break;
    }
    return 0;
}

/* The continuation on the laid-out NLP L, from warm or the coarse stage or the natural
 * guess, and its results stored. Returns 0 when the solve ran, -1 on a failure. */
static int continuation(const ocp_nlp_spec *spec, const ocp_options *opt, const ocp_warm *warm,
                        const ocp_nlp *L, ocp_eval *E, double *g, ocp_result *res, char *err,
                        size_t errlen)
{
    ocp_warm *w = &res->warm;
    int have_warm = start_point(L, opt, warm, w);
    double t0 = ocp_clock_ms();
    E->opt = opt;
    E->t0_ms = t0;
    E->next_ms = t0 + opt->progress_ms;
    /* A warm start from a solved neighbour skips the wide stages. */
    int first = have_warm ? opt->n_stages - 1 : 0, from_coarse = 0;
    if (!have_warm)
        first = from_coarse = coarse_start(spec, opt, L, res);
    double obj = NAN;
    int st;
    for (;;) {
        st = run_stages(L, E, opt, first, have_warm, g, res, &obj, err, errlen);
        if (st || !from_coarse || ocp_ipopt_solved(res->status) || E->halted)
            break;
        /* The coarse optimum led the full mesh astray (a gait the coarse mesh does not
         * resolve): the whole continuation again on the full mesh, from the natural guess. */
        from_coarse = 0;
        first = 0;
        start_guess(L, opt, w->x);
    }
    res->solve_ms = ocp_clock_ms() - t0;
    if (!st && ocp_store_results(E, opt, w->x, obj, res, g)) {
        snprintf(err, errlen, "out of memory storing the solution");
        st = -1;
    }
    return st;
}

/* The continuation on the NLP of `spec`; res has one entry per gait, res[0].warm the point.
 * Returns 0 when the solve ran, -1 on a setup failure. */
static int solve_spec(const ocp_nlp_spec *spec, const ocp_options *opt, const ocp_warm *warm,
                      ocp_result *res, char *err, size_t errlen)
{
    keep_heap();
    results_reset(spec, res);
    if (opt->n_stages < 1 || opt->n_stages > OCP_MAX_STAGES || opt->intervals < 2) {
        snprintf(err, errlen, "invalid optimiser options (stages %d, intervals %d)", opt->n_stages,
                 opt->intervals);
        return -1;
    }
    ocp_nlp L;
    ocp_eval E = {.nlp = &L, .stop = opt->stop, .deadline_ms = opt->deadline_ms};
    if (ocp_nlp_build(&L, spec, opt->intervals, ocp_method_get(opt->method)) ||
        warm_alloc(&res->warm, L.n, L.m)) {
        ocp_nlp_free(&L);
        snprintf(err, errlen, "out of memory laying out N = %d", opt->intervals);
        return -1;
    }
    double *g = malloc((size_t)L.m * sizeof *g);
    int st = 0;
    if (ocp_eval_alloc(&L) || !g) {
        snprintf(err, errlen, "out of memory for N = %d", opt->intervals);
        st = -1;
    }
    if (!st)
        st = continuation(spec, opt, warm, &L, &E, g, res, err, errlen);
    free(g);
    ocp_nlp_free(&L);
    if (st)
        for (int s = 0; s < spec->n_seg; s++)
            ocp_result_free(&res[s]);
    return st;
}

/* The scale of a free parameter: its largest bound, so that the variable is of order 1
 * (stiffnesses ~100 N m/rad, gamma 1e4 to 1e6 N/m, delta ~0.3). */
static ocp_param free_param(const ocp_free *f, int seg, double guess)
{
    double sc = fmax(fabs(f->lo), fabs(f->hi));
    return (ocp_param){.key = f->key,
                       .seg = seg,
                       .scale = sc > 0.0 ? sc : 1.0,
                       .lo = f->lo,
                       .hi = f->hi,
                       .guess = guess};
}

/* A free key that the gait's contact has (F_w walking, delta jogging, gamma both; the
 * stiffnesses always). */
static int key_fits(const ocp_problem *prob, ocp_key k, char *err, size_t errlen)
{
    dyn_gait_type t = prob->contact->type;
    int fits = k == OCP_KEY_LEG_STIFFNESS || k == OCP_KEY_HIP_STIFFNESS ||
               (k == OCP_KEY_F_W && t == DYN_GAIT_WALKING) ||
               (k == OCP_KEY_GAMMA && t != DYN_GAIT_FREE) ||
               (k == OCP_KEY_DELTA && t == DYN_GAIT_JOGGING);
    if (!fits)
        snprintf(err, errlen, "%s is not a parameter of a %s gait", ocp_key_name(k),
                 dyn_gait_type_name(t));
    return fits;
}

/* The period parameter of a gait: fixed at a demanded period, else the bracket. */
static ocp_param period_param(const ocp_problem *prob, const ocp_options *opt, int seg)
{
    double T_guess = 2.0 * M_PI / prob->omega_guess;
    double T_lo = isnan(opt->period_min) ? 0.5 * T_guess : opt->period_min;
    double T_hi = isnan(opt->period_max) ? 2.0 * T_guess : opt->period_max;
    double fixed = prob->period > 0.0 ? prob->period : opt->fixed_period;
    if (fixed > 0.0)
        T_lo = T_hi = T_guess = fixed;
    return (ocp_param){
        .key = OCP_PERIOD, .seg = seg, .scale = 1.0, .lo = T_lo, .hi = T_hi, .guess = T_guess};
}

int ocp_solve(const ocp_problem *prob, const ocp_options *opt, const ocp_warm *warm,
              ocp_result *res, char *err, size_t errlen)
{
    ocp_param par[OCP_MAX_LOCAL];
    int np = 0;
    par[np++] = period_param(prob, opt, 0);
    for (int k = 0; k < prob->n_free && k < OCP_N_KEYS; k++) {
        const ocp_free *f = &prob->free[k];
        if (!key_fits(prob, f->key, err, errlen)) {
            memset(res, 0, sizeof *res);
            return -1;
        }
        par[np++] = free_param(f, 0, ocp_problem_base(prob, f->key));
    }
    ocp_nlp_spec spec = {.n_seg = 1,
                         .probs = prob,
                         .weights = NULL,
                         .n_par = np,
                         .par = par,
                         .objective = opt->objective};
    return solve_spec(&spec, opt, warm, res, err, errlen);
}

int ocp_solve_shared(const ocp_problem *probs, const double *weights, int n, const ocp_free *shared,
                     int n_shared, const ocp_options *opt, const ocp_warm *warm, ocp_result *res,
                     char *err, size_t errlen)
{
    if (n < 1 || n_shared < 0 || n_shared > OCP_N_KEYS) {
        snprintf(err, errlen, "a shared design needs gaits (%d) and at most %d keys (%d)", n,
                 OCP_N_KEYS, n_shared);
        return -1;
    }
    ocp_param *par = malloc((size_t)(n + n_shared) * sizeof *par);
    if (!par) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    int st = 0;
    for (int g = 0; g < n && !st; g++) {
        if (!(probs[g].period > 0.0) || probs[g].n_free) {
            snprintf(err, errlen,
                     "gait %d of a shared design needs a fixed period and no own design", g);
            st = -1;
        }
        for (int k = 0; k < n_shared && !st; k++)
            if (!key_fits(&probs[g], shared[k].key, err, errlen))
                st = -1;
        par[g] = period_param(&probs[g], opt, g);
    }
    /* The shared values start where the first gait's robot has them. */
    for (int k = 0; k < n_shared && !st; k++)
        par[n + k] = free_param(&shared[k], -1, ocp_problem_base(&probs[0], shared[k].key));
    if (!st) {
        ocp_nlp_spec spec = {.n_seg = n,
                             .probs = probs,
                             .weights = weights,
                             .n_par = n + n_shared,
                             .par = par,
                             .objective = opt->objective};
        st = solve_spec(&spec, opt, warm, res, err, errlen);
    } else {
        for (int g = 0; g < n; g++)
            memset(&res[g], 0, sizeof res[g]);
    }
    free(par);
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
    ocp_method_get(res->method)
        ->interpolate(&res->x[0][0], 4, &res->f[0][0], &res->u[0][0], 2, k, h, s, xs, us);
    if (mirror) {
        /* The second step is the first with the legs swapped (S). */
        dyn_mirror(xs, x);
        dyn_mirror_pair(us, u);
    } else {
        memcpy(x, xs, sizeof xs);
        memcpy(u, us, sizeof us);
    }
}
