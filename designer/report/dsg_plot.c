#include "dsg_plot.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "dsg_answer.h"
#include "dsg_gnuplot.h"
#include "dsg_io.h"
#include "dsg_outputs.h"

/* Curves at most on a figure of the whole library: one gnuplot plot holds every point of its
 * curves at once, so gnuplot's memory would grow with the library, and beyond a few dozen
 * curves neither the key nor the curves can be read. A larger library draws every
 * stride-th gait. */
enum { MAX_CURVES = 24 };

static int figure_stride(int curves)
{
    return curves > MAX_CURVES ? (curves + MAX_CURVES - 1) / MAX_CURVES : 1;
}

/* The title of a figure that draws every stride-th of n curves. */
static void figure_title(FILE *f, const char *title, int stride, int n)
{
    fputs("set title ", f);
    char t[256];
    if (stride > 1)
        snprintf(t, sizeof t, "%s (one gait in %d of %d)", title, stride, n);
    else
        snprintf(t, sizeof t, "%s", title);
    dsg_gp_quoted(f, t);
    fputc('\n', f);
}

/* The colour of gait i in every figure: one per walking gait and its equal-area partners
 * (the gaits whose match_area names it), then one per other gait; the palette (script_
 * terminals) repeats after eight. */
static int pair_colour(const dsg_config *cfg, int i)
{
    int head = cfg->gaits[i].match[0] ? dsg_gait_named(cfg, cfg->gaits[i].match) : i;
    if (head < 0)
        head = i;
    int colour = 1;
    for (int j = 0; j < head; j++)
        colour += !cfg->gaits[j].match[0] || dsg_gait_named(cfg, cfg->gaits[j].match) < 0;
    return colour;
}

/* A gait whose images are drawn: solved, with its cycle file (a failed solve has none). */
static int row_solved(const dsg_row *r)
{
    return isfinite(r->T_opt) && dsg_output_present(r, dsg_output_index(".csv"), 0);
}

/* Plotted: the gaits of this run whose images are drawn. */
static int solved(const dsg_row *r, const int *done, int i)
{
    return done[i] && row_solved(&r[i]);
}

/* Figure 1(b) data: the exact normal force phi(q) of every gait with contact. */
static int write_forces(const char *dir, const dsg_config *cfg, char *err, size_t errlen)
{
    dsg_afile af = {0};
    if (dsg_afile_open(&af, dir, "contact_forces.csv", err, errlen))
        return -1;
    double amax = 0.0;
    fputs("q", af.f);
    for (int i = 0; i < cfg->n_gaits; i++) {
        fprintf(af.f, ",%s", cfg->gaits[i].name);
        amax = fmax(amax, cfg->gaits[i].contact.alpha);
    }
    fputc('\n', af.f);
    enum { N = 800 };
    for (int k = 0; k <= N; k++) {
        double q = -amax + 2.0 * amax * k / N;
        dsg_put_num(af.f, q);
        for (int i = 0; i < cfg->n_gaits; i++) {
            const dyn_contact *c = &cfg->gaits[i].contact;
            fputc(',', af.f);
            dsg_put_num(af.f, fabs(q) <= c->alpha ? dyn_contact_force(c, q) : NAN);
        }
        fputc('\n', af.f);
    }
    return dsg_afile_commit(&af, err, errlen);
}

/* Figure 1(c) data: the four frequencies of every gait. */
static int write_frequencies(const char *dir, const dsg_config *cfg, const dsg_row *rows, char *err,
                             size_t errlen)
{
    dsg_afile af = {0};
    if (dsg_afile_open(&af, dir, "frequencies.csv", err, errlen))
        return -1;
    fputs("gait,omega_lin,omega_ql,omega_nl,omega_opt\n", af.f);
    for (int i = 0; i < cfg->n_gaits; i++) {
        const dsg_row *r = &rows[i];
        fprintf(af.f, "%s", cfg->gaits[i].name);
        const double v[] = {r->omega_lin, r->omega_ql, r->omega_nl, r->omega_opt};
        for (int k = 0; k < 4; k++) {
            fputc(',', af.f);
            dsg_put_num(af.f, v[k]);
        }
        fputc('\n', af.f);
    }
    return dsg_afile_commit(&af, err, errlen);
}

