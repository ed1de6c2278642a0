#include "dsg_answer.h"

#include <math.h>
#include <string.h>

const char dsg_stability_meaning[] =
    "tracked loop: the largest Floquet multiplier of the gait under its controller; below 1 "
    "a disturbance dies out cycle by cycle (0.36: to 36 % per cycle). The open-loop and "
    "natural cycles always have one multiplier at 1 (their phase): floquet_unstable lists "
    "them when it reads 1.00001";

void dsg_answer_of(const dsg_row *r, dsg_answer *a)
{
    a->shift_ql = dsg_shift_percent(r->omega_ql, r->omega_lin);
    a->shift_nl = dsg_shift_percent(r->omega_nl, r->omega_lin);
    a->excess_lin = 100.0 * (r->effort_at_lin / r->effort_rms - 1.0);
    a->err_pct = 100.0 * r->track_err_rms / r->alpha;
    a->multiplier = r->floquet_track_max;
    a->stability = isnan(a->multiplier) ? "-" : a->multiplier < 1.0 ? "stable" : "unstable";
}

int dsg_gait_named(const dsg_config *cfg, const char *name)
{
    for (int i = 0; cfg && i < cfg->n_gaits; i++)
        if (strcmp(cfg->gaits[i].name, name) == 0)
            return i;
    return -1;
}

static const char *key_unit(ocp_key k)
{
    return k == OCP_KEY_F_W     ? " N"
           : k == OCP_KEY_GAMMA ? " N/m"
           : k == OCP_KEY_DELTA ? ""
                                : " N m/rad";
}

void dsg_design_line(const dsg_config *cfg, const dsg_row *r, char *buf, size_t len)
{
    buf[0] = '\0';
    int gi = dsg_gait_named(cfg, r->gait);
    if (gi < 0 || !cfg->gaits[gi].design.active || isnan(r->design_period))
        return;
    const dsg_design *d = &cfg->gaits[gi].design;
    size_t at = (size_t)snprintf(buf, len, "design at T %.4g s:", r->design_period);
    for (int k = 0; k < d->n_free && at < len; k++) {
        const ocp_free *f = &d->free[k];
        const char *name = ocp_key_name(f->key);
        int on = strstr(r->design_at_bound, name) != NULL;
        at += (size_t)snprintf(buf + at, len - at, "%s %s %.4g%s in [%g, %g]%s", k ? "," : "", name,
                               r->design_value[f->key], key_unit(f->key), f->lo, f->hi,
                               on ? " (on its bound)" : "");
    }
    if (at < len)
        snprintf(buf + at, len - at,
                 "; effort %.4g N m against %.4g N m on the config's robot: %.1f %% saved",
                 r->effort_rms, r->effort_config, r->design_saving);
}

/* A number in its column, "-" when there is none. */
static void num(FILE *out, int width, const char *fmt, double v)
{
    if (isfinite(v))
        fprintf(out, fmt, width, v);
    else
        fprintf(out, "%*s", width, "-");
}

static int name_width(const dsg_row *rows, int n_rows)
{
    int w = 4;
    for (int i = 0; i < n_rows; i++)
        if ((int)strlen(rows[i].gait) > w)
            w = (int)strlen(rows[i].gait);
    return w;
}

void dsg_print_answers(FILE *out, const dsg_config *cfg, const dsg_row *rows, int n_rows)
{
    (void)cfg;
    int w = name_width(rows, n_rows);
    fprintf(out, "%-*s %-7s %9s %9s %7s %9s %7s %9s %8s %7s %8s %9s %-15s %s\n", w, "gait", "type",
            "omega_lin", "omega_ql", "shift", "omega_nl", "shift", "omega_opt", "effort", "at_lin",
            "T_track", "err/alpha", "tracked loop", "status");
    fprintf(out, "%-*s %-7s %9s %9s %7s %9s %7s %9s %8s %7s %8s %9s %s\n", w, "", "", "rad/s",
            "rad/s", "%", "rad/s", "%", "rad/s", "N m RMS", "+%", "s", "% RMS", "|multiplier|");
    char text[sizeof rows->track_status + 8];
    for (int i = 0; i < n_rows; i++) {
        const dsg_row *r = &rows[i];
        dsg_answer a;
        dsg_answer_of(r, &a);
        fprintf(out, "%-*s %-7s", w, r->gait, r->type);
        num(out, 10, "%*.4f", r->omega_lin);
        num(out, 10, "%*.4f", r->omega_ql);
        num(out, 8, "%+*.2f", a.shift_ql);
        num(out, 10, "%*.4f", r->omega_nl);
        num(out, 8, "%+*.2f", a.shift_nl);
        num(out, 10, "%*.4f", r->omega_opt);
        num(out, 9, "%*.3f", r->effort_rms);
        num(out, 8, "%+*.1f", a.excess_lin);
        num(out, 9, "%*.4f", r->track_period);
        num(out, 10, "%*.4f", a.err_pct);
        char stab[32];
        if (isnan(a.multiplier))
            snprintf(stab, sizeof stab, "-");
        else
            snprintf(stab, sizeof stab, "%s %.2f", a.stability, a.multiplier);
        fprintf(out, " %-15s %s\n", stab, dsg_row_outcome(r, text, sizeof text));
    }
}

void dsg_print_results(FILE *out, const dsg_config *cfg, const dsg_row *rows, int n_rows)
{
    dsg_print_answers(out, cfg, rows, n_rows);
    fputs("(shift: against omega_lin; at_lin: the effort forced at omega_lin above the "
          "optimum's; tracked loop: below 1 a disturbance shrinks by that factor per cycle)\n",
          out);
    char line[640];
    for (int i = 0; i < n_rows; i++) {
        dsg_design_line(cfg, &rows[i], line, sizeof line);
        if (line[0])
            fprintf(out, "%s: %s\n", rows[i].gait, line);
    }
    dsg_print_notes(out, rows, n_rows);
    fputs("\nsolver:\n", out);
    dsg_print_summary(out, rows, n_rows);
}
