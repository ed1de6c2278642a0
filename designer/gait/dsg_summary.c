#include "dsg_summary.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dsg_io.h"

/* The entries by type: name, unit, dsg_row member, printed format, ... */
#define COLUMN(name, unit, type, member, print, analysis, init, text_init)                         \
    {                                                                                              \
        name, unit, offsetof(dsg_row, member), sizeof(((dsg_row *)0)->member), print, text_init,   \
            init, type, analysis                                                                   \
    }
#define NUM(name, unit, member, print, analysis)                                                   \
    COLUMN(name, unit, DSG_COL_NUM, member, print, analysis, 0, NULL)
#define INT(name, unit, member, print, init)                                                       \
    COLUMN(name, unit, DSG_COL_INT, member, print, 0, init, NULL)
#define LONG(name, unit, member) COLUMN(name, unit, DSG_COL_LONG, member, NULL, 0, 0, NULL)
#define TEXT(name, member, print, analysis, init)                                                  \
    COLUMN(name, "", DSG_COL_TEXT, member, print, analysis, 0, init)

/* SPEC 6 and 9: the order of summary.csv. */
const dsg_summary_column dsg_summary_columns[] = {
    TEXT("gait", gait, "%-22s", 1, NULL),
    TEXT("type", type, "%-8s", 1, NULL),
    NUM("alpha", "rad", alpha, NULL, 1),
    NUM("delta", "", delta, NULL, 1),
    NUM("gamma", "N/m", gamma, NULL, 1),
    NUM("eps", "", eps, NULL, 1),
    NUM("F_max", "N", F_max, NULL, 1),
    NUM("area", "N rad", area, NULL, 1),
    NUM("N_df", "N m/rad", N_df, NULL, 1),
    NUM("omega_lin", "rad/s", omega_lin, "%10.6f", 1),
    NUM("omega_ql", "rad/s", omega_ql, "%10.6f", 1),
    NUM("omega_nl", "rad/s", omega_nl, "%10.6f", 0),
    NUM("amp_nl", "rad", amp_nl, NULL, 0),
    NUM("omega_opt", "rad/s", omega_opt, "%10.6f", 0),
    NUM("T_opt", "s", T_opt, "%9.6f", 0),
    NUM("effort_rms", "N m", effort_rms, "%10.5f", 0),
    TEXT("status", status, "%-24s", 0, "ok"),
    INT("iterations", "", iterations, "%10d", 0),
    NUM("solve_ms", "ms", solve_ms, "%9.1f", 0),
    NUM("track_period", "s", track_period, NULL, 0),
    NUM("track_err_rms", "rad", track_err_rms, NULL, 0),
    NUM("track_effort_rms", "N m", track_effort_rms, NULL, 0),
    NUM("omega_lin_inphase", "rad/s", omega_inphase, NULL, 0),
    NUM("defect_exact", "", defect_exact, NULL, 0),
    TEXT("match_area", match, NULL, 0, NULL),
    TEXT("track_status", track_status, NULL, 0, "not_run"),
    INT("track_settle_cycles", "cycles", track_settle_cycles, NULL, -1),
    NUM("track_push_cycles", "cycles", track_push_cycles, NULL, 0),
    NUM("track_push_err_peak", "rad", track_push_err_peak, NULL, 0),
    NUM("track_mis_period", "s", track_mis_period, NULL, 0),
    NUM("track_mis_err_rms", "rad", track_mis_err_rms, NULL, 0),
    NUM("track_mis_effort_rms", "N m", track_mis_effort_rms, NULL, 0),
    NUM("nl_spread", "", nl_spread, NULL, 0),
    LONG("nl_sim_steps", "", sim_steps),
    LONG("nl_sim_rhs", "", sim_rhs),
    LONG("nl_sim_jac", "", sim_jac),
    LONG("nl_sim_events", "", sim_events),
    LONG("track_sim_steps", "", track_steps),
    LONG("track_sim_rhs", "", track_rhs_evals),
    LONG("track_sim_jac", "", track_jac_evals),
    LONG("track_sim_events", "", track_events),
    NUM("effort_at_lin", "N m", effort_at_lin, NULL, 0),
    NUM("effort_at_ql", "N m", effort_at_ql, NULL, 0),
    NUM("effort_at_nl", "N m", effort_at_nl, NULL, 0),
    NUM("stick_fraction", "", stick_fraction, NULL, 0),
    NUM("design_period", "s", design_period, NULL, 0),
    NUM("design_leg_stiffness", "N m/rad", design_value[OCP_KEY_LEG_STIFFNESS], NULL, 0),
    NUM("design_hip_stiffness", "N m/rad", design_value[OCP_KEY_HIP_STIFFNESS], NULL, 0),
    NUM("design_F_w", "N", design_value[OCP_KEY_F_W], NULL, 0),
    NUM("design_gamma", "N/m", design_value[OCP_KEY_GAMMA], NULL, 0),
    NUM("design_delta", "", design_value[OCP_KEY_DELTA], NULL, 0),
    TEXT("design_at_bound", design_at_bound, NULL, 0, NULL),
    NUM("effort_config", "N m", effort_config, NULL, 0),
    NUM("design_saving", "%", design_saving, NULL, 0),
    NUM("floquet_ff_max", "", floquet_ff_max, NULL, 0),
    NUM("floquet_nl_max", "", floquet_nl_max, NULL, 0),
    NUM("floquet_track_max", "", floquet_track_max, NULL, 0),
    TEXT("floquet_unstable", floquet_unstable, NULL, 0, NULL),
    TEXT("floquet_no_orbit", floquet_no_orbit, NULL, 0, NULL),
    TEXT("actuation", actuation, NULL, 0, NULL),
    NUM("u_peak", "N m", u_peak, NULL, 0),
    NUM("u_at_bound", "", u_at_bound, NULL, 0),
    NUM("work_pos", "J", work_pos, NULL, 0),
    NUM("power_mean", "W", power_mean, NULL, 0),
    NUM("cot", "", cot, "%9.5f", 0),
    NUM("energy_elec", "J", energy_elec, NULL, 0),
    NUM("cot_elec", "", cot_elec, NULL, 0),
    NUM("track_work_pos", "J", track_work_pos, NULL, 0),
    NUM("ctl_rate_min", "Hz", ctl_rate_min, NULL, 0),
    NUM("ctl_delay_max", "s", ctl_delay_max, NULL, 0),
    TEXT("hint", hint, NULL, 0, NULL),
    TEXT("warnings", warnings, NULL, 0, NULL),
};
const int dsg_n_summary_columns = (int)(sizeof dsg_summary_columns / sizeof dsg_summary_columns[0]);

