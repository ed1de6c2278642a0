/* Plots of a library with gnuplot (pngcairo): the paper's Figure 1 for our data, each
 * gait's cycle and controller settling, and each sweep. The data files and the script
 * DIR/plots.gp are always written; gnuplot draws them when it is installed. */
#ifndef DSG_PLOT_H
#define DSG_PLOT_H

#include <stddef.h>
#include <stdio.h>

#include "dsg_config.h"
#include "dsg_summary.h"

/* The plots of a finished run in dir (rows[i] for every gait, done[i] set when it ran),
 * drawn by `jobs` gnuplot processes.
 * Returns 0 when the PNG files were drawn, 1 when gnuplot is not installed (the data and
 * script are there; a note goes to msg), -1 with a message in err. */
typedef struct {
    const char *file;    /* in DIR */
    const char *caption; /* what the report says about it */
} dsg_plot_figure;

/* The library's own figures (Figure 1) that dsg_plot_library draws for these rows, at most
 * max into out. Returns how many. */
int dsg_plot_figures(const dsg_config *cfg, const dsg_row *rows, const int *done,
                     dsg_plot_figure *out, int max);

int dsg_plot_library(const char *dir, const dsg_config *cfg, const dsg_row *rows, const int *done,
                     int jobs, FILE *msg, char *err, size_t errlen);

#endif