/* Sweep data: every swept key (slowest-varying first), then the frequencies and the effort,
 * one row per gait of the entry. */
static int write_sweep(const char *dir, const dsg_config *cfg, const dsg_row *rows, int first,
                       int last, char *err, size_t errlen)
{
    char file[DSG_NAME_MAX + 32];
    snprintf(file, sizeof file, "sweep_%s.csv", cfg->gaits[first].base);
    dsg_afile af = {0};
    if (dsg_afile_open(&af, dir, file, err, errlen))
        return -1;
    const dsg_gait *head = &cfg->gaits[first];
    for (int k = 0; k < head->n_swept; k++)
        fprintf(af.f, "%s,", head->swept_key[k]);
    fputs("omega_lin,omega_ql,omega_nl,omega_opt,effort_rms\n", af.f);
    for (int i = first; i <= last; i++) {
        const dsg_row *r = &rows[i];
        for (int k = 0; k < cfg->gaits[i].n_swept; k++) {
            dsg_put_num(af.f, cfg->gaits[i].swept_value[k]);
            fputc(',', af.f);
        }
        const double v[] = {r->omega_lin, r->omega_ql, r->omega_nl, r->omega_opt, r->effort_rms};
        for (int k = 0; k < 5; k++) {
            if (k)
                fputc(',', af.f);
            dsg_put_num(af.f, v[k]);
        }
        fputc('\n', af.f);
    }
    return dsg_afile_commit(&af, err, errlen);
}

static int any_solved(const dsg_config *cfg, const dsg_row *rows, const int *done)
{
    int any = 0;
    for (int i = 0; i < cfg->n_gaits; i++)
        any |= solved(rows, done, i);
    return any;
}

/* The range of the four frequencies over the library; lo is inf when none is finite. */
static void frequency_range(const dsg_config *cfg, const dsg_row *rows, double *lo, double *hi)
{
    *lo = INFINITY;
    *hi = -INFINITY;
    for (int i = 0; i < cfg->n_gaits; i++) {
        const double v[] = {rows[i].omega_lin, rows[i].omega_ql, rows[i].omega_nl,
                            rows[i].omega_opt};
        for (int k = 0; k < 4; k++)
            if (isfinite(v[k])) {
                *lo = fmin(*lo, v[k]);
                *hi = fmax(*hi, v[k]);
            }
    }
}

int dsg_plot_figures(const dsg_config *cfg, const dsg_row *rows, const int *done,
                     dsg_plot_figure *out, int max)
{
    int n = 0;
    double lo, hi;
    frequency_range(cfg, rows, &lo, &hi);
    if (any_solved(cfg, rows, done) && n < max)
        out[n++] = (dsg_plot_figure){"fig1a_angle.png", "Figure 1(a): leg angle over one cycle "
                                                        "of the optimal gait, walking (solid) "
                                                        "against jogging (dashed)"};
    if (n < max)
        out[n++] = (dsg_plot_figure){"fig1b_force.png",
                                     "Figure 1(b): normal contact force of the exact model "
                                     "against leg angle; each walking gait (solid) with its "
                                     "equal-area jogging partner (dashed)"};
    if (isfinite(lo) && n < max)
        out[n++] = (dsg_plot_figure){"fig1c_frequencies.png",
                                     "Figure 1(c): natural frequency of each gait: linear, "
                                     "quasi-linear, simulated (omega_nl) and optimal"};
    int res = dsg_output_index("_resonance.csv"), any_res = 0;
    for (int i = 0; i < cfg->n_gaits; i++)
        any_res |= done[i] && dsg_output_present(&rows[i], res, 0);
    if (any_res && n < max)
        out[n++] = (dsg_plot_figure){"resonance.png",
                                     "Resonance: each gait's minimum effort at a fixed period "
                                     "against omega / omega_opt, both relative to its optimum"};
    return n;
}

