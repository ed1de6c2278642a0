#include "dsg_resonance.h"

#include "dsg_energy.h"
#include "dsg_optimise.h"
#include "ocp_resolve.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void dsg_resonance_grid(double omega_opt, double from, double to, int n, double *omega)
{
    for (int k = 0; k < n; k++)
        omega[k] = omega_opt * (n > 1 ? from + (to - from) * k / (n - 1) : 0.5 * (from + to));
}

/* A continuation's last solved points, the latest first, at their periods, each marked
 * when it was reached across a kink (below). */
enum { CHAIN_MAX = DSG_RESONANCE_MAX_ORDER + 1 };
typedef struct {
    int n;
    const ocp_warm *w[CHAIN_MAX];
    double T[CHAIN_MAX];
    int rough[CHAIN_MAX];
} chain;

static void chain_push(chain *ch, const ocp_warm *w, double T, int rough)
{
    for (int j = (ch->n < CHAIN_MAX ? ch->n : CHAIN_MAX - 1); j > 0; j--) {
        ch->w[j] = ch->w[j - 1];
        ch->T[j] = ch->T[j - 1];
        ch->rough[j] = ch->rough[j - 1];
    }
    ch->w[0] = w;
    ch->T[0] = T;
    ch->rough[0] = rough;
    if (ch->n < CHAIN_MAX)
        ch->n++;
}

/* A solve from a polynomial start on a smooth stretch of the curve takes at most this many
 * iterations; one that took more was reached across a kink (the gait's contact changing
 * shape), which no polynomial through it and the points before spans: extrapolating over
 * it can land in another local optimum than the neighbour's (jogging near 0.7 omega_opt). */
enum { SMOOTH_ITERATIONS = 2 };

/* The start of the solve at period T: the polynomial of degree `order` or less in T through
 * the chain's latest points (Lagrange form), else its latest point. The points are those
 * reached smoothly (all but the oldest not marked rough), none closer to another than a
 * quarter of T - T_0 (their difference would amplify solver noise). *start is then buf or
 * ch->w[0], *degree the polynomial's (0: the latest point). Returns 0 or -1 without
 * memory. */
static int predict(const chain *ch, double T, int order, ocp_warm *buf, const ocp_warm **start,
                   int *degree)
{
    *start = ch->n ? ch->w[0] : NULL;
    *degree = 0;
    int k = 1;
    double gap = 0.25 * fabs(T - ch->T[0]);
    for (; k < ch->n && k <= order; k++) {
        if (ch->rough[k - 1])
            break;
        int ok = 1;
        for (int j = 0; j < k; j++)
            ok &= fabs(ch->T[k] - ch->T[j]) >= gap;
        if (!ok)
            break;
    }
    if (k < 2)
        return 0;
    double c[CHAIN_MAX];
    for (int j = 0; j < k; j++) {
        c[j] = 1.0;
        for (int i = 0; i < k; i++)
            if (i != j)
                c[j] *= (T - ch->T[i]) / (ch->T[j] - ch->T[i]);
    }
    if (ocp_warm_combine(buf, k, ch->w, c))
        return -1;
    *degree = k - 1;
    *start = buf;
    return 0;
}

/* One fixed-period solve at omega from `warm` (NULL: cold); if that fails, from
 * `fallback` (unless NULL or the same), then cold. The warm start that a solved point
 * hands on is kept in `out` (left as it was when the solve failed). */
