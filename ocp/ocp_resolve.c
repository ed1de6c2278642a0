#include "ocp_resolve.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ocp_nlp_impl.h"
#include "ocp_reopt_impl.h"

struct ocp_resolver {
    ocp_options opt;
    ocp_param par;
    ocp_nlp L;
    ocp_eval E;
    double *xl, *xu, *xs, *gs, *g;
    ocp_reopt_nlp nlp;
    ocp_reopt *app;
};

void ocp_resolver_free(ocp_resolver *r)
{
    if (!r)
        return;
    ocp_reopt_free(r->app);
    free(r->xl);
    free(r->xu);
    free(r->xs);
    free(r->gs);
    free(r->g);
    ocp_nlp_free(&r->L);
    free(r);
}

static void set_num(void *h, const char *k, double v)
{
    ocp_reopt_num_option(h, k, v);
}

static void set_int(void *h, const char *k, int v)
{
    ocp_reopt_int_option(h, k, v);
}

static void set_str(void *h, const char *k, const char *v)
{
    ocp_reopt_str_option(h, k, v);
}

/* The application over the laid-out NLP r->L. Returns 0, or -1. */
static int open_app(ocp_resolver *r)
{
    ocp_nlp *L = &r->L;
    size_t n = (size_t)L->n, m = (size_t)L->m;
    r->xl = malloc(n * sizeof *r->xl);
    r->xu = malloc(n * sizeof *r->xu);
    r->xs = malloc(n * sizeof *r->xs);
    r->gs = malloc(m * sizeof *r->gs);
    r->g = malloc(m * sizeof *r->g);
    if (!r->xl || !r->xu || !r->xs || !r->gs || !r->g)
        return -1;
    ocp_ipopt_bounds(L, r->opt.u_max, r->xl, r->xu);
    r->nlp = (ocp_reopt_nlp){.ud = &r->E,
                             .n = L->n,
                             .m = L->m,
                             .nnz_jac = L->nnz_jac,
                             .nnz_hess = L->nnz_hess,
                             .xl = r->xl,
                             .xu = r->xu,
                             .x_scale = r->xs,
                             .g_scale = r->gs,
                             .f = ocp_ipopt_eval_f,
                             .grad_f = ocp_ipopt_eval_grad_f,
                             .g = ocp_ipopt_eval_g,
                             .jac_g = ocp_ipopt_eval_jac_g,
                             .h = ocp_ipopt_eval_h,
                             .iteration = ocp_ipopt_iteration};
    ocp_ipopt_scaling(L, &r->nlp.obj_scale, r->xs, r->gs);
    r->app = ocp_reopt_new(&r->nlp);
    return r->app ? 0 : -1;
}

ocp_resolver *ocp_resolver_new(const ocp_problem *prob, const ocp_options *opt, char *err,
                               size_t errlen)
{
    if (prob->n_free > 0 || prob->period > 0.0 || opt->n_stages < 1 ||
        opt->n_stages > OCP_MAX_STAGES || opt->intervals < 2) {
        snprintf(err, errlen, "no resolver for this problem (own period or free parameters)");
        return NULL;
    }
    ocp_resolver *r = calloc(1, sizeof *r);
    if (!r) {
        snprintf(err, errlen, "out of memory for a resolver");
        return NULL;
    }
    r->opt = *opt;
    /* The period fixed (ocp_solve's period_param at a fixed period): set at each solve. */
    double T = 2.0 * M_PI / prob->omega_guess;
    r->par = (ocp_param){.key = OCP_PERIOD, .seg = 0, .scale = 1.0, .lo = T, .hi = T, .guess = T};
    ocp_nlp_spec spec = {.n_seg = 1, .probs = prob, .weights = NULL, .n_par = 1, .par = &r->par};
    int built = ocp_nlp_build(&r->L, &spec, opt->intervals, ocp_method_get(opt->method)) == 0;
    r->E = (ocp_eval){.nlp = &r->L,
                      .smooth = opt->schedule[opt->n_stages - 1],
                      .stop = opt->stop,
                      .deadline_ms = opt->deadline_ms};
    if (!built || ocp_eval_alloc(&r->L) || open_app(r)) {
        if (!built)
            memset(&r->L, 0, sizeof r->L);
        ocp_resolver_free(r);
        snprintf(err, errlen, "cannot set up the resolver (N = %d)", opt->intervals);
        return NULL;
    }
    return r;
}

/* res as solve_spec starts it. */
static void clear_result(ocp_result *res)
{
    memset(res, 0, sizeof *res);
    res->T_opt = res->omega_opt = res->effort_rms = res->objective = NAN;
    res->defect_exact = NAN;
}

int ocp_resolver_solve(ocp_resolver *r, double T, const ocp_warm *warm, int max_iter,
                       ocp_result *res, char *err, size_t errlen)
{
    ocp_nlp *L = &r->L;
    clear_result(res);
    if (!warm || warm->n != L->n || warm->m != L->m) {
        snprintf(err, errlen, "a resolver needs a warm start of its size");
        return -1;
    }
    if (ocp_warm_copy(&res->warm, warm)) {
        snprintf(err, errlen, "out of memory for N = %d", r->opt.intervals);
        return -1;
    }
    /* The period's bounds: T, the start's parameter with them (as solve_spec clamps it). */
    L->par[0].lo = L->par[0].hi = L->par[0].guess = T;
    r->xl[L->ip0] = r->xu[L->ip0] = T;
    ocp_warm *w = &res->warm;
    w->x[L->ip0] = T;
    ocp_options o = r->opt;
    o.fixed_period = T;
    o.max_iter = max_iter;
    /* The last stage of a warm solve (solve_spec: stage 1 of the options). */
    const ocp_ipopt_setter set = {.h = r->app, .num = set_num, .integer = set_int, .str = set_str};
    ocp_ipopt_set_options(&set, &o, 1, max_iter);
    r->E.last_iter = 0;
    r->E.points_valid = 0;
    r->E.halted = 0;
    double t0 = ocp_clock_ms(), obj = NAN;
    int rs = ocp_reopt_solve(r->app, w->x, r->g, &obj, w->lambda, w->z_L, w->z_U);
    int last = o.n_stages - 1;
    res->stage_iterations[last] = r->E.last_iter;
    res->iterations = r->E.last_iter;
    res->n_stages_run = o.n_stages;
    res->status = rs;
    res->solve_ms = ocp_clock_ms() - t0;
    r->E.points_valid = 0;
    if (ocp_store_results(&r->E, &o, w->x, obj, res, r->g)) {
        ocp_result_free(res);
        snprintf(err, errlen, "out of memory storing the solution");
        return -1;
    }
    return 0;
}