static void script_figure1(dsg_gp_script *l, const dsg_config *cfg, const dsg_row *rows,
                           const int *done)
{
    FILE *f = l->f;
    if (any_solved(cfg, rows, done)) {
        fputs("\n# Figure 1(a): leg angle over one cycle, walking (solid) against jogging "
              "(dashed): the walking cycles last longer\n",
              f);
        dsg_gp_output(l, "fig1a_angle.png");
        int n_solved = 0;
        for (int i = 0; i < cfg->n_gaits; i++)
            n_solved += solved(rows, done, i);
        int stride = figure_stride(n_solved);
        figure_title(f, "Leg angle over one cycle of the optimal gait", stride, n_solved);
        fputs("set xlabel 't (s)'\nset ylabel 'q1 (rad)'\nset key outside right\nplot ", f);
        int first = 1;
        for (int i = 0, j = 0; i < cfg->n_gaits; i++) {
            if (!solved(rows, done, i) || j++ % stride != 0)
                continue;
            char csv[DSG_NAME_MAX + 8];
            snprintf(csv, sizeof csv, "%s.csv", cfg->gaits[i].name);
            fputs(first ? "" : ", \\\n     ", f);
            dsg_gp_quoted(f, csv);
            fprintf(f, " using 1:2 with lines lw 2 lc %d dt %d title ", pair_colour(cfg, i),
                    cfg->gaits[i].contact.type == DYN_GAIT_JOGGING ? 2 : 1);
            dsg_gp_quoted(f, cfg->gaits[i].name);
            first = 0;
        }
        fputs("\nunset title\n", f);
    }

    /* 1(b): one colour per walking gait and its equal-area partners. */
    fputs("\n# Figure 1(b): normal contact force against leg angle; each walking gait "
          "(solid) with its equal-area jogging partner (dashed)\n",
          f);
    dsg_gp_output(l, "fig1b_force.png");
    /* Every gait with contact is a curve; a walking gait and its partners are drawn or not
     * together, as are the unpaired jogging gaits one by one. */
    int n_contact = 0, group = 0;
    for (int i = 0; i < cfg->n_gaits; i++)
        n_contact += cfg->gaits[i].contact.type != DYN_GAIT_FREE;
    int stride = figure_stride(n_contact);
    figure_title(f, "Normal contact force of the exact model (equal areas per colour)", stride,
                 n_contact);
    fputs("set xlabel 'q (rad)'\nset ylabel 'phi (N)'\nset key outside right\nplot ", f);
    int first = 1;
    for (int i = 0; i < cfg->n_gaits; i++) {
        const dsg_gait *g = &cfg->gaits[i];
        if (g->contact.type != DYN_GAIT_WALKING || group++ % stride != 0)
            continue;
        for (int j = 0; j < cfg->n_gaits; j++) {
            const dsg_gait *h = &cfg->gaits[j];
            if (j != i && strcmp(h->match, g->name) != 0)
                continue;
            fputs(first ? "" : ", \\\n     ", f);
            fprintf(f, "'contact_forces.csv' using 1:%d with lines lw 2 lc %d dt %d title ", j + 2,
                    pair_colour(cfg, i), j == i ? 1 : 2);
            dsg_gp_quoted(f, h->name);
            first = 0;
        }
    }
    for (int j = 0; j < cfg->n_gaits; j++) {
        /* Jogging gaits with their own gamma, not paired with a walking gait. */
        const dsg_gait *h = &cfg->gaits[j];
        if (h->contact.type != DYN_GAIT_JOGGING || h->match[0] || group++ % stride != 0)
            continue;
        fputs(first ? "" : ", \\\n     ", f);
        fprintf(f, "'contact_forces.csv' using 1:%d with lines lw 2 lc %d dt 3 title ", j + 2,
                pair_colour(cfg, j));
        dsg_gp_quoted(f, h->name);
        first = 0;
    }
    if (first)
        fputs("0 notitle", f);
    fputs("\nunset title\n", f);

    /* 1(c): grouped bars from zero, so that a bar's height is its frequency (a range cut
     * to the differences made a 6 % shift look like 75 %). */
    double lo, hi;
    frequency_range(cfg, rows, &lo, &hi);
    if (!isfinite(lo))
        return;
    fputs("\n# Figure 1(c): the four natural frequencies of each gait\n", f);
    dsg_gp_output(l, "fig1c_frequencies.png");
    fprintf(f,
            "set title 'Natural frequency: linear, quasi-linear, simulated, optimal'\n"
            "set style data histograms\nset style histogram clustered gap 1\n"
            "set style fill solid 0.8 border -1\nset boxwidth 0.9\n"
            "set xtics rotate by -30\nset xlabel ''\nset ylabel 'omega (rad/s)'\n"
            "set yrange [0:%.6g]\nset key outside right\nplot ",
            1.08 * hi);
    /* Only the frequencies some gait has (gnuplot rejects an all-NaN histogram column). */
    static const char *const names[4] = {"omega_lin", "omega_ql", "omega_nl", "omega_opt"};
    int first_col = 1;
    for (int k = 0; k < 4; k++) {
        int any = 0;
        for (int i = 0; i < cfg->n_gaits; i++) {
            const double v[] = {rows[i].omega_lin, rows[i].omega_ql, rows[i].omega_nl,
                                rows[i].omega_opt};
            any |= isfinite(v[k]);
        }
        if (!any)
            continue;
        fprintf(f, "%s'frequencies.csv' using %d%s title '%s'", first_col ? "" : ", ", k + 2,
                first_col ? ":xtic(1)" : "", names[k]);
        first_col = 0;
    }
    fputs("\nunset title\nset style data lines\nset xtics norotate\nset yrange [*:*]\n"
          "set style fill empty\n",
          f);
}

