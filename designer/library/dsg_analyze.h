/* `gaitdesign analyze`: the natural frequencies of every gait of a library. */
#ifndef DSG_ANALYZE_H
#define DSG_ANALYZE_H

#include <stddef.h>
#include <stdio.h>

#include "dsg_config.h"
#include "dsg_summary.h"

/* Analyses cfg's gaits in order, each row printed on out (NULL: not printed) and written to
 * DIR/analysis.csv's temporary file (dir NULL: no file) as soon as it is computed, so that
 * no row is kept unless keep (NULL, or one row per gait) asks for them; the file is renamed
 * into place at the end. Returns 0, 1 when a gait failed (its row says why), or -1 with a
 * message in err when analysis.csv could not be written (no file then). */
int dsg_analyze_library(const dsg_config *cfg, const char *dir, FILE *out, dsg_row *keep, char *err,
                        size_t errlen);

#endif
