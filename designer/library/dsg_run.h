/* Running a library: the gaits in warm-start chains along their sweeps, one after another
 * or in worker processes (MUMPS' sequential build is not thread-safe), with a progress
 * line per gait and a clean stop on interruption. */
#ifndef DSG_RUN_H
#define DSG_RUN_H

#include <signal.h>
#include <stdio.h>

#include "dsg_config.h"
#include "dsg_sink.h"
#include "dsg_summary.h"

typedef struct {
    int jobs;            /* worker processes; 1 runs in this process */
    int warm_sweeps;     /* 1: each swept gait starts from its solved neighbour */
    int chain_length;    /* gaits per warm-start chain (a fixed number, so that the results
                          * do not depend on jobs) */
    int shard, n_shards; /* run only part `shard` of `n_shards` (dsg_shard_of_gaits); 0, 1: all */
    int *gait_failed;    /* NULL, or per gait: set to 1 for every gait that failed */
    FILE *progress;      /* one line per finished gait, or NULL */
    volatile sig_atomic_t *interrupted; /* set by a signal handler: stop between gaits */
    /* NULL, or called in this process with each gait's row as soon as the gait finished */
    void (*on_gait)(void *ctx, int gait, const dsg_row *row);
    void *on_gait_ctx;
    /* NULL: each gait's files go into the directory. Else per gait: its data files, in
     * memory (dsg_run_gait), and none is written. */
    dsg_sink *sinks;
} dsg_run_options;

/* Defaults: one job, warm sweeps in chains of 5, no progress. */
dsg_run_options dsg_run_options_default(void);

/* Runs every gait of cfg whose analysis succeeded (rows from dsg_analyze_gait), writing
 * the per-gait files into dir; done[i] is set for every gait that finished. Returns the
 * number of gaits that failed (their rows say why), or -1 with a message when workers
 * could not be started. */
int dsg_run_library(const dsg_config *cfg, const char *dir, const dsg_run_options *o, dsg_row *rows,
                    int *done, char *err, size_t errlen);

/* The optimiser alone over every gait of cfg, one after another, warm-started along
 * dsg_warm_chains (warm = 0: each from its natural oscillation). Fills T (s) and effort
 * (N m) per gait and adds the solve time to *ms. Returns the total iterations, or -1 when
 * a gait does not solve. */
int dsg_optimise_chains(const dsg_config *cfg, int chain_length, int warm, double *T,
                        double *effort, double *ms);

/* The part of N each gait belongs to: whole warm-start chains, each in turn to the part
 * with the fewest gaits so far, so that a gait's results do not depend on N. Fills shard[i] (0 <=
 * shard[i] < n_shards); returns 0, or -1 when out of memory. */
int dsg_shard_of_gaits(const dsg_config *cfg, const dsg_run_options *o, int n_shards, int *shard);

/* Warm-start chains: from[i] is the index of the gait gait i starts from, or -1. */
void dsg_warm_chains(const dsg_config *cfg, int chain_length, int warm, int *from);

#endif
