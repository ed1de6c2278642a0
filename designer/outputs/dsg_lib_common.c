/* What the library's figures share (dsg_lib_figures_impl.h), and the instances of the
 * library's outputs table. */
#include <math.h>
#include <stdio.h>

#include "dsg_answer.h"
#include "dsg_lib_figures_impl.h"
#include "dsg_outputs.h"

/* Curves at most on a figure of the whole library: one gnuplot plot holds every point of its
 * curves at once, so gnuplot's memory would grow with the library, and beyond a few dozen
 * curves neither the key nor the curves can be read. A larger library draws every
 * stride-th gait. */
enum { MAX_CURVES = 24 };

int dsg_lib_stride(int curves)
{
    return curves > MAX_CURVES ? (curves + MAX_CURVES - 1) / MAX_CURVES : 1;
}

void dsg_lib_next_curve(FILE *f, int *first)
{
    fputs(*first ? "" : ", \\\n     ", f);
    *first = 0;
}

void dsg_lib_title(FILE *f, const char *title, int stride, int n)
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

/* One colour per walking gait and its equal-area partners (the gaits whose match_area names
 * it), then one per other gait; the palette (the plot script's terminals) repeats after
 * eight. */
int dsg_lib_colour(const dsg_config *cfg, int i)
{
    int head = cfg->gaits[i].match[0] ? dsg_gait_named(cfg, cfg->gaits[i].match) : i;
    if (head < 0)
        head = i;
    int colour = 1;
    for (int j = 0; j < head; j++)
        colour += !cfg->gaits[j].match[0] || dsg_gait_named(cfg, cfg->gaits[j].match) < 0;
    return colour;
}

int dsg_gait_solved(const dsg_row *r)
{
    return isfinite(r->T_opt) && dsg_output_present(r, dsg_output_index(".csv"), 0);
}

int dsg_lib_plotted(const dsg_library_result *r, int i)
{
    return r->done[i] && dsg_gait_solved(&r->rows[i]);
}

void dsg_lib_frequency_range(const dsg_library_result *r, double *lo, double *hi)
{
    *lo = INFINITY;
    *hi = -INFINITY;
    for (int i = 0; i < r->cfg->n_gaits; i++) {
        const dsg_row *w = &r->rows[i];
        const double v[] = {w->omega_lin, w->omega_ql, w->omega_nl, w->omega_opt};
        for (int k = 0; k < 4; k++)
            if (isfinite(v[k])) {
                *lo = fmin(*lo, v[k]);
                *hi = fmax(*hi, v[k]);
            }
    }
}

int dsg_sweep_head(const dsg_config *cfg, int i)
{
    const dsg_gait *g = &cfg->gaits[i];
    return g->sweep_total > 1 && g->sweep_index == 0;
}
