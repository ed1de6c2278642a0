#include "dsg_optimise.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

ocp_problem dsg_ocp_problem(const dsg_config *cfg, int gi, const dsg_row *row)
{
    const dyn_motor *m = &cfg->gaits[gi].actuation.motor;
    double kn = m->gear_ratio * m->torque_constant;
    return (ocp_problem){.model = &cfg->gaits[gi].model,
                         .copper = kn > 0.0 ? m->resistance / (kn * kn) : 0.0,
                         .contact = &cfg->gaits[gi].contact,
                         .omega_guess = row->omega_ql,
                         .mode = {row->mode_ql[0], row->mode_ql[1]},
                         .actuation = cfg->gaits[gi].actuation.type};
}

int dsg_optimise_gait(const dsg_config *cfg, int gi, const ocp_warm *warm, dsg_row *row,
                      ocp_result *res)
{
    const dsg_gait *g = &cfg->gaits[gi];
    memset(res, 0, sizeof *res);
    ocp_options opt = cfg->ocp;
    opt.u_max = g->u_max;
    opt.max_iter = g->max_iter;
    /* From a solved neighbour a gait converges in a handful of iterations; one that does
     * not is restarted cold (dsg_run_gait) rather than left to wander. */
    if (warm && opt.max_iter > 100)
        opt.max_iter = 100;
    ocp_problem prob = dsg_ocp_problem(cfg, gi, row);
    char err[512];
    if (ocp_solve(&prob, &opt, warm, res, err, sizeof err)) {
        dsg_row_set_status(row, DSG_STATUS_OCP_SETUP_FAILED, NULL);
        return 1;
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
    return code != DSG_STATUS_OK;
}

int dsg_torque_needed(const dsg_config *cfg, int gi, const dsg_row *row, double *peak, double *rms)
{
    *peak = *rms = NAN;
    ocp_options opt = cfg->ocp;
    opt.u_max = 1e9; /* the bound lifted: the largest the config accepts */
    opt.max_iter = cfg->gaits[gi].max_iter;
    ocp_problem prob = dsg_ocp_problem(cfg, gi, row);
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
