#include "dsg_design.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dsg_freq.h"
#include "dsg_io.h"
#include "dsg_optimise.h"

int dsg_design_robot(const dsg_gait *g, const double *value, dsg_gait *out, char *err,
                     size_t errlen)
{
    *out = *g;
    const dsg_design *d = &g->design;
    double v[OCP_N_KEYS] = {d->leg_stiffness, d->hip_stiffness, g->contact.F_max, g->contact.gamma,
                            g->contact.delta};
    for (int k = 0; k < d->n_free; k++)
        v[d->free[k].key] = value[k];
    dyn_model_stiffen(&g->model, v[OCP_KEY_LEG_STIFFNESS] - d->leg_stiffness,
                      v[OCP_KEY_HIP_STIFFNESS] - d->hip_stiffness, &out->model);
    const dyn_contact *c = &g->contact;
    double l = c->leg_length;
    switch (c->type) {
    case DYN_GAIT_WALKING:
        return dyn_contact_walking(c->alpha, v[OCP_KEY_F_W], v[OCP_KEY_GAMMA], l, &out->contact,
                                   err, errlen);
    case DYN_GAIT_JOGGING:
        return dyn_contact_jogging(c->alpha, v[OCP_KEY_DELTA], v[OCP_KEY_GAMMA], l, &out->contact,
                                   err, errlen);
    case DYN_GAIT_FREE:
        return 0;
    }
    return 0;
}

/* The optimiser's options for gait g (its own torque bound and iterations). */
static ocp_options gait_options(const dsg_config *cfg, const dsg_gait *g)
{
    ocp_options o = cfg->ocp;
    o.u_max = g->u_max;
    o.max_iter = g->max_iter;
    return o;
}

/* Minimum effort of gait g at period T on its robot (fixed parameters) with the options o;
 * NaN when it does not solve. */
static double effort_at(const dsg_gait *g, ocp_options o, const dsg_row *row, double T)
{
    ocp_problem prob = dsg_gait_problem(g, row);
    prob.period = T;
    ocp_result r;
    char err[256];
    double e = NAN;
    if (ocp_solve(&prob, &o, NULL, &r, err, sizeof err) == 0) {
        if (dsg_status_of_solve(&r) == DSG_STATUS_OK)
            e = r.effort_rms;
        ocp_result_free(&r);
    }
    return e;
}

/* The analysis of the designed robot into row, keeping the row's other columns. */
static int reanalyse(const dsg_gait *designed, dsg_row *row)
{
    dsg_row a;
    int st = dsg_analyze_one(designed, &a);
    row->delta = a.delta;
    row->gamma = a.gamma;
    row->eps = a.eps;
    row->F_max = a.F_max;
    row->area = a.area;
    row->N_df = a.N_df;
    row->omega_lin = a.omega_lin;
    row->omega_inphase = a.omega_inphase;
    row->omega_ql = a.omega_ql;
    row->mode_ql[0] = a.mode_ql[0];
    row->mode_ql[1] = a.mode_ql[1];
    if (st) {
        snprintf(row->status, sizeof row->status, "%s", a.status);
        row->code = a.code;
    }
    return st ? 1 : 0;
}

/* The row's design columns from the designed values. */
static void design_columns(const dsg_design *d, const double *value, const int *at_bound,
                           double effort_design, dsg_row *row)
{
    row->design_period = d->period;
    row->effort_config = d->effort_config;
    row->design_saving = 100.0 * (1.0 - effort_design / d->effort_config);
    size_t off = 0;
    row->design_at_bound[0] = '\0';
    for (int k = 0; k < d->n_free; k++) {
        row->design_value[d->free[k].key] = value[k];
        if (at_bound[k] && off < sizeof row->design_at_bound)
            off += (size_t)snprintf(row->design_at_bound + off, sizeof row->design_at_bound - off,
                                    "%s%s", off ? ";" : "", ocp_key_name(d->free[k].key));
    }
}

/* The design solve of a gait's own design, from warm (may be NULL), cold again if a warm
 * start fails. Returns the ocp_solve status. */
