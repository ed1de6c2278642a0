#include "dsg_pipeline.h"

#include <math.h>
#include <string.h>

#include "dsg_io.h"
#include "dyn_freq.h"

static void row_init(dsg_row *row)
{
    double nan = NAN;
    *row = (dsg_row){.area = nan,
                     .N_df = nan,
                     .omega_lin = nan,
                     .omega_inphase = nan,
                     .omega_ql = nan,
                     .omega_nl = nan,
                     .amp_nl = nan,
                     .nl_spread = nan,
                     .omega_opt = nan,
                     .T_opt = nan,
                     .effort_rms = nan,
                     .solve_ms = nan,
                     .defect_exact = nan,
                     .track_period = nan,
                     .track_err_rms = nan,
                     .track_effort_rms = nan,
                     .track_settle_cycles = -1,
                     .track_push_cycles = nan,
                     .track_push_err_peak = nan,
                     .track_mis_period = nan,
                     .track_mis_err_rms = nan,
                     .track_mis_effort_rms = nan};
    snprintf(row->status, sizeof row->status, "ok");
    snprintf(row->track_status, sizeof row->track_status, "ok");
}

int dsg_analyze_gait(const dsg_config *cfg, int gi, dsg_row *row)
{
    row_init(row);
    const dyn_contact *c = &cfg->gaits[gi].contact;
    row->area = dyn_contact_area(c);
    row->N_df = dyn_describing_function(c);
    dyn_modes lin, ql;
    char why[80];
    if (dyn_modes_solve(&cfg->model, 0.0, &lin, why, sizeof why)) {
        snprintf(row->status, sizeof row->status, "analysis:%s", why);
        return -1;
    }
    row->omega_lin = lin.omega[lin.gait];
    row->omega_inphase = lin.omega[1 - lin.gait];
    if (dyn_modes_solve(&cfg->model, row->N_df, &ql, why, sizeof why)) {
        snprintf(row->status, sizeof row->status, "analysis:%s", why);
        return -1;
    }
    row->omega_ql = ql.omega[ql.gait];
    row->mode_ql[0] = ql.z[ql.gait][0];
    row->mode_ql[1] = ql.z[ql.gait][1];
    if (isnan(row->omega_ql)) {
        snprintf(row->status, sizeof row->status, "analysis:contact_gain_exceeds_stiffness");
        return -1;
    }
    return 0;
}

static void put_gait_columns(FILE *f, const dsg_gait *g, const dsg_row *r)
{
    const dyn_contact *c = &g->contact;
    fprintf(f, "%s,%s,", g->name, dyn_gait_type_name(c->type));
    double F_max = c->type == DYN_GAIT_FREE ? 0.0 : c->F_max;
    const double v[] = {c->alpha, c->delta, c->gamma,     c->eps,     F_max,
                        r->area,  r->N_df,  r->omega_lin, r->omega_ql};
    for (size_t k = 0; k < sizeof v / sizeof v[0]; k++) {
        dsg_put_num(f, v[k]);
        if (k + 1 < sizeof v / sizeof v[0])
            fputc(',', f);
    }
}

int dsg_write_analysis(const char *dir, const dsg_config *cfg, const dsg_row *rows, char *err,
                       size_t errlen)
{
    dsg_afile af = {0};
    if (dsg_afile_open(&af, dir, "analysis.csv", err, errlen))
        return -1;
    fputs("gait,type,alpha,delta,gamma,eps,F_max,area,N_df,omega_lin,omega_ql\n", af.f);
    for (int i = 0; i < cfg->n_gaits; i++) {
        put_gait_columns(af.f, &cfg->gaits[i], &rows[i]);
        fputc('\n', af.f);
    }
    return dsg_afile_commit(&af, err, errlen);
}

