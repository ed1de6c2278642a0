#include <math.h>
#include <string.h>
#include <unistd.h>

#include "dsg_io.h"
#include "dsg_pipeline.h"
#include "dyn_natural.h"

/* Normal force of the exact model (2): phi(q) while the leg swings backward, else 0. */
static double normal_force(const dyn_contact *c, double q, double v)
{
    return v < 0.0 ? dyn_contact_force(c, q) : 0.0;
}

int dsg_write_gait_csv(const char *dir, const char *name, const dsg_gait *g, const ocp_result *res,
                       char *err, size_t errlen)
{
    char file[256];
    snprintf(file, sizeof file, "%s.csv", name);
    dsg_afile af = {0};
    if (dsg_afile_open(&af, dir, file, err, errlen))
        return -1;
    fputs("t,q1,q2,dq1,dq2,u1,u2,phi1,phi2\n", af.f);
    /* One full cycle, both ends included, several samples per mesh interval. */
    int n = 8 * res->intervals > 400 ? 8 * res->intervals : 400;
    for (int k = 0; k <= n; k++) {
        double t = res->T_opt * k / n, x[4], u[2];
        ocp_sample(res, k == n ? res->T_opt * (1.0 - 1e-15) : t, x, u);
        if (k == n) {
            /* The cycle closes on its start. */
            x[0] = g->contact.alpha;
            x[1] = -g->contact.alpha;
            x[2] = x[3] = 0.0;
        }
        fprintf(af.f, "%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g\n", t, x[0], x[1],
                x[2], x[3], u[0], u[1], normal_force(&g->contact, x[0], x[2]),
                normal_force(&g->contact, x[1], x[3]));
    }
    return dsg_afile_commit(&af, err, errlen);
}

ocp_problem dsg_ocp_problem(const dsg_config *cfg, int gi, const dsg_row *row)
{
    return (ocp_problem){.model = &cfg->model,
                         .contact = &cfg->gaits[gi].contact,
                         .omega_guess = row->omega_ql,
                         .mode = {row->mode_ql[0], row->mode_ql[1]}};
}

int dsg_optimise_gait(const dsg_config *cfg, int gi, const char *dir, const ocp_warm *warm,
                      dsg_row *row, ocp_result *res)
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
    /* Only a solved gait has a trajectory file (the summary row says why not). */
    if (strcmp(res->status_text, "ok") != 0)
        return 1;
    if (dsg_write_gait_csv(dir, g->name, g, res, err, sizeof err)) {
        snprintf(row->status, sizeof row->status, "io:cannot_write_gait_csv");
        return 1;
    }
    return strcmp(res->status_text, "ok") != 0;
}

const char *dsg_sim_reason(int s, const char *if_ok)
{
    return s == DYN_SIM_SLIDING ? "sliding"
           : s == DYN_SIM_LIMIT ? "sim:limit"
           : s == DYN_SIM_OK    ? if_ok
                                : "sim:solver_error";
}

int dsg_natural_gait(const dsg_config *cfg, int gi, dsg_row *row)
{
    const dsg_gait *g = &cfg->gaits[gi];
    dyn_sim_stats st;
    dyn_sim_status s = dyn_measure_omega_nl(&cfg->model, &g->contact, row->mode_ql, row->omega_ql,
                                            10, &row->omega_nl, &row->amp_nl, &row->nl_spread, &st);
    row->sim_events = st.events;
    row->sim_steps = st.steps;
    row->sim_rhs = st.rhs_evals;
    row->sim_jac = st.jac_evals;
    /* A natural oscillation that has not settled on one periodic orbit (1 %) is not the
     * gait: its frequency is reported, but as a failure. */
    if (s == DYN_SIM_OK && !isnan(row->omega_nl) && row->nl_spread < 0.01)
        return 0;
    snprintf(row->status, sizeof row->status, "%s", dsg_sim_reason(s, "sim:no_steady_oscillation"));
    return 1;
}

/* A gait that failed leaves no file of an earlier run behind to be taken for its own. */
static void remove_gait_files(const char *dir, const char *name)
{
    static const char *const suffix[] = {".csv", "_track.csv", "_track_cycles.csv"};
    for (size_t k = 0; k < sizeof suffix / sizeof suffix[0]; k++) {
        char p[2048];
        snprintf(p, sizeof p, "%s/%s%s", dir, name, suffix[k]);
        unlink(p);
    }
}

int dsg_run_gait(const dsg_config *cfg, int gi, const char *dir, const ocp_warm *warm, dsg_row *row,
                 ocp_warm *warm_out)
{
    if (strcmp(row->status, "ok") != 0) {
        remove_gait_files(dir, cfg->gaits[gi].name);
        return 1;
    }
    ocp_result res;
    int failed = dsg_optimise_gait(cfg, gi, dir, warm, row, &res);
    if (failed && warm) {
        /* A neighbour's solution can be a poor start (far from this gait, or infeasible
         * for it): the gait gets a second chance from its natural oscillation. */
        ocp_result_free(&res);
        int it = row->iterations;
        double ms = row->solve_ms;
        snprintf(row->status, sizeof row->status, "ok");
        failed = dsg_optimise_gait(cfg, gi, dir, NULL, row, &res);
        row->iterations += it;
        row->solve_ms += ms;
    }
    /* A failed solve keeps its status; the simulation still reports. */
    char keep[sizeof row->status];
    snprintf(keep, sizeof keep, "%s", row->status);
    failed |= dsg_natural_gait(cfg, gi, row);
    if (strcmp(keep, "ok") == 0 && isfinite(res.T_opt))
        failed |= dsg_track_gait(cfg, gi, dir, &res, row);
    if (strcmp(keep, "ok") != 0) {
        snprintf(row->status, sizeof row->status, "%s", keep);
        remove_gait_files(dir, cfg->gaits[gi].name);
    }
    if (warm_out && strcmp(keep, "ok") == 0)
        ocp_warm_copy(warm_out, &res.warm);
    ocp_result_free(&res);
    return failed;
}
