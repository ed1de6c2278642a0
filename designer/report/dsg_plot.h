/* Plots of a library with gnuplot (pngcairo): the library's images (its outputs table,
 * dsg_library_outputs: Figure 1 for our data, each sweep, the resonance page) and each
 * gait's (dsg_gait_outputs). The data files and the script DIR/plots.gp are always
 * written; gnuplot draws them when it is installed. */
#ifndef DSG_PLOT_H
#define DSG_PLOT_H

#include <stddef.h>
#include <stdio.h>

#include "dsg_config.h"
#include "dsg_gp_live.h"
#include "dsg_summary.h"

/* A run's drawing: each gait's images drawn by a gnuplot process beside the run as soon as
 * the gait has finished, the library's figures at the end. */
typedef struct {
    const dsg_config *cfg;
    int *queued;  /* per gait: its images are being drawn */
    int reported; /* gaits finished so far */
    int on;       /* gnuplot is installed and the drawing has begun */
    dsg_gp_live live;
} dsg_plotter;

/* Begins the drawing of a run into dir (p stays off without gnuplot). Returns 0, or -1
 * when out of memory (p off). */
int dsg_plot_begin(dsg_plotter *p, const char *dir, const dsg_config *cfg);

/* A dsg_run_options.on_gait (ctx: a dsg_plotter): a finished gait's images, drawn now when
 * it was solved. */
void dsg_plot_on_gait(void *ctx, int gait, const dsg_row *row);

/* Ends the drawing at once and removes its images (a run that publishes nothing). Harmless
 * on a plotter that is off or finished. */
void dsg_plot_abort(dsg_plotter *p);

/* The plots of a finished run in dir (rows[i] for every gait, done[i] set when it ran):
 * the data and script, and the images (those of live, when it is on, already begun; the
 * rest drawn now by up to max(2, jobs) gnuplot processes, at most 16). Finishes live.
 * Returns 0 when the images were drawn, 1 when gnuplot is not installed (the data and
 * script are there; a note goes to msg), -1 with a message in err. */
int dsg_plot_library(const char *dir, const dsg_config *cfg, const dsg_row *rows, const int *done,
                     dsg_plotter *live, int jobs, FILE *msg, char *err, size_t errlen);

#endif
