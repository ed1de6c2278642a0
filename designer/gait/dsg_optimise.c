#include "dsg_optimise.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

ocp_problem dsg_gait_problem(const dsg_gait *g, const dsg_row *row)
{
    const dyn_motor *m = &g->actuation.motor;
    double kn = m->gear_ratio * m->torque_constant;
    return (ocp_problem){.model = &g->model,
                         .copper = kn > 0.0 ? m->resistance / (kn * kn) : 0.0,
                         .contact = &g->contact,
                         .omega_guess = row->omega_ql,
                         .mode = {row->mode_ql[0], row->mode_ql[1]},
                         .actuation = g->actuation.type};
}

ocp_problem dsg_ocp_problem(const dsg_config *cfg, int gi, const dsg_row *row)
{
    return dsg_gait_problem(&cfg->gaits[gi], row);
}

int dsg_solve_with_fallback(const ocp_problem *prob, const ocp_options *opt, const ocp_warm *warm,
                            ocp_result *res, char *err, size_t errlen)
{
    ocp_options o = *opt;
    if (warm && o.max_iter > DSG_WARM_MAX_ITER)
        o.max_iter = DSG_WARM_MAX_ITER;
    memset(res, 0, sizeof *res);
    int st = ocp_solve(prob, &o, warm, res, err, errlen);
    if (!warm || (!st && dsg_status_of_solve(res) == DSG_STATUS_OK) || ocp_halted(opt))
        return st;
    int it = st ? 0 : res->iterations;
    double ms = st ? 0.0 : res->solve_ms;
    ocp_result_free(res);
    memset(res, 0, sizeof *res);
    st = ocp_solve(prob, opt, NULL, res, err, errlen);
    res->iterations += it;
    res->solve_ms += ms;
    return st;
}

dsg_status dsg_optimise_gait(const dsg_job *job, const ocp_warm *warm, dsg_row *row,
                             ocp_result *res)
{
    ocp_options opt = dsg_job_options(job);
    ocp_problem prob = dsg_gait_problem(job->gait, row);
    char err[512];
    if (dsg_solve_with_fallback(&prob, &opt, warm, res, err, sizeof err)) {
        dsg_row_set_status(row, DSG_STATUS_OCP_SETUP_FAILED, NULL);
        return row->code;
    }
    /* A solve halted by its time budget (or a stop) ends wherever it was, often the
     * initial guess: its numbers are not results, the columns stay empty (NaN). */
    dsg_status code = dsg_status_of_solve(res);
    int halted = dsg_status_halted(code);
    row->omega_opt = halted ? NAN : res->omega_opt;
    row->T_opt = halted ? NAN : res->T_opt;
    row->effort_rms = halted ? NAN : res->effort_rms;
    row->iterations = res->iterations;
    row->solve_ms = res->solve_ms;
    row->defect_exact = halted ? NAN : res->defect_exact;
    dsg_row_set_status_text(row, res->status_text);
    return code;
}

int dsg_torque_needed(const dsg_job *job, const dsg_row *row, double *peak, double *rms)
{
    *peak = *rms = NAN;
    ocp_options opt = dsg_job_options(job);
    opt.u_max = 1e9; /* the bound lifted: the largest the config accepts */
    ocp_problem prob = dsg_gait_problem(job->gait, row);
    ocp_result res;
    memset(&res, 0, sizeof res);
    char err[256];
    int st = ocp_solve(&prob, &opt, NULL, &res, err, sizeof err);
    /* On the period bracket the torque still answers the question. */
    dsg_status code = st ? DSG_STATUS_OCP_SETUP_FAILED : dsg_status_of_solve(&res);
    if (code == DSG_STATUS_OK || code == DSG_STATUS_OCP_PERIOD_AT_BOUND) {
        *rms = res.effort_rms;
        *peak = 0.0;
        for (int p = 0; p < res.n_points; p++)
            *peak = fmax(*peak, fmax(fabs(res.u[p][0]), fabs(res.u[p][1])));
    }
    ocp_result_free(&res);
    return isnan(*peak) ? -1 : 0;
}