static int solve_at(const ocp_problem *prob, const ocp_options *opt, ocp_resolver *rs, double omega,
                    const ocp_warm *warm, const ocp_warm *fallback, dsg_resonance_point *pt,
                    ocp_warm *out, char *err, size_t errlen)
{
    ocp_options o = *opt;
    o.fixed_period = 2.0 * M_PI / omega;
    *pt = (dsg_resonance_point){
        .omega = omega, .T = o.fixed_period, .effort_rms = NAN, .work_pos = NAN, .cot = NAN};
    const char *halt = ocp_halted(opt);
    if (halt) {
        pt->code =
            dsg_status_write(pt->status_text, sizeof pt->status_text, dsg_status_parse(halt), NULL);
        return 0;
    }
    const ocp_warm *tries[3];
    int n_tries = 0;
    tries[n_tries++] = warm;
    if (warm && fallback && fallback != warm)
        tries[n_tries++] = fallback;
    if (warm)
        tries[n_tries++] = NULL;
    ocp_result res = {0};
    int ok = 0;
    for (int t = 0; t < n_tries && !ok; t++) {
        if (t > 0) {
            if (ocp_halted(opt))
                break;
            ocp_result_free(&res);
        }
        /* As along a sweep: a neighbour one grid step away converges in a handful of
         * iterations, and one that does not is restarted rather than left to wander. */
        o.max_iter = tries[t] && opt->max_iter > 100 ? 100 : opt->max_iter;
        /* A warm start by the curve's resolver (one Ipopt set-up for the curve), a cold
         * one by the whole continuation. */
        int fail = tries[t] && rs ? ocp_resolver_solve(rs, o.fixed_period, tries[t], o.max_iter,
                                                       &res, err, errlen)
                                  : ocp_solve(prob, &o, tries[t], &res, err, errlen);
        if (fail)
            return -1;
        pt->iterations += res.iterations;
        pt->solve_ms += res.solve_ms;
        ok = dsg_status_of_solve(&res) == DSG_STATUS_OK;
    }
    snprintf(pt->status_text, sizeof pt->status_text, "%s", res.status_text);
    pt->code = dsg_status_of_solve(&res);
    if (ok) {
        pt->effort_rms = res.effort_rms;
        pt->work_pos = dsg_energy_work_pos(prob->actuation, &res);
        if (out && ocp_warm_copy(out, &res.warm)) {
            ocp_result_free(&res);
            snprintf(err, errlen, "out of memory for a warm start");
            return -1;
        }
    }
    ocp_result_free(&res);
    return 0;
}

/* One solve at omega from the chain's prediction (falling back to its latest point); the
 * solved point, if any, is kept in `out`, *rough says whether it was reached across a
 * kink. */
static int solve_next(const ocp_problem *prob, const ocp_options *opt, ocp_resolver *rs, int order,
                      const chain *ch, double omega, ocp_warm *pred, dsg_resonance_point *pt,
                      ocp_warm *out, int *rough, char *err, size_t errlen)
{
    const ocp_warm *start;
    int degree;
    if (predict(ch, 2.0 * M_PI / omega, order, pred, &start, &degree)) {
        snprintf(err, errlen, "out of memory for a warm start");
        return -1;
    }
    int st = solve_at(prob, opt, rs, omega, start, ch->n ? ch->w[0] : NULL, pt, out, err, errlen);
    /* From the last point alone a steep stretch takes 3 iterations too: only a polynomial's
     * miss tells a kink. */
    *rough = pt->iterations > SMOOTH_ITERATIONS && degree >= 1;
    return st;
}

/* Continues the chain from omega_from (its latest point's frequency) to omega in steps of
 * at most `step`; pt is the last point, its iterations and time those of all steps. */
