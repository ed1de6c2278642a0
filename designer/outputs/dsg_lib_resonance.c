/* The library's resonance page, resonance.png: every gait's resonance curve
 * (<gait>_resonance.csv) normalised by its own optimum. */
#include <string.h>

#include "dsg_lib_figures_impl.h"
#include "dsg_outputs.h"

/* 1 when gait i ran and has its resonance curve (output k). */
static int has_curve(const dsg_library_result *r, int i, int k)
{
    return r->done[i] && dsg_output_present(&r->rows[i], k, 0);
}

static int any_curve(const dsg_library_result *r, int head)
{
    (void)head;
    int k = dsg_output_index("_resonance.csv"), any = 0;
    for (int i = 0; i < r->cfg->n_gaits; i++)
        any |= has_curve(r, i, k);
    return any;
}

static void plot_resonance(dsg_gp_script *l, const dsg_library_result *r, int head,
                           const char *file)
{
    (void)head;
    FILE *f = l->f;
    int k = dsg_output_index("_resonance.csv"), n = r->cfg->n_gaits, first = 1, n_curves = 0;
    for (int i = 0; i < n; i++)
        n_curves += has_curve(r, i, k);
    int stride = dsg_lib_stride(n_curves);
    fputs("\n# Resonance: every gait's curve, effort / effort_rms against omega / omega_opt\n", f);
    dsg_gp_output(l, file);
    dsg_lib_title(f, "Minimum effort at a fixed period, normalised by the optimum", stride,
                  n_curves);
    fputs("set xlabel 'omega / omega_opt (ratio)'\nset ylabel 'effort / effort_rms "
          "(ratio)'\nset logscale y\nset format y '%g'\nset key outside right\nplot ",
          f);
    for (int i = 0, j = 0; i < n; i++) {
        const dsg_row *w = &r->rows[i];
        if (!has_curve(r, i, k) || j++ % stride != 0)
            continue;
        char csv[DSG_NAME_MAX + 64];
        dsg_output_file(csv, sizeof csv, w->gait, k);
        dsg_lib_next_curve(f, &first);
        dsg_gp_quoted(f, csv);
        fprintf(f, " using ($1/%.10g):($3/%.10g) with lines lw 2 lc %d dt %d title ", w->omega_opt,
                w->effort_rms, dsg_lib_colour(r->cfg, i), strcmp(w->type, "jogging") == 0 ? 2 : 1);
        dsg_gp_quoted(f, w->gait);
    }
    fputs("\nunset title\nunset logscale y\nset format y '% h'\n", f);
}

const dsg_library_output dsg_lib_resonance_png = {
    .name = "resonance.png",
    .caption = "Resonance: each gait's minimum effort at a fixed period against omega / "
               "omega_opt, both relative to its optimum",
    .stage = DSG_LIB_IMAGE,
    .has = any_curve,
    .needs = "a solved gait with its resonance curve (analysis.resonance.points > 0)",
    .plot = plot_resonance};
