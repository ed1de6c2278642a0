/* A sweep's own files, named after its entry: sweep_<entry>.csv (every swept key, the
 * frequencies and the effort per gait) and sweep_<entry>.png (the frequencies against the
 * fastest-varying key). */
#include <stdio.h>

#include "dsg_io.h"
#include "dsg_lib_figures_impl.h"

/* Sweep data: every swept key (slowest-varying first), then the frequencies and the effort,
 * one row per gait of the entry. */
static int write_sweep(const dsg_library_result *r, int head, const char *dir, const char *file,
                       char *err, size_t errlen)
{
    const dsg_config *cfg = r->cfg;
    const dsg_gait *g = &cfg->gaits[head];
    if (head + g->sweep_total > cfg->n_gaits)
        return 1;
    dsg_afile af = {0};
    if (dsg_afile_open(&af, dir, file, err, errlen))
        return -1;
    for (int k = 0; k < g->n_swept; k++)
        fprintf(af.f, "%s,", g->swept_key[k]);
    fputs("omega_lin,omega_ql,omega_nl,omega_opt,effort_rms\n", af.f);
    for (int i = head; i < head + g->sweep_total; i++) {
        const dsg_row *w = &r->rows[i];
        for (int k = 0; k < cfg->gaits[i].n_swept; k++) {
            dsg_put_num(af.f, cfg->gaits[i].swept_value[k]);
            fputc(',', af.f);
        }
        const double v[] = {w->omega_lin, w->omega_ql, w->omega_nl, w->omega_opt, w->effort_rms};
        for (int k = 0; k < 5; k++) {
            if (k)
                fputc(',', af.f);
            dsg_put_num(af.f, v[k]);
        }
        fputc('\n', af.f);
    }
    return dsg_afile_commit(&af, err, errlen);
}

const dsg_library_output dsg_lib_sweep_csv = {
    .name = "sweep_", .suffix = ".csv", .stage = DSG_LIB_PLOT_DATA, .write = write_sweep};

/* An axis label for a swept key: its name and unit. */
static void key_label(FILE *f, const char *key)
{
    char t[64];
    const char *unit = dsg_config_key_unit(key);
    snprintf(t, sizeof t, unit[0] ? "%s (%s)" : "%s", key, unit);
    dsg_gp_quoted(f, t);
}

/* Rows of the sweep per value of its other keys: the run of the fastest key (rows of one
 * value are consecutive). */
static int rows_per_value(const dsg_config *cfg, int head)
{
    const dsg_gait *g = &cfg->gaits[head];
    int nk = g->n_swept, n = g->sweep_total, per = 1;
    if (nk <= 1)
        return n;
    while (per < n) {
        const dsg_gait *a = &cfg->gaits[head], *b = &cfg->gaits[head + per];
        int same = 1;
        for (int k = 0; k < nk - 1; k++)
            same &= a->swept_value[k] == b->swept_value[k];
        if (!same)
            break;
        per++;
    }
    return per;
}

/* The four curves of one value of the other keys (gait a's), colour c: the rows of another
 * value are NaN in its curves, which breaks the line, never joins it. */
static void value_curves(FILE *f, const dsg_gait *a, const char *csv, int c, int *first)
{
    static const char *const freq[4] = {"omega_lin", "omega_ql", "omega_nl", "omega_opt"};
    static const int dash[4] = {3, 2, 4, 1};
    int nk = a->n_swept, x = nk; /* x: the column of the fastest key */
    char sel[512] = "", who[256] = "";
    size_t ns = 0, nw = 0;
    for (int k = 0; k < nk - 1; k++) {
        ns += (size_t)snprintf(sel + ns, sizeof sel - ns, "$%d == %.17g && ", k + 1,
                               a->swept_value[k]);
        nw += (size_t)snprintf(who + nw, sizeof who - nw, ", %s %g", a->swept_key[k],
                               a->swept_value[k]);
        if (ns >= sizeof sel || nw >= sizeof who)
            break;
    }
    for (int q = 0; q < 4; q++) {
        dsg_lib_next_curve(f, first);
        dsg_gp_quoted(f, csv);
        if (nk > 1)
            fprintf(f, " using (%s1 ? $%d : NaN):%d with linespoints lw 2 lc %d dt %d title ", sel,
                    x, x + 1 + q, c, dash[q]);
        else
            fprintf(f, " using %d:%d with linespoints lw 2 lc %d title ", x, x + 1 + q, q + 1);
        char t[320];
        snprintf(t, sizeof t, "%s%s", freq[q], who);
        dsg_gp_quoted(f, t);
    }
}

/* The frequencies of a sweep against its fastest-varying key (the last of its columns),
 * one colour per value of the other swept keys. */
static void plot_sweep(dsg_gp_script *l, const dsg_library_result *r, int head, const char *file)
{
    const dsg_config *cfg = r->cfg;
    FILE *f = l->f;
    const dsg_gait *g = &cfg->gaits[head];
    char csv[DSG_NAME_MAX + 32];
    snprintf(csv, sizeof csv, "%s%s%s", dsg_lib_sweep_csv.name, g->base, dsg_lib_sweep_csv.suffix);
    fprintf(f, "\n# sweep %s: the frequencies against %s, a colour per value of the others\n",
            g->base, g->sweep_key);
    dsg_gp_output(l, file);
    fputs("set title ", f);
    dsg_gp_quoted(f, g->base);
    fputs("\nset xlabel ", f);
    key_label(f, g->sweep_key);
    fputs("\nset ylabel 'omega (rad/s)'\nset key outside right\nplot ", f);
    int per = rows_per_value(cfg, head), first = 1;
    int blocks = g->sweep_total / per, stride = dsg_lib_stride(4 * blocks);
    for (int b = 0; b < blocks; b += stride)
        value_curves(f, &cfg->gaits[head + b * per], csv, b / stride + 1, &first);
    fputs("\nunset title\n", f);
}

static void sweep_caption(char *buf, size_t len, const dsg_config *cfg, int head)
{
    const dsg_gait *g = &cfg->gaits[head];
    snprintf(buf, len, "sweep %s: the four frequencies against %s (%d gaits%s)", g->base,
             g->sweep_key, g->sweep_total,
             g->n_swept > 1 ? "; a colour per value of the other swept keys" : "");
}

const dsg_library_output dsg_lib_sweep_png = {.name = "sweep_",
                                              .suffix = ".png",
                                              .caption = "a sweep's frequencies",
                                              .stage = DSG_LIB_IMAGE,
                                              .plot = plot_sweep,
                                              .caption_of = sweep_caption};
