#include "dsg_resonance.h"

#include "dsg_optimise.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void dsg_resonance_grid(double omega_opt, double from, double to, int n, double *omega)
{
    for (int k = 0; k < n; k++)
        omega[k] = omega_opt * (n > 1 ? from + (to - from) * k / (n - 1) : 0.5 * (from + to));
}

/* One fixed-period solve at omega from `warm` (NULL: cold). The warm start that a solved
 * point hands on is kept in `out` (left as it was when the solve failed). */
static int solve_at(const ocp_problem *prob, const ocp_options *opt, double omega,
                    const ocp_warm *warm, dsg_resonance_point *pt, ocp_warm *out, char *err,
                    size_t errlen)
{
    ocp_options o = *opt;
    o.fixed_period = 2.0 * M_PI / omega;
    /* As along a sweep: a neighbour one grid step away converges in a handful of
     * iterations, and one that does not is restarted cold rather than left to wander. */
    if (warm && o.max_iter > 100)
        o.max_iter = 100;
    *pt = (dsg_resonance_point){.omega = omega, .T = o.fixed_period, .effort_rms = NAN};
    const char *halt = ocp_halted(opt);
    if (halt) {
        snprintf(pt->status_text, sizeof pt->status_text, "%s", halt);
        return 0;
    }
    ocp_result res;
    if (ocp_solve(prob, &o, warm, &res, err, errlen))
        return -1;
    pt->iterations = res.iterations;
    pt->solve_ms = res.solve_ms;
    int ok = strcmp(res.status_text, "ok") == 0;
    if (!ok && warm && !ocp_halted(opt)) {
        ocp_result_free(&res);
        o.max_iter = opt->max_iter;
        if (ocp_solve(prob, &o, NULL, &res, err, errlen))
            return -1;
        pt->iterations += res.iterations;
        pt->solve_ms += res.solve_ms;
        ok = strcmp(res.status_text, "ok") == 0;
    }
    snprintf(pt->status_text, sizeof pt->status_text, "%s", res.status_text);
    if (ok) {
        pt->effort_rms = res.effort_rms;
        if (out && ocp_warm_copy(out, &res.warm)) {
            ocp_result_free(&res);
            snprintf(err, errlen, "out of memory for a warm start");
            return -1;
        }
    }
    ocp_result_free(&res);
    return 0;
}

/* Continues from warm start w (at omega_from) to omega in steps of at most `step`; w ends
 * at the last solved point. */
static int walk_to(const ocp_problem *prob, const ocp_options *opt, ocp_warm *w, double omega_from,
                   double omega, double step, dsg_resonance_point *pt, char *err, size_t errlen)
{
    int steps = step > 0.0 ? (int)ceil(fabs(omega - omega_from) / step - 1e-9) : 1;
    if (steps < 1)
        steps = 1;
    int it = 0;
    double ms = 0.0;
    for (int s = 1; s <= steps; s++) {
        double om = s == steps ? omega : omega_from + (omega - omega_from) * s / steps;
        if (solve_at(prob, opt, om, w->n ? w : NULL, pt, w, err, errlen))
            return -1;
        it += pt->iterations;
        ms += pt->solve_ms;
    }
    pt->iterations = it;
    pt->solve_ms = ms;
    return 0;
}