/* 1 when output k is an image this gait has the data for. */
static int has_image(const dsg_row *r, int k)
{
    const dsg_gait_output *o = dsg_gait_outputs[k];
    int from = o->plot ? dsg_output_index(o->from) : -1;
    return from >= 0 && dsg_output_present(r, from, 0);
}

/* Image k of the gait (has_image), drawn from its data file. */
static void script_image(dsg_gp_script *l, const dsg_row *r, int k)
{
    const dsg_gait_output *o = dsg_gait_outputs[k];
    char file[DSG_NAME_MAX + 64], from_file[DSG_NAME_MAX + 64];
    dsg_output_file(file, sizeof file, r->gait, k);
    dsg_output_file(from_file, sizeof from_file, r->gait, dsg_output_index(o->from));
    o->plot(l, file, from_file, r);
}

/* The images of a gait named in the outputs table, each drawn from its data file. */
static void script_gait(dsg_gp_script *l, const dsg_row *r)
{
    for (int k = 0; k < dsg_n_gait_outputs; k++)
        if (has_image(r, k))
            script_image(l, r, k);
}

/* An axis label for a swept key: its name and unit. */
static void key_label(FILE *f, const char *key)
{
    char t[64];
    const char *unit = dsg_config_key_unit(key);
    snprintf(t, sizeof t, unit[0] ? "%s (%s)" : "%s", key, unit);
    dsg_gp_quoted(f, t);
}

/* The frequencies of a sweep against its fastest-varying key (the last of its columns),
 * one colour per value of the other swept keys (rows of one value are consecutive: the
 * rows of another value are NaN in its curve, which breaks the line, never joins it). */
