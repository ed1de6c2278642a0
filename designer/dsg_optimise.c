#include "dsg_optimise.h"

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
        snprintf(row->status, sizeof row->status, "ocp:setup_failed");
        return 1;
    }
    row->omega_opt = res->omega_opt;
    row->T_opt = res->T_opt;
    row->effort_rms = res->effort_rms;
    row->iterations = res->iterations;
    row->solve_ms = res->solve_ms;
    row->defect_exact = res->defect_exact;
    snprintf(row->status, sizeof row->status, "%s", res->status_text);
    return strcmp(res->status_text, "ok") != 0;
}