static int own_design_solve(const dsg_job *job, const ocp_warm *warm, const dsg_row *row,
                            ocp_result *res, char *err, size_t errlen)
{
    const dsg_gait *g = job->gait;
    ocp_problem prob = dsg_gait_problem(g, row);
    prob.period = g->design.period;
    prob.leg_stiffness = g->design.leg_stiffness;
    prob.hip_stiffness = g->design.hip_stiffness;
    prob.n_free = g->design.n_free;
    memcpy(prob.free, g->design.free, sizeof prob.free);
    ocp_options o = dsg_job_options(job);
    return dsg_solve_with_fallback(&prob, &o, warm, res, err, errlen);
}

dsg_status dsg_design_gait(const dsg_job *job, const ocp_warm *warm, dsg_row *row, ocp_result *res,
                           dsg_designed *out)
{
    const dsg_gait *g = job->gait;
    dsg_design d = g->design;
    memset(res, 0, sizeof *res);
    out->gait = *g;
    row->design_period = d.period;
    char err[256];
    double value[OCP_N_KEYS] = {0};
    int at_bound[OCP_N_KEYS] = {0};
    double ms = 0.0;
    int iters = 0;
    if (!d.shared) {
        d.effort_config = effort_at(g, dsg_job_options(job), row, d.period);
        if (own_design_solve(job, warm, row, res, err, sizeof err)) {
            dsg_row_set_status(row, DSG_STATUS_OCP_SETUP_FAILED, NULL);
            return row->code;
        }
        if (dsg_status_of_solve(res) != DSG_STATUS_OK) {
            row->effort_config = d.effort_config;
            row->iterations = res->iterations;
            row->solve_ms = res->solve_ms;
            dsg_row_set_status(row, DSG_STATUS_DESIGN, res->status_text);
            return row->code;
        }
        for (int k = 0; k < d.n_free; k++) {
            value[k] = res->free_value[k];
            at_bound[k] = res->free_at_bound[k];
        }
    } else {
        memcpy(value, d.value, sizeof value);
        memcpy(at_bound, d.at_bound, sizeof at_bound);
    }
    if (dsg_design_robot(g, value, &out->gait, err, sizeof err)) {
        out->gait = *g;
        dsg_row_set_status(row, DSG_STATUS_DESIGN_INVALID_ROBOT, NULL);
        return row->code;
    }
    if (reanalyse(&out->gait, row))
        return row->code;
    if (d.shared) {
        /* The shared optimum is, gait by gait, the optimum of its fixed robot. */
        ocp_problem prob = dsg_gait_problem(&out->gait, row);
        prob.period = d.period;
        ocp_options o = dsg_job_options(job);
        if (ocp_solve(&prob, &o, NULL, res, err, sizeof err)) {
            dsg_row_set_status(row, DSG_STATUS_OCP_SETUP_FAILED, NULL);
            return row->code;
        }
    }
    iters += res->iterations;
    ms += res->solve_ms;
    row->omega_opt = res->omega_opt;
    row->T_opt = res->T_opt;
    row->effort_rms = res->effort_rms;
    row->iterations = iters;
    row->solve_ms = ms;
    row->defect_exact = res->defect_exact;
    design_columns(&d, value, at_bound, res->effort_rms, row);
    dsg_row_set_status_text(row, res->status_text);
    return row->code;
}

const char *const dsg_design_files[] = {"design.csv", "design_gaits.csv", NULL};

/* DIR/design.csv: key,value,lower,upper,at_bound per free key. */
static int write_design_csv(const char *dir, dsg_sink *sink, const dsg_shared_design *s,
                            const ocp_result *r, char *err, size_t errlen)
{
    dsg_afile af = {0};
    if (dsg_afile_open_to(&af, sink, dir, dsg_design_files[0], err, errlen))
        return -1;
    fputs("key,value,lower,upper,at_bound\n", af.f);
    for (int k = 0; k < s->n_free; k++) {
        const double v[3] = {r->free_value[k], s->free[k].lo, s->free[k].hi};
        fprintf(af.f, "%s,", ocp_key_name(s->free[k].key));
        dsg_put_nums(af.f, v, 3);
        fprintf(af.f, ",%d\n", r->free_at_bound[k]);
    }
    return dsg_afile_commit(&af, err, errlen);
}

