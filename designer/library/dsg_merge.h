/* The merge of a sharded library (SPEC 9.6): the parts in DIR/shards joined into the
 * summary, analysis, plots and report of the whole library, as one run would write them. */
#ifndef DSG_MERGE_H
#define DSG_MERGE_H

#include <stdio.h>

#include "dsg_config.h"

/* Where a merge speaks and what it was asked: each stream may be NULL (nothing said). */
typedef struct {
    FILE *msg;   /* progress notes */
    FILE *errs;  /* errors, as the command line prints them */
    FILE *table; /* the summary table */
    int wait;    /* for DIR's lock (--wait) */
    int argc;    /* the command line, for DIR/run.yaml */
    char *const *argv;
} dsg_merge_options;

/* Merges the parts in dir. cfg: the config the parts must have run, or NULL to take theirs
 * (DIR/shards/K-of-N/config.yaml). The gaits of a missing or unfinished part keep their
 * analysis and the status "shard:missing"; each such part is named on o->errs. Returns the
 * exit status of SPEC 6: 0 every gait done, 1 a gait failed, a part is missing or the
 * results could not be written (nothing published), 2 parts that cannot be merged or DIR in
 * use (the message on o->errs). */
int dsg_merge_library(const char *dir, const dsg_config *cfg, const dsg_merge_options *o);

#endif