static int walk_to(const ocp_problem *prob, const ocp_options *opt, ocp_resolver *rs, int order,
                   chain ch, double omega_from, double omega, double step, dsg_resonance_point *pt,
                   char *err, size_t errlen)
{
    int steps = step > 0.0 ? (int)ceil(fabs(omega - omega_from) / step - 1e-9) : 1;
    if (steps < 1)
        steps = 1;
    int it = 0, st = 0;
    double ms = 0.0;
    /* Buffers for the chain's points and the one being solved. */
    ocp_warm buf[CHAIN_MAX + 1] = {{0}}, pred = {0};
    for (int s = 1; s <= steps && !st; s++) {
        double om = s == steps ? omega : omega_from + (omega - omega_from) * s / steps;
        ocp_warm *out = &buf[0];
        for (int k = 0; k <= CHAIN_MAX; k++) {
            int used = 0;
            for (int j = 0; j < ch.n; j++)
                used |= ch.w[j] == &buf[k];
            if (!used)
                out = &buf[k];
        }
        int rough;
        st = solve_next(prob, opt, rs, order, &ch, om, &pred, pt, out, &rough, err, errlen);
        it += pt->iterations;
        ms += pt->solve_ms;
        if (!st && pt->code == DSG_STATUS_OK)
            chain_push(&ch, out, pt->T, rough);
    }
    pt->iterations = it;
    pt->solve_ms = ms;
    for (int k = 0; k <= CHAIN_MAX; k++)
        ocp_warm_free(&buf[k]);
    ocp_warm_free(&pred);
    return st;
}

/* The up to `order` + 1 solved grid points nearest om, the nearest latest (none: an empty
 * chain). */
static chain nearest_chain(int n, const double *omega, const ocp_warm *w,
                           const dsg_resonance_point *pts, const int *rough, double om, int order)
{
    int near[CHAIN_MAX], k_near = 0;
    while (k_near < CHAIN_MAX && k_near <= order) {
        int best = -1;
        for (int k = 0; k < n; k++) {
            int free = w[k].n > 0;
            for (int j = 0; j < k_near; j++)
                free &= near[j] != k;
            if (free && (best < 0 || fabs(omega[k] - om) < fabs(omega[best] - om)))
                best = k;
        }
        if (best < 0)
            break;
        near[k_near++] = best;
    }
    chain ch = {0};
    for (int j = k_near - 1; j >= 0; j--)
        chain_push(&ch, &w[near[j]], pts[near[j]].T, rough[near[j]]);
    return ch;
}

int dsg_resonance_solve_with(int order, const ocp_problem *prob, const ocp_options *opt,
                             const ocp_result *optimum, int n, const double *omega,
                             dsg_resonance_point *pts, int n_extra, const double *extra,
                             dsg_resonance_point *extra_pts, char *err, size_t errlen)
{
    ocp_warm *w = calloc((size_t)(n > 0 ? n : 1), sizeof *w), pred = {0};
    int *rough = calloc((size_t)(n > 0 ? n : 1), sizeof *rough);
    if (order > DSG_RESONANCE_MAX_ORDER)
        order = DSG_RESONANCE_MAX_ORDER;
    if (!w || !rough) {
        free(w);
        free(rough);
        snprintf(err, errlen, "out of memory for %d warm starts", n);
        return -1;
    }
    int c = 0, st = 0;
    /* Without a resolver (a problem of its own period or free parameters), ocp_solve. */
    char rs_err[256];
    ocp_resolver *rs = ocp_resolver_new(prob, opt, rs_err, sizeof rs_err);
    for (int k = 1; k < n; k++)
        if (fabs(omega[k] - optimum->omega_opt) < fabs(omega[c] - optimum->omega_opt))
            c = k;
    const chain from_optimum = {.n = 1, .w = {&optimum->warm}, .T = {optimum->T_opt}};
    if (n > 0)
        st = solve_next(prob, opt, rs, order, &from_optimum, omega[c], &pred, &pts[c], &w[c],
                        &rough[c], err, errlen);
    /* Outward, one step on each side in turn: each point from the solved ones nearest it,
     * so that the first steps on one side use the other's too. */
    for (int j = 1; j < n && !st; j++)
        for (int side = -1; side <= 1 && !st; side += 2) {
            int k = c + side * j;
            if (k < 0 || k >= n)
                continue;
            chain ch = nearest_chain(n, omega, w, pts, rough, omega[k], order);
            st = solve_next(prob, opt, rs, order, ch.n ? &ch : &from_optimum, omega[k], &pred,
                            &pts[k], &w[k], &rough[k], err, errlen);
        }
    /* Without a grid, the steps of the default band (1 % of omega_opt). */
    double step = n > 1 ? fabs(omega[n - 1] - omega[0]) / (n - 1) : 0.01 * optimum->omega_opt;
    for (int e = 0; e < n_extra && !st; e++) {
        if (!isfinite(extra[e])) {
            extra_pts[e] = (dsg_resonance_point){
                .omega = extra[e], .T = NAN, .effort_rms = NAN, .work_pos = NAN, .cot = NAN};
            extra_pts[e].code =
                dsg_status_write(extra_pts[e].status_text, sizeof extra_pts[e].status_text,
                                 DSG_STATUS_NO_FREQUENCY, NULL);
            continue;
        }
        /* Inside the band the nearest points bracket extra[e]. */
        chain ch = nearest_chain(n, omega, w, pts, rough, extra[e], order);
        double om0 = optimum->omega_opt;
        if (ch.n)
            om0 = 2.0 * M_PI / ch.T[0];
        else
            ch = from_optimum;
        st = walk_to(prob, opt, rs, order, ch, om0, extra[e], step, &extra_pts[e], err, errlen);
    }
    ocp_resolver_free(rs);
    for (int k = 0; k < n; k++)
        ocp_warm_free(&w[k]);
    free(w);
    free(rough);
    ocp_warm_free(&pred);
    return st;
}

