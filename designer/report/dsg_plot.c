#include "dsg_plot.h"

#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "dsg_gnuplot.h"
#include "dsg_io.h"
#include "dsg_library_outputs.h"
#include "dsg_outputs.h"

/* Plotted: the gaits of this run whose images are drawn. */
static int solved(const dsg_row *r, const int *done, int i)
{
    return done[i] && dsg_gait_solved(&r[i]);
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

/* The library's own images, in the order of its outputs table. */
static void script_library(dsg_gp_script *l, const dsg_library_result *r)
{
    for (int k = 0; k < dsg_n_library_outputs; k++) {
        if (!dsg_library_is_image(k))
            continue;
        for (int h = dsg_library_first(r->cfg, k); h != DSG_LIB_END;
             h = dsg_library_next(r->cfg, k, h))
            if (dsg_library_has(r, k, h)) {
                char file[DSG_NAME_MAX + 64];
                dsg_library_file(file, sizeof file, r->cfg, k, h);
                dsg_library_outputs[k]->plot(l, r, h, file);
            }
    }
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
    if (dsg_gait_solved(row))
        queue_gait(p, gait, row, last ? 2 : 1, last ? 1 : dsg_n_gait_outputs);
}

void dsg_plot_abort(dsg_plotter *p)
{
    dsg_gp_live_abort(&p->live);
    free(p->queued);
    p->queued = NULL;
    p->on = 0;
}

/* The library's image of one file (not a sweep's) this run does not draw would be an
 * earlier run's. */
static void remove_stale_images(const dsg_library_result *r, const char *dir)
{
    for (int k = 0; k < dsg_n_library_outputs; k++) {
        if (!dsg_library_is_image(k) || dsg_library_first(r->cfg, k) != DSG_LIB_ONCE ||
            dsg_library_has(r, k, DSG_LIB_ONCE))
            continue;
        char path[2048];
        snprintf(path, sizeof path, "%s/%s", dir, dsg_library_outputs[k]->name);
        unlink(path);
    }
}

/* DIR/plots.gp: the library's images, then each solved gait's (a block per gait, for
 * `parts` copies of gnuplot). Returns 0, or -1 with a message. */
static int write_script(const char *dir, const dsg_library_result *r, char *err, size_t errlen)
{
    const dsg_config *cfg = r->cfg;
    dsg_gp_script l = {0};
    dsg_afile af = {0};
    if (dsg_afile_open(&af, dir, dsg_lib_plots_gp.name, err, errlen))
        return -1;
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
    script_library(&l, r);
    fputs("}\n", l.f);
    for (int i = 0, n = 0; i < cfg->n_gaits; i++)
        if (solved(r->rows, r->done, i)) {
            fprintf(l.f, "if (%d %% parts == part) {\n", n++);
            script_gait(&l, &r->rows[i]);
            fputs("}\n", l.f);
        }
    fputs("set output\n", l.f);
    free(l.files);
    remove_stale_images(r, dir);
    if (dsg_afile_commit(&af, err, errlen) || l.out_of_memory) {
        if (l.out_of_memory)
            snprintf(err, errlen, "out of memory for the list of plots of %s/plots.gp", dir);
        return -1;
    }
    return 0;
}

/* The images with p's processes (on): the gaits' not yet queued (a merge: every gait),
 * then the library's, by up to procs gnuplot processes. Finishes and ends p. */
static int draw_rest(dsg_plotter *p, const char *dir, const dsg_library_result *r, int procs,
                     char *err, size_t errlen)
{
    const dsg_config *cfg = r->cfg;
    for (int i = 0; i < cfg->n_gaits; i++)
        if (solved(r->rows, r->done, i) && !p->queued[i])
            queue_gait(p, i, &r->rows[i], procs, 1);
    dsg_gp_script *lib = dsg_gp_live_block(&p->live);
    if (lib) {
        script_library(lib, r);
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

int dsg_plot_library(const char *dir, const dsg_config *cfg, const dsg_row *rows, const int *done,
                     dsg_plotter *live, int jobs, FILE *msg, char *err, size_t errlen)
{
    dsg_plotter local = {0};
    dsg_plotter *p = live && live->on ? live : &local;
    const dsg_library_result r = {cfg, rows, done};
    /* The script draws what the processes drew, from the same commands. */
    if (dsg_write_library_outputs(&r, DSG_LIB_PLOT_DATA, dir, err, errlen) ||
        write_script(dir, &r, err, errlen)) {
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
    return draw_rest(p, dir, &r, jobs > 2 ? jobs : 2, err, errlen);
}
