/* The report page of a library, DIR/index.html (SPEC 9.5): one self-contained page (style
 * and its one small script inline, relative links only) with the library's name, config
 * text, tool version and date, the summary table with units (failed rows marked with
 * their reason), Figure 1 and the library's other images, each gait's images and files, the
 * sweeps and links to the data as the outputs tables (dsg_library_outputs, dsg_gait_outputs)
 * list them. */
#ifndef DSG_REPORT_H
#define DSG_REPORT_H

#include <stddef.h>

#include "dsg_config.h"
#include "dsg_summary.h"

/* How the plots went: drawn, gnuplot not installed, or gnuplot failed. */
typedef enum { DSG_PLOTS_DRAWN, DSG_PLOTS_NO_GNUPLOT, DSG_PLOTS_FAILED } dsg_plots_state;

typedef struct {
    const char *config_text; /* the config the library came from, or NULL */
    size_t config_len;
    dsg_plots_state plots;
    const char *plots_error; /* gnuplot's complaint when plots == DSG_PLOTS_FAILED */
} dsg_report_input;

/* Writes DIR/index.html atomically for the rows of cfg's gaits (done[i] set for each gait
 * that ran). Returns 0, or -1 with a message. */
int dsg_write_report(const char *dir, const dsg_config *cfg, const dsg_row *rows, const int *done,
                     const dsg_report_input *in, char *err, size_t errlen);

#endif
