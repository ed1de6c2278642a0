#include "dsg_freq.h"

#include <math.h>
#include <stdio.h>

#include "dyn_freq.h"
#include "dyn_natural.h"

int dsg_analyze_gait(const dsg_config *cfg, int gi, dsg_row *row)
{
    return dsg_analyze_one(&cfg->gaits[gi], row);
}

int dsg_analyze_one(const dsg_gait *g, dsg_row *row)
{
    dsg_row_init_gait(row, g);
    const dyn_contact *c = &g->contact;
    row->area = dyn_contact_area(c);
    row->N_df = dyn_describing_function(c);
    dyn_modes lin, ql;
    char why[80];
    if (dyn_modes_solve(&g->model, 0.0, &lin, why, sizeof why)) {
        dsg_row_set_status(row, DSG_STATUS_ANALYSIS, why);
        return -1;
    }
    row->omega_lin = lin.omega[lin.gait];
    row->omega_inphase = lin.omega[1 - lin.gait];
    if (dyn_modes_solve(&g->model, row->N_df, &ql, why, sizeof why)) {
        dsg_row_set_status(row, DSG_STATUS_ANALYSIS, why);
        return -1;
    }
    row->omega_ql = ql.omega[ql.gait];
    row->mode_ql[0] = ql.z[ql.gait][0];
    row->mode_ql[1] = ql.z[ql.gait][1];
    if (isnan(row->omega_ql)) {
        dsg_row_set_status(row, DSG_STATUS_ANALYSIS_GAIN, NULL);
        return -1;
    }
    return 0;
}

dsg_status dsg_natural_gait(const dsg_job *job, dsg_row *row)
{
    const dsg_gait *g = job->gait;
    dyn_nl_setup nl = {.model = &g->model,
                       .contact = &g->contact,
                       .mode = {row->mode_ql[0], row->mode_ql[1]},
                       .omega0 = row->omega_ql,
                       .cycles = 10,
                       .integrator = job->sim_integrator,
                       .actuation = &g->actuation,
                       .rtol = job->sim_rtol,
                       .stop = job->stop};
    dyn_nl_result r;
    dyn_sim_status s = dyn_measure_omega_nl(&nl, &r);
    row->omega_nl = r.omega_nl;
    row->amp_nl = r.amp_nl;
    row->nl_spread = r.spread;
    row->stick_fraction = r.stick_fraction;
    row->sim_events = r.stats.events;
    row->sim_steps = r.stats.steps;
    row->sim_rhs = r.stats.rhs_evals;
    row->sim_jac = r.stats.jac_evals;
    /* A natural oscillation that has not settled on one periodic orbit (1 %) is a
     * measurement to take with care, not a failed gait: the optimum and the tracking do not
     * rest on it. */
    if (s == DYN_SIM_OK && !isnan(row->omega_nl) && row->nl_spread < 0.01)
        return DSG_STATUS_OK;
    if (s == DYN_SIM_OK && !isnan(row->omega_nl))
        snprintf(row->warnings, sizeof row->warnings,
                 "omega_nl unsettled: its cycles spread %.3g %% (nl_spread; limit 1 %%): it is "
                 "their mean",
                 100.0 * row->nl_spread);
    else if (s == DYN_SIM_OK)
        snprintf(row->warnings, sizeof row->warnings,
                 "no steady natural oscillation in %d cycles: omega_nl not measured", nl.cycles);
    else
        row->code = dsg_sim_status(row->status, sizeof row->status, "", s, r.stats.message);
    return dsg_status_of_sim(s);
}

dsg_status dsg_sim_status(char *buf, size_t len, const char *prefix, dyn_sim_status s,
                          const char *message)
{
    if (s == DYN_SIM_SOLVER_ERROR && message && *message)
        snprintf(buf, len, "%s%s: %s", prefix, dyn_sim_status_text(s), message);
    else
        snprintf(buf, len, "%s%s", prefix, dyn_sim_status_text(s));
    /* A status is one CSV field on one line. */
    for (char *p = buf; *p; p++)
        if (*p == ',' || *p == '\n' || *p == '\r' || *p == '"')
            *p = *p == ',' ? ';' : ' ';
    return dsg_status_of_sim(s);
}