static void script_sweep(dsg_gp_script *l, const dsg_config *cfg, int head)
{
    FILE *f = l->f;
    const dsg_gait *g = &cfg->gaits[head];
    int nk = g->n_swept, x = nk; /* x: the column of the fastest key */
    char png[DSG_NAME_MAX + 32], csv[DSG_NAME_MAX + 32];
    snprintf(png, sizeof png, "sweep_%s.png", g->base);
    snprintf(csv, sizeof csv, "sweep_%s.csv", g->base);
    fprintf(f, "\n# sweep %s: the frequencies against %s, a colour per value of the others\n",
            g->base, g->sweep_key);
    dsg_gp_output(l, png);
    fputs("set title ", f);
    dsg_gp_quoted(f, g->base);
    fputs("\nset xlabel ", f);
    key_label(f, g->sweep_key);
    fputs("\nset ylabel 'omega (rad/s)'\nset key outside right\nplot ", f);
    static const char *const freq[4] = {"omega_lin", "omega_ql", "omega_nl", "omega_opt"};
    static const int dash[4] = {3, 2, 4, 1};
    int n = g->sweep_total, per = 1, first = 1;
    /* Rows per value of the other keys: the run of the fastest key. */
    while (per < n && nk > 1) {
        const dsg_gait *a = &cfg->gaits[head], *b = &cfg->gaits[head + per];
        int same = 1;
        for (int k = 0; k < nk - 1; k++)
            same &= a->swept_value[k] == b->swept_value[k];
        if (!same)
            break;
        per++;
    }
    if (nk <= 1)
        per = n;
    int blocks = n / per, stride = figure_stride(4 * blocks);
    for (int b = 0; b < blocks; b += stride) {
        const dsg_gait *a = &cfg->gaits[head + b * per];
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
            fputs(first ? "" : ", \\\n     ", f);
            dsg_gp_quoted(f, csv);
            if (nk > 1)
                fprintf(f, " using (%s1 ? $%d : NaN):%d with linespoints lw 2 lc %d dt %d title ",
                        sel, x, x + 1 + q, b / stride + 1, dash[q]);
            else
                fprintf(f, " using %d:%d with linespoints lw 2 lc %d title ", x, x + 1 + q, q + 1);
            char t[320];
            snprintf(t, sizeof t, "%s%s", freq[q], who);
            dsg_gp_quoted(f, t);
            first = 0;
        }
    }
    fputs("\nunset title\n", f);
}

/* All gaits' resonance curves on one page, each normalised by its own optimum. */
static void script_resonance_library(dsg_gp_script *l, const dsg_config *cfg, const dsg_row *rows,
                                     const int *done, int n)
{
    FILE *f = l->f;
    int k = dsg_output_index("_resonance.csv"), first = 1, n_curves = 0;
    for (int i = 0; i < n; i++)
        n_curves += done[i] && dsg_output_present(&rows[i], k, 0);
    int stride = figure_stride(n_curves);
    for (int i = 0, j = 0; i < n; i++) {
        if (!done[i] || !dsg_output_present(&rows[i], k, 0) || j++ % stride != 0)
            continue;
        if (first) {
            fputs("\n# Resonance: every gait's curve, effort / effort_rms against "
                  "omega / omega_opt\n",
                  f);
            dsg_gp_output(l, "resonance.png");
            figure_title(f, "Minimum effort at a fixed period, normalised by the optimum", stride,
                         n_curves);
            fputs("set xlabel 'omega / omega_opt (ratio)'\nset ylabel 'effort / effort_rms "
                  "(ratio)'\nset logscale y\nset format y '%g'\nset key outside right\nplot ",
                  f);
        }
        char csv[DSG_NAME_MAX + 64];
        dsg_output_file(csv, sizeof csv, rows[i].gait, k);
        fputs(first ? "" : ", \\\n     ", f);
        dsg_gp_quoted(f, csv);
        fprintf(f, " using ($1/%.10g):($3/%.10g) with lines lw 2 lc %d dt %d title ",
                rows[i].omega_opt, rows[i].effort_rms, pair_colour(cfg, i),
                strcmp(rows[i].type, "jogging") == 0 ? 2 : 1);
        dsg_gp_quoted(f, rows[i].gait);
        first = 0;
    }
    if (!first)
        fputs("\nunset title\nunset logscale y\nset format y '% h'\n", f);
}