static void *field(dsg_row *row, const dsg_summary_column *c)
{
    return (char *)row + c->field;
}

static const void *cfield(const dsg_row *row, const dsg_summary_column *c)
{
    return (const char *)row + c->field;
}

void dsg_row_init(dsg_row *row, const dsg_config *cfg, int gi)
{
    dsg_row_init_gait(row, &cfg->gaits[gi]);
}

void dsg_row_init_gait(dsg_row *row, const dsg_gait *g)
{
    memset(row, 0, sizeof *row);
    for (int k = 0; k < dsg_n_summary_columns; k++) {
        const dsg_summary_column *c = &dsg_summary_columns[k];
        if (c->type == DSG_COL_NUM)
            *(double *)field(row, c) = NAN;
        else if (c->type == DSG_COL_INT)
            *(int *)field(row, c) = (int)c->init;
        else if (c->type == DSG_COL_LONG)
            *(long *)field(row, c) = c->init;
        else if (c->text_init)
            snprintf(field(row, c), c->size, "%s", c->text_init);
    }
    const dyn_contact *ct = &g->contact;
    snprintf(row->gait, sizeof row->gait, "%s", g->name);
    snprintf(row->type, sizeof row->type, "%s", dyn_gait_type_name(ct->type));
    snprintf(row->match, sizeof row->match, "%s", g->match);
    snprintf(row->actuation, sizeof row->actuation, "%s", dyn_actuation_name(g->actuation.type));
    row->alpha = ct->alpha;
    row->delta = ct->delta;
    row->gamma = ct->gamma;
    row->eps = ct->eps;
    row->leg_length = ct->leg_length;
    row->F_max = ct->type == DYN_GAIT_FREE ? 0.0 : ct->F_max;
    dsg_row_recode(row);
}

void dsg_row_recode(dsg_row *row)
{
    row->code = dsg_status_parse(row->status);
    row->track_code = dsg_status_parse(row->track_status);
}

void dsg_put_column(FILE *f, const dsg_summary_column *c, const dsg_row *row)
{
    const void *p = cfield(row, c);
    if (c->type == DSG_COL_NUM)
        dsg_put_exact(f, *(const double *)p);
    else if (c->type == DSG_COL_INT)
        fprintf(f, "%d", *(const int *)p);
    else if (c->type == DSG_COL_LONG)
        fprintf(f, "%ld", *(const long *)p);
    else
        fputs(p, f);
}

void dsg_put_csv_line(FILE *f, int analysis_only, const dsg_row *row)
{
    const char *sep = "";
    for (int k = 0; k < dsg_n_summary_columns; k++) {
        const dsg_summary_column *c = &dsg_summary_columns[k];
        if (analysis_only && !c->analysis)
            continue;
        fputs(sep, f);
        if (!row)
            fputs(c->name, f);
        else
            dsg_put_column(f, c, row);
        sep = ",";
    }
    fputc('\n', f);
}

/* The columns with analysis set (analysis.csv), or all of them. */
static int write_columns(const char *dir, const char *file, int analysis_only, const dsg_row *rows,
                         int n_rows, char *err, size_t errlen)
{
    dsg_afile af = {0};
    if (dsg_afile_open(&af, dir, file, err, errlen))
        return -1;
    for (int i = -1; i < n_rows; i++)
        dsg_put_csv_line(af.f, analysis_only, i < 0 ? NULL : &rows[i]);
    return dsg_afile_commit(&af, err, errlen);
}

