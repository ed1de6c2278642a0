/* Finishing a library: from the rows of its gaits, the files that describe it as a whole
 * (analysis.csv, summary.csv, the plots and animations, the report page index.html). */
#ifndef DSG_FINISH_H
#define DSG_FINISH_H

#include <stddef.h>
#include <stdio.h>

#include "dsg_config.h"
#include "dsg_summary.h"

typedef struct {
    int jobs;                /* gnuplot processes drawing the plots */
    FILE *msg;               /* notes (gnuplot missing, files written), or NULL */
    const char *config_text; /* the config the library came from, for the report, or NULL */
    size_t config_len;
} dsg_finish_options;

/* Writes DIR/analysis.csv and DIR/summary.csv from rows (one per gait of cfg; done[i]
 * set for every gait that ran), then the plots and the report page. A plot that cannot be
 * drawn is a note, not an error. Returns 0, or -1 with a message when the summary or the
 * report could not be written. */
int dsg_finish_library(const char *dir, const dsg_config *cfg, const dsg_row *rows, const int *done,
                       const dsg_finish_options *o, char *err, size_t errlen);

#endif