int dsg_resonance_solve(const ocp_problem *prob, const ocp_options *opt, const ocp_result *optimum,
                        int n, const double *omega, dsg_resonance_point *pts, int n_extra,
                        const double *extra, dsg_resonance_point *extra_pts, char *err,
                        size_t errlen)
{
    ocp_warm *w = calloc((size_t)(n > 0 ? n : 1), sizeof *w);
    if (!w) {
        snprintf(err, errlen, "out of memory for %d warm starts", n);
        return -1;
    }
    int c = 0, st = 0;
    for (int k = 1; k < n; k++)
        if (fabs(omega[k] - optimum->omega_opt) < fabs(omega[c] - optimum->omega_opt))
            c = k;
    if (n > 0)
        st = solve_at(prob, opt, omega[c], &optimum->warm, &pts[c], &w[c], err, errlen);
    /* Outward in both directions, each point from the last solved one on its side. */
    for (int dir = -1; dir <= 1 && !st && n > 0; dir += 2) {
        const ocp_warm *from = w[c].n ? &w[c] : &optimum->warm;
        for (int k = c + dir; k >= 0 && k < n && !st; k += dir) {
            st = solve_at(prob, opt, omega[k], from, &pts[k], &w[k], err, errlen);
            if (w[k].n)
                from = &w[k];
        }
    }
    /* Without a grid, the steps of the default band (1 % of omega_opt). */
    double step = n > 1 ? fabs(omega[n - 1] - omega[0]) / (n - 1) : 0.01 * optimum->omega_opt;
    for (int e = 0; e < n_extra && !st; e++) {
        int near = -1;
        for (int k = 0; k < n; k++)
            if (w[k].n && (near < 0 || fabs(omega[k] - extra[e]) < fabs(omega[near] - extra[e])))
                near = k;
        if (!isfinite(extra[e])) {
            extra_pts[e] = (dsg_resonance_point){.omega = extra[e], .T = NAN, .effort_rms = NAN};
            snprintf(extra_pts[e].status_text, sizeof extra_pts[e].status_text, "no_frequency");
            continue;
        }
        ocp_warm walk = {0};
        double om0 = near >= 0 ? omega[near] : optimum->omega_opt;
        st = ocp_warm_copy(&walk, near >= 0 ? &w[near] : &optimum->warm);
        if (st)
            snprintf(err, errlen, "out of memory for a warm start");
        else
            st = walk_to(prob, opt, &walk, om0, extra[e], step, &extra_pts[e], err, errlen);
        ocp_warm_free(&walk);
    }
    for (int k = 0; k < n; k++)
        ocp_warm_free(&w[k]);
    free(w);
    return st;
}

int dsg_resonance_gait(const dsg_config *cfg, int gi, const ocp_result *res, dsg_row *row,
                       dsg_resonance_curve *curve)
{
    const dsg_resonance_band *b = &cfg->resonance;
    *curve = (dsg_resonance_curve){0};
    if (b->points <= 0)
        return 0;
    const dsg_gait *g = &cfg->gaits[gi];
    ocp_options opt = cfg->ocp;
    opt.u_max = g->u_max;
    opt.max_iter = g->max_iter;
    ocp_problem prob = dsg_ocp_problem(cfg, gi, row);
    double *omega = malloc((size_t)b->points * sizeof *omega);
    curve->pts = calloc((size_t)b->points, sizeof *curve->pts);
    char err[512];
    int st = 0;
    if (!omega || !curve->pts) {
        snprintf(row->status, sizeof row->status, "resonance:out_of_memory");
        st = 1;
    } else {
        curve->n = b->points;
        dsg_resonance_grid(res->omega_opt, b->from, b->to, b->points, omega);
        const double extra[3] = {row->omega_lin, row->omega_ql, row->omega_nl};
        dsg_resonance_point at[3];
        if (dsg_resonance_solve(&prob, &opt, res, b->points, omega, curve->pts, 3, extra, at, err,
                                sizeof err)) {
            snprintf(row->status, sizeof row->status, "resonance:setup_failed");
            st = 1;
        } else {
            row->effort_at_lin = at[0].effort_rms;
            row->effort_at_ql = at[1].effort_rms;
            row->effort_at_nl = at[2].effort_rms;
        }
    }
    free(omega);
    if (st)
        dsg_resonance_curve_free(curve);
    return st;
}

void dsg_resonance_curve_free(dsg_resonance_curve *curve)
{
    free(curve->pts);
    *curve = (dsg_resonance_curve){0};
}