/* The terminals and defaults every drawing starts from. */
static void script_terminals(FILE *f)
{
    /* Okabe and Ito's colour-blind-safe palette, without its yellow (unreadable on white). */
    fputs("png_terminal = \"set terminal pngcairo size 1000,650 noenhanced font 'sans,11'\"\n"
          "defaults = \"set datafile separator ','; set grid; set style data lines\"\n"
          "@png_terminal\n@defaults\n"
          "set linetype 1 lc rgb '#0072B2'\nset linetype 2 lc rgb '#D55E00'\n"
          "set linetype 3 lc rgb '#009E73'\nset linetype 4 lc rgb '#CC79A7'\n"
          "set linetype 5 lc rgb '#E69F00'\nset linetype 6 lc rgb '#56B4E9'\n"
          "set linetype 7 lc rgb '#000000'\nset linetype 8 lc rgb '#999999'\n"
          "set linetype cycle 8\n",
          f);
}

/* The library's own figures. */
static void script_library(dsg_gp_script *l, const dsg_config *cfg, const dsg_row *rows,
                           const int *done)
{
    script_figure1(l, cfg, rows, done);
    for (int i = 0; i < cfg->n_gaits; i++)
        if (cfg->gaits[i].sweep_total > 1 && cfg->gaits[i].sweep_index == 0)
            script_sweep(l, cfg, i);
    script_resonance_library(l, cfg, rows, done, cfg->n_gaits);
}

int dsg_plot_begin(dsg_plotter *p, const char *dir, const dsg_config *cfg)
{
    memset(p, 0, sizeof *p);
    p->cfg = cfg;
    if (!dsg_gp_available())
        return 0;
    char *header = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&header, &len);
    if (f) {
        script_terminals(f);
        fclose(f);
    }
    p->queued = calloc((size_t)(cfg->n_gaits ? cfg->n_gaits : 1), sizeof *p->queued);
    int st = !f || !header || !p->queued || dsg_gp_live_begin(&p->live, dir, header) ? -1 : 0;
    free(header);
    if (st) {
        dsg_gp_live_abort(&p->live);
        free(p->queued);
        p->queued = NULL;
        return -1;
    }
    p->on = 1;
    return 0;
}

/* Queues the images of gait i, each a block of its own (the last gait's spread over the
 * processes at the end). */
static void queue_gait(dsg_plotter *p, int i, const dsg_row *row, int max_procs, int depth)
{
    for (int k = 0; k < dsg_n_gait_outputs; k++) {
        if (!has_image(row, k))
            continue;
        dsg_gp_script *l = dsg_gp_live_block(&p->live);
        if (!l)
            return;
        script_image(l, row, k);
        dsg_gp_live_send(&p->live, max_procs, depth);
    }
    p->queued[i] = 1;
}

void dsg_plot_on_gait(void *ctx, int gait, const dsg_row *row)
{
    dsg_plotter *p = ctx;
    if (!p->on || gait < 0 || gait >= p->cfg->n_gaits || p->queued[gait])
        return;
    /* One process beside the run (the run has the other core), with a gait's images in hand:
     * busy until the next gait ends unless drawing is faster than computing. After the
     * last gait the cores are free: its images spread over two. */
    int last = ++p->reported == p->cfg->n_gaits;
    if (row_solved(row))
        queue_gait(p, gait, row, last ? 2 : 1, last ? 1 : dsg_n_gait_outputs);
}

void dsg_plot_abort(dsg_plotter *p)
{
    dsg_gp_live_abort(&p->live);
    free(p->queued);
    p->queued = NULL;
    p->on = 0;
}