int dsg_write_analysis(const char *dir, const dsg_row *rows, int n_rows, char *err, size_t errlen)
{
    return write_columns(dir, "analysis.csv", 1, rows, n_rows, err, errlen);
}

int dsg_write_summary(const char *dir, const dsg_row *rows, int n_rows, char *err, size_t errlen)
{
    return write_columns(dir, "summary.csv", 0, rows, n_rows, err, errlen);
}

static double shift_percent(const dsg_row *r)
{
    return dsg_shift_percent(r->omega_ql, r->omega_lin);
}

void dsg_print_analysis_head(FILE *out, const dsg_config *cfg, const dsg_row *first)
{
    fprintf(out, "library %s (%s): %d gaits\n", cfg->library, cfg->source, cfg->n_gaits);
    if (first)
        fprintf(out, "linear modes: gait (anti-phase) %.6f rad/s, in-phase %.6f rad/s\n\n",
                first->omega_lin, first->omega_inphase);
    fprintf(out, "%-22s %-8s %10s %12s %10s %6s %10s %10s %10s %10s %8s\n", "gait", "type",
            "F_max|F_j", "gamma", "eps", "delta", "area", "N_df", "omega_lin", "omega_ql",
            "shift%");
}

void dsg_print_analysis_row(FILE *out, const dsg_config *cfg, int gi, const dsg_row *r)
{
    const dsg_gait *g = &cfg->gaits[gi];
    fprintf(out, "%-22s %-8s %10.4g %12.6g %10.6f %6.3f %10.5f %10.5f %10.6f %10.6f %8.3f\n",
            g->name, dyn_gait_type_name(g->contact.type), dyn_contact_peak_force(&g->contact),
            g->contact.gamma, g->contact.eps, g->contact.delta, r->area, r->N_df, r->omega_lin,
            r->omega_ql, shift_percent(r));
}

void dsg_row_set_status(dsg_row *row, dsg_status code, const char *detail)
{
    row->code = dsg_status_write(row->status, sizeof row->status, code, detail);
}

void dsg_row_set_status_text(dsg_row *row, const char *text)
{
    snprintf(row->status, sizeof row->status, "%s", text);
    row->code = dsg_status_parse(row->status);
}

void dsg_row_set_track_status(dsg_row *row, dsg_status code, const char *detail)
{
    row->track_code = dsg_status_write(row->track_status, sizeof row->track_status, code, detail);
}

const char *dsg_row_outcome(const dsg_row *row, char *buf, size_t len)
{
    if (row->code != DSG_STATUS_OK)
        return row->status;
    if (dsg_status_tracked(row->track_code))
        return "ok";
    snprintf(buf, len, "track:%s", row->track_status);
    return buf;
}

/* The printed columns: each value in its column's format, the header as wide; the status
 * column shows the first failing stage (dsg_row_outcome). */
void dsg_print_summary(FILE *out, const dsg_row *rows, int n_rows)
{
    char text[sizeof rows->track_status + 8];
    /* The gait column as wide as its longest name (22 at least). */
    int name_w = 22;
    for (int i = 0; i < n_rows; i++)
        if ((int)strlen(rows[i].gait) > name_w)
            name_w = (int)strlen(rows[i].gait);
    for (int i = -1; i < n_rows; i++) {
        const char *sep = "";
        for (int k = 0; k < dsg_n_summary_columns; k++) {
            const dsg_summary_column *c = &dsg_summary_columns[k];
            if (!c->print)
                continue;
            fputs(sep, out);
            sep = " ";
            int is_name = c->field == offsetof(dsg_row, gait);
            if (i < 0) {
                int left = c->print[1] == '-';
                int width = is_name ? name_w : atoi(c->print + 1 + left);
                fprintf(out, left ? "%-*s" : "%*s", width, c->name);
                continue;
            }
            const void *p = cfield(&rows[i], c);
            if (c->type == DSG_COL_NUM)
                fprintf(out, c->print, *(const double *)p);
            else if (c->type == DSG_COL_INT)
                fprintf(out, c->print, *(const int *)p);
            else if (c->type == DSG_COL_LONG)
                fprintf(out, c->print, *(const long *)p);
            else if (is_name)
                fprintf(out, "%-*s", name_w, (const char *)p);
            else if (c->field == offsetof(dsg_row, status))
                fprintf(out, c->print, dsg_row_outcome(&rows[i], text, sizeof text));
            else
                fprintf(out, c->print, (const char *)p);
        }
        fputc('\n', out);
    }
}

double dsg_shift_percent(double omega, double omega_lin)
{
    return 100.0 * (omega - omega_lin) / omega_lin;
}

void dsg_print_notes(FILE *out, const dsg_row *rows, int n_rows)
{
    for (int i = 0; i < n_rows; i++) {
        if (rows[i].hint[0])
            fprintf(out, "%s: what to do: %s\n", rows[i].gait, rows[i].hint);
        if (rows[i].warnings[0])
            fprintf(out, "%s: warning: %s\n", rows[i].gait, rows[i].warnings);
    }
}
