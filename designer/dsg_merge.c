#include "dsg_merge.h"

#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "dsg_finish.h"
#include "dsg_freq.h"
#include "dsg_provenance.h"
#include "dsg_run.h"
#include "dsg_shard.h"
#include "dsg_summary.h"

typedef struct {
    dsg_row *rows;
    int *done, *failed, *shard_of, *missing;
} merge_state;

static void merge_state_free(merge_state *s)
{
    free(s->rows);
    free(s->done);
    free(s->failed);
    free(s->shard_of);
    free(s->missing);
}

/* The parts' rows over the analysis of every gait; returns the number of missing parts. */
static int join_parts(const char *dir, const dsg_config *cfg, int n_shards, merge_state *s)
{
    int n_missing = 0;
    for (int i = 0; i < cfg->n_gaits; i++)
        dsg_analyze_gait(cfg, i, &s->rows[i]);
    for (int k = 0; k < n_shards; k++) {
        char why[1400];
        int st =
            dsg_shard_load(dir, k, n_shards, cfg, s->rows, s->done, s->failed, why, sizeof why);
        if (st == 0)
            continue;
        int n_gaits = 0;
        for (int i = 0; i < cfg->n_gaits; i++) {
            if (s->shard_of[i] != k)
                continue;
            n_gaits++;
            s->done[i] = 0;
            snprintf(s->rows[i].status, sizeof s->rows[i].status, "shard:missing");
        }
        fprintf(stderr, "gaitdesign: %s: its %d gaits are missing from the summary\n", why,
                n_gaits);
        s->missing[n_missing++] = k;
    }
    return n_missing;
}

static int merge(const char *dir, const dsg_config *cfg, int n_shards, FILE *msg, int argc,
                 char *const *argv)
{
    time_t start = time(NULL);
    int n = cfg->n_gaits ? cfg->n_gaits : 1;
    merge_state s = {.rows = calloc((size_t)n, sizeof *s.rows),
                     .done = calloc((size_t)n, sizeof(int)),
                     .failed = calloc((size_t)n, sizeof(int)),
                     .shard_of = calloc((size_t)n, sizeof(int)),
                     .missing = calloc((size_t)n_shards, sizeof(int))};
    dsg_run_options ro = dsg_run_options_default();
    if (!s.rows || !s.done || !s.failed || !s.shard_of || !s.missing ||
        dsg_shard_of_gaits(cfg, &ro, n_shards, s.shard_of)) {
        fprintf(stderr, "gaitdesign: out of memory\n");
        merge_state_free(&s);
        return 2;
    }
    int n_missing = join_parts(dir, cfg, n_shards, &s);
    int n_failed = 0;
    for (int i = 0; i < cfg->n_gaits; i++)
        n_failed += s.failed[i] || !s.done[i];
    dsg_print_summary(stdout, s.rows, cfg->n_gaits);
    char err[1024];
    int rc = n_failed || n_missing ? 1 : 0;
    if (dsg_finish_library(dir, cfg, s.rows, s.done, 1, msg, err, sizeof err)) {
        fprintf(stderr, "gaitdesign: %s\n", err);
        rc = 2;
    }
    dsg_run_record rec = {.argc = argc,
                          .argv = argv,
                          .n_shards = n_shards,
                          .merged = 1,
                          .missing = s.missing,
                          .n_missing = n_missing,
                          .start = start,
                          .end = time(NULL),
                          .status = n_missing ? "incomplete" : "finished",
                          .n_gaits = cfg->n_gaits,
                          .n_failed = n_failed};
    if (rc != 2 && (dsg_write_config_copy(dir, cfg, err, sizeof err) ||
                    dsg_write_run_record(dir, cfg, &rec, err, sizeof err))) {
        fprintf(stderr, "gaitdesign: %s\n", err);
        rc = 2;
    }
    if (msg && n_missing)
        fprintf(msg, "merged %d of %d shards: re-run the missing ones, then merge again\n",
                n_shards - n_missing, n_shards);
    merge_state_free(&s);
    return rc;
}

int dsg_merge_library(const char *dir, const dsg_config *cfg, FILE *msg, int argc,
                      char *const *argv)
{
    int n_shards;
    char *text = NULL, path[1400], err[2048];
    size_t len = 0;
    if (dsg_shard_find(dir, &n_shards, &text, &len, path, sizeof path, err, sizeof err)) {
        fprintf(stderr, "gaitdesign: %s\n", err);
        return 2;
    }
    int rc;
    if (cfg) {
        if (len != cfg->text_len || memcmp(text, cfg->text, len) != 0) {
            fprintf(stderr, "gaitdesign: %s is not the config of the shards (%s)\n", cfg->source,
                    path);
            rc = 2;
        } else {
            rc = merge(dir, cfg, n_shards, msg, argc, argv);
        }
    } else {
        dsg_config own;
        if (dsg_config_load_data(text, len, path, &own, err, sizeof err)) {
            fprintf(stderr, "gaitdesign: %s\n", err);
            rc = 2;
        } else {
            rc = merge(dir, &own, n_shards, msg, argc, argv);
            dsg_config_free(&own);
        }
    }
    free(text);
    return rc;
}