int dsg_plot_library(const char *dir, const dsg_config *cfg, const dsg_row *rows, const int *done,
                     dsg_plotter *live, int jobs, FILE *msg, char *err, size_t errlen)
{
    dsg_plotter local = {0};
    dsg_plotter *p = live && live->on ? live : &local;
    if (write_forces(dir, cfg, err, errlen) || write_frequencies(dir, cfg, rows, err, errlen)) {
        dsg_plot_abort(p);
        return -1;
    }
    for (int i = 0; i < cfg->n_gaits; i++) {
        const dsg_gait *g = &cfg->gaits[i];
        if (g->sweep_total > 1 && g->sweep_index == 0 && i + g->sweep_total <= cfg->n_gaits &&
            write_sweep(dir, cfg, rows, i, i + g->sweep_total - 1, err, errlen)) {
            dsg_plot_abort(p);
            return -1;
        }
    }
    /* The script draws what the processes drew, from the same commands. */
    dsg_gp_script l = {0};
    dsg_afile af = {0};
    if (dsg_afile_open(&af, dir, "plots.gp", err, errlen)) {
        dsg_plot_abort(p);
        return -1;
    }
    l.f = af.f;
    fprintf(l.f,
            "# Plots of the gait library '%s', written by gaitdesign: run `gnuplot plots.gp`\n"
            "# in this directory to redraw them (it reads the CSV files next to it).\n"
            "# Copy `part` of `parts` copies run at once draws every parts-th gait.\n"
            "if (!exists('prefix')) prefix = ''\n"
            "if (!exists('part')) part = 0\n"
            "if (!exists('parts')) parts = 1\n",
            cfg->library);
    script_terminals(l.f);
    fputs("if (part == 0) {\n", l.f);
    script_library(&l, cfg, rows, done);
    fputs("}\n", l.f);
    for (int i = 0, n = 0; i < cfg->n_gaits; i++)
        if (solved(rows, done, i)) {
            fprintf(l.f, "if (%d %% parts == part) {\n", n++);
            script_gait(&l, &rows[i]);
            fputs("}\n", l.f);
        }
    fputs("set output\n", l.f);
    free(l.files);
    /* A figure this run does not draw would be an earlier run's. */
    dsg_plot_figure fig[4];
    int n_fig = dsg_plot_figures(cfg, rows, done, fig, 4);
    static const char *const library_figures[] = {"fig1a_angle.png", "fig1b_force.png",
                                                  "fig1c_frequencies.png", "resonance.png"};
    for (int k = 0; k < 4; k++) {
        int drawn = 0;
        for (int j = 0; j < n_fig; j++)
            drawn |= strcmp(fig[j].file, library_figures[k]) == 0;
        char path[2048];
        snprintf(path, sizeof path, "%s/%s", dir, library_figures[k]);
        if (!drawn)
            unlink(path);
    }
    if (dsg_afile_commit(&af, err, errlen) || l.out_of_memory) {
        if (l.out_of_memory)
            snprintf(err, errlen, "out of memory for the list of plots of %s/plots.gp", dir);
        dsg_plot_abort(p);
        return -1;
    }
    if (p == &local && dsg_plot_begin(p, dir, cfg) != 0) {
        snprintf(err, errlen, "out of memory for the plots of %s", dir);
        return -1;
    }
    if (!p->on) { /* no gnuplot on the PATH (dsg_plot_begin looked) */
        dsg_plot_abort(p);
        if (msg)
            fprintf(msg,
                    "gaitdesign: gnuplot is not installed: wrote the plot data and "
                    "%s/plots.gp (run `gnuplot plots.gp` there to draw them)\n",
                    dir);
        return 1;
    }
    /* Now the run's cores are free: the rest (a merge: every gait), then the library. */
    int procs = jobs > 2 ? jobs : 2;
    for (int i = 0; i < cfg->n_gaits; i++)
        if (solved(rows, done, i) && !p->queued[i])
            queue_gait(p, i, &rows[i], procs, 1);
    dsg_gp_script *lib = dsg_gp_live_block(&p->live);
    if (lib) {
        script_library(lib, cfg, rows, done);
        dsg_gp_live_send(&p->live, procs, 1);
    }
    int st = dsg_gp_live_finish(&p->live, procs, cfg->stop, err, errlen);
    if (!lib && st == 0) {
        snprintf(err, errlen, "out of memory for the plots of %s", dir);
        st = -1;
    }
    dsg_plot_abort(p);
    return st;
}