int dsg_resonance_solve(const ocp_problem *prob, const ocp_options *opt, const ocp_result *optimum,
                        int n, const double *omega, dsg_resonance_point *pts, int n_extra,
                        const double *extra, dsg_resonance_point *extra_pts, char *err,
                        size_t errlen)
{
    return dsg_resonance_solve_with(DSG_RESONANCE_ORDER, prob, opt, optimum, n, omega, pts, n_extra,
                                    extra, extra_pts, err, errlen);
}

dsg_status dsg_resonance_gait(const dsg_job *job, const ocp_result *res, dsg_row *row,
                              dsg_resonance_curve *curve)
{
    const dsg_resonance_band *b = job->resonance;
    *curve = (dsg_resonance_curve){0};
    if (b->points <= 0)
        return DSG_STATUS_OK;
    const dsg_gait *g = job->gait;
    ocp_options opt = dsg_job_options(job);
    ocp_problem prob = dsg_gait_problem(g, row);
    double *omega = malloc((size_t)b->points * sizeof *omega);
    curve->pts = calloc((size_t)b->points, sizeof *curve->pts);
    char err[512];
    int st = 0;
    if (!omega || !curve->pts) {
        dsg_row_set_status(row, DSG_STATUS_RESONANCE, "out_of_memory");
        st = 1;
    } else {
        curve->n = b->points;
        dsg_resonance_grid(res->omega_opt, b->from, b->to, b->points, omega);
        const double extra[3] = {row->omega_lin, row->omega_ql, row->omega_nl};
        dsg_resonance_point at[3];
        if (dsg_resonance_solve(&prob, &opt, res, b->points, omega, curve->pts, 3, extra, at, err,
                                sizeof err)) {
            dsg_row_set_status(row, DSG_STATUS_RESONANCE, "setup_failed");
            st = 1;
        } else {
            /* The curve in cost of transport: what the natural frequency is worth in energy. */
            for (int k = 0; k < curve->n; k++)
                curve->pts[k].cot = dyn_energy_cot(curve->pts[k].work_pos, g->leg_mass, g->gravity,
                                                   g->model.leg_length, g->contact.alpha);
            row->effort_at_lin = at[0].effort_rms;
            row->effort_at_ql = at[1].effort_rms;
            row->effort_at_nl = at[2].effort_rms;
        }
    }
    free(omega);
    if (st)
        dsg_resonance_curve_free(curve);
    return st ? row->code : DSG_STATUS_OK;
}

void dsg_resonance_curve_free(dsg_resonance_curve *curve)
{
    free(curve->pts);
    *curve = (dsg_resonance_curve){0};
}