int dsg_write_summary(const char *dir, const dsg_config *cfg, const dsg_row *rows, int n_rows,
                      char *err, size_t errlen)
{
    dsg_afile af = {0};
    if (dsg_afile_open(&af, dir, "summary.csv", err, errlen))
        return -1;
    fputs("gait,type,alpha,delta,gamma,eps,F_max,area,N_df,omega_lin,omega_ql,omega_nl,amp_nl,"
          "omega_opt,T_opt,effort_rms,status,iterations,solve_ms,track_period,track_err_rms,"
          "track_effort_rms,omega_lin_inphase,defect_exact,match_area,track_status,"
          "track_settle_cycles,track_push_cycles,track_push_err_peak,track_mis_period,"
          "track_mis_err_rms,"
          "track_mis_effort_rms,nl_spread,nl_sim_steps,nl_sim_rhs,nl_sim_jac,nl_sim_events,"
          "track_sim_steps,track_sim_rhs,track_sim_jac,track_sim_events\n",
          af.f);
    for (int i = 0; i < n_rows; i++) {
        const dsg_row *r = &rows[i];
        put_gait_columns(af.f, &cfg->gaits[i], r);
        const double a[] = {r->omega_nl, r->amp_nl, r->omega_opt, r->T_opt, r->effort_rms};
        for (size_t k = 0; k < sizeof a / sizeof a[0]; k++) {
            fputc(',', af.f);
            dsg_put_num(af.f, a[k]);
        }
        fprintf(af.f, ",%s,%d,", r->status, r->iterations);
        dsg_put_num(af.f, r->solve_ms);
        const double b[] = {r->track_period, r->track_err_rms, r->track_effort_rms,
                            r->omega_inphase, r->defect_exact};
        for (size_t k = 0; k < sizeof b / sizeof b[0]; k++) {
            fputc(',', af.f);
            dsg_put_num(af.f, b[k]);
        }
        fprintf(af.f, ",%s,%s,%d", cfg->gaits[i].match, r->track_status, r->track_settle_cycles);
        const double d[] = {r->track_push_cycles, r->track_push_err_peak, r->track_mis_period,
                            r->track_mis_err_rms, r->track_mis_effort_rms};
        for (size_t k = 0; k < sizeof d / sizeof d[0]; k++) {
            fputc(',', af.f);
            dsg_put_num(af.f, d[k]);
        }
        fputc(',', af.f);
        dsg_put_num(af.f, r->nl_spread);
        fprintf(af.f, ",%ld,%ld,%ld,%ld,%ld,%ld,%ld,%ld\n", r->sim_steps, r->sim_rhs, r->sim_jac,
                r->sim_events, r->track_steps, r->track_rhs_evals, r->track_jac_evals,
                r->track_events);
    }
    return dsg_afile_commit(&af, err, errlen);
}

static double shift_percent(const dsg_row *r)
{
    return 100.0 * (r->omega_ql - r->omega_lin) / r->omega_lin;
}

void dsg_print_analysis(FILE *out, const dsg_config *cfg, const dsg_row *rows)
{
    fprintf(out, "library %s (%s): %d gaits\n", cfg->library, cfg->source, cfg->n_gaits);
    if (cfg->n_gaits > 0)
        fprintf(out, "linear modes: gait (anti-phase) %.6f rad/s, in-phase %.6f rad/s\n\n",
                rows[0].omega_lin, rows[0].omega_inphase);
    fprintf(out, "%-22s %-8s %10s %12s %10s %6s %10s %10s %10s %10s %8s\n", "gait", "type",
            "F_max|F_j", "gamma", "eps", "delta", "area", "N_df", "omega_lin", "omega_ql",
            "shift%");
    for (int i = 0; i < cfg->n_gaits; i++) {
        const dsg_gait *g = &cfg->gaits[i];
        const dsg_row *r = &rows[i];
        fprintf(out, "%-22s %-8s %10.4g %12.6g %10.6f %6.3f %10.5f %10.5f %10.6f %10.6f %8.3f\n",
                g->name, dyn_gait_type_name(g->contact.type), dyn_contact_peak_force(&g->contact),
                g->contact.gamma, g->contact.eps, g->contact.delta, r->area, r->N_df, r->omega_lin,
                r->omega_ql, shift_percent(r));
    }
}

void dsg_print_summary(FILE *out, const dsg_config *cfg, const dsg_row *rows, int n_rows)
{
    fprintf(out, "%-22s %-8s %10s %10s %10s %10s %10s %9s %9s %6s %9s %s\n", "gait", "type",
            "omega_lin", "omega_ql", "omega_nl", "omega_opt", "opt-ql%", "T_opt", "effort", "iter",
            "ms", "status");
    for (int i = 0; i < n_rows; i++) {
        const dsg_row *r = &rows[i];
        fprintf(out, "%-22s %-8s %10.6f %10.6f %10.6f %10.6f %10.4f %9.6f %9.5f %6d %9.1f %s\n",
                cfg->gaits[i].name, dyn_gait_type_name(cfg->gaits[i].contact.type), r->omega_lin,
                r->omega_ql, r->omega_nl, r->omega_opt,
                100.0 * (r->omega_opt - r->omega_ql) / r->omega_ql, r->T_opt, r->effort_rms,
                r->iterations, r->solve_ms, r->status);
    }
}
