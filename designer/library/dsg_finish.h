/* Finishing a library: from the rows of its gaits, the files that describe it as a whole
 * (analysis.csv, summary.csv, the plots and animations, the report page index.html). */
#ifndef DSG_FINISH_H
#define DSG_FINISH_H

#include <stddef.h>
#include <stdio.h>

#include "dsg_config.h"
#include "dsg_plot.h"
#include "dsg_summary.h"

/* Writes DIR/analysis.csv and DIR/summary.csv from rows (one per gait of cfg; done[i]
 * set for every gait that ran), then the plots (finishing live, the drawing begun during
 * the run, or NULL; up to max(2, jobs) gnuplot processes, at most 16) and the report page
 * (with the config text cfg->text). Notes go to msg; a plot that cannot be drawn is said on
 * errs (each may be NULL), not an error. Returns 0, or -1 with a message when the summary or the
 * report could not be written. */
int dsg_finish_library(const char *dir, const dsg_config *cfg, const dsg_row *rows, const int *done,
                       dsg_plotter *live, int jobs, FILE *msg, FILE *errs, char *err,
                       size_t errlen);

#endif