/* DIR/design_gaits.csv: gait,period,weight,effort_design,effort_config,omega_ql_design. */
static int write_design_gaits_csv(const char *dir, dsg_sink *sink, const dsg_config *cfg,
                                  const ocp_result *res, const double *effort_config,
                                  const double *omega_ql, char *err, size_t errlen)
{
    const dsg_shared_design *s = &cfg->shared_design;
    dsg_afile af = {0};
    if (dsg_afile_open_to(&af, sink, dir, dsg_design_files[1], err, errlen))
        return -1;
    fputs("gait,period,weight,effort_design,effort_config,omega_ql_design\n", af.f);
    for (int k = 0; k < s->n_gaits; k++) {
        const double v[5] = {s->period[k], s->weight[k], res[k].effort_rms, effort_config[k],
                             omega_ql[k]};
        fprintf(af.f, "%s,", cfg->gaits[s->gait[k]].name);
        dsg_put_nums(af.f, v, 5);
        fputc('\n', af.f);
    }
    return dsg_afile_commit(&af, err, errlen);
}

int dsg_design_shared(dsg_config *cfg, dsg_row *rows, const char *dir, dsg_sink *sink, char *err,
                      size_t errlen)
{
    dsg_shared_design *s = &cfg->shared_design;
    int n = s->n_gaits;
    if (n == 0)
        return 0;
    ocp_problem probs[DSG_SHARED_MAX];
    ocp_result res[DSG_SHARED_MAX];
    double effort_config[DSG_SHARED_MAX], omega_ql[DSG_SHARED_MAX];
    memset(probs, 0, sizeof probs);
    memset(res, 0, sizeof res);
    ocp_options o = cfg->ocp;
    int ready = 1;
    for (int k = 0; k < n; k++) {
        int gi = s->gait[k];
        const dsg_gait *g = &cfg->gaits[gi];
        ready &= rows[gi].code == DSG_STATUS_OK;
        probs[k] = dsg_ocp_problem(cfg, gi, &rows[gi]);
        probs[k].period = s->period[k];
        probs[k].leg_stiffness = g->design.leg_stiffness;
        probs[k].hip_stiffness = g->design.hip_stiffness;
        effort_config[k] =
            ready ? effort_at(g, gait_options(cfg, g), &rows[gi], s->period[k]) : NAN;
        /* One torque bound for the joint problem: the tightest of the gaits'. */
        o.u_max = k ? fmin(o.u_max, g->u_max) : g->u_max;
    }
    char why[256];
    const char *fail = NULL; /* what follows "design:" in the status */
    if (!ready)
        fail = "gait_not_analysed";
    else if (ocp_solve_shared(probs, s->weight, n, s->free, s->n_free, &o, NULL, res, why,
                              sizeof why))
        fail = "setup_failed";
    else if (dsg_status_of_solve(&res[0]) != DSG_STATUS_OK)
        fail = res[0].status_text;
    for (int k = 0; k < n; k++) {
        dsg_gait *g = &cfg->gaits[s->gait[k]];
        dsg_row *row = &rows[s->gait[k]];
        g->design.effort_config = effort_config[k];
        row->design_period = s->period[k];
        row->effort_config = effort_config[k];
        omega_ql[k] = NAN;
        if (fail) {
            dsg_row_set_status(row, DSG_STATUS_DESIGN, fail);
            continue;
        }
        for (int j = 0; j < s->n_free; j++) {
            g->design.value[j] = res[0].free_value[j];
            g->design.at_bound[j] = res[0].free_at_bound[j];
        }
        dsg_gait designed;
        if (dsg_design_robot(g, g->design.value, &designed, why, sizeof why) == 0) {
            dsg_row a;
            if (dsg_analyze_one(&designed, &a) == 0)
                omega_ql[k] = a.omega_ql;
        }
    }
    int st = 0;
    if (!fail &&
        (write_design_csv(dir, sink, s, &res[0], err, errlen) ||
         write_design_gaits_csv(dir, sink, cfg, res, effort_config, omega_ql, err, errlen)))
        st = -1;
    for (int k = 0; k < n; k++)
        ocp_result_free(&res[k]);
    return st ? -1 : fail ? 1 : 0;
}
