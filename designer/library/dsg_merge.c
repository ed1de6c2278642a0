#include "dsg_merge.h"

#include <errno.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "dsg_answer.h"
#include "dsg_design.h"
#include "dsg_finish.h"
#include "dsg_freq.h"
#include "dsg_generation.h"
#include "dsg_library_load.h"
#include "dsg_outputs.h"
#include "dsg_provenance.h"
#include "dsg_publish.h"
#include "dsg_run.h"
#include "dsg_shard.h"
#include "dsg_summary.h"

typedef struct {
    dsg_row *rows;
    int *done, *failed, *shard_of, *missing;
    FILE *errs; /* where the errors go (may be NULL) */
} merge_state;

/* An error line on errs (may be NULL), as the command line prints it. */
static void say(FILE *errs, const char *fmt, ...)
{
    if (!errs)
        return;
    va_list ap;
    va_start(ap, fmt);
    fputs("gaitdesign: ", errs);
    vfprintf(errs, fmt, ap);
    fputc('\n', errs);
    va_end(ap);
}

static void merge_state_free(merge_state *s)
{
    free(s->rows);
    free(s->done);
    free(s->failed);
    free(s->shard_of);
    free(s->missing);
}

/* The parts' rows over the analysis of every gait; returns the number of missing parts,
 * or -1 when a part's rows are refused (err says which part and record). */
static int join_parts(const char *dir, const dsg_config *cfg, int n_shards, merge_state *s,
                      char *err, size_t errlen)
{
    int n_missing = 0;
    for (int i = 0; i < cfg->n_gaits; i++)
        dsg_analyze_gait(cfg, i, &s->rows[i]);
    for (int k = 0; k < n_shards; k++) {
        char why[1400];
        int st = dsg_shard_load(dir, k, n_shards, cfg, s->shard_of, s->rows, s->done, s->failed,
                                why, sizeof why);
        if (st == 0)
            continue;
        if (st < 0) {
            snprintf(err, errlen, "%s: refused; re-run shard %d/%d, then merge again", why, k,
                     n_shards);
            return -1;
        }
        int n_gaits = 0;
        for (int i = 0; i < cfg->n_gaits; i++) {
            if (s->shard_of[i] != k)
                continue;
            n_gaits++;
            s->done[i] = 0;
            dsg_row_set_status(&s->rows[i], DSG_STATUS_SHARD_MISSING, NULL);
        }
        say(s->errs, "%s: its %d gaits are missing from the summary", why, n_gaits);
        s->missing[n_missing++] = k;
    }
    return n_missing;
}

/* 0 when no part is running (its lock is free), else -1 with a message. */
static int parts_idle(const char *dir, int n_shards, char *err, size_t errlen)
{
    for (int k = 0; k < n_shards; k++) {
        char part[1100];
        dsg_shard_dir(part, sizeof part, dir, k, n_shards);
        if (access(part, F_OK) != 0)
            continue;
        int fd = dsg_lock_dir(part, DSG_LOCK_FILE, 0, NULL, NULL, err, errlen);
        if (fd < 0)
            return -1;
        close(fd);
        /* Idle, and no shard can start while the merge holds DIR: what a killed one left
         * half-written goes. */
        dsg_remove_temporaries(part);
    }
    return 0;
}

/* A library-level shared design's files (dsg_design_files), which every part solved and
 * wrote alike: those of the first part that has them. */
static int gather_design(const char *dir, int n_shards, const char *stage, char *err, size_t errlen)
{
    for (int f = 0; dsg_design_files[f]; f++)
        for (int k = 0; k < n_shards; k++) {
            char src[1400], dst[1400];
            dsg_shard_dir(src, sizeof src, dir, k, n_shards);
            snprintf(src + strlen(src), sizeof src - strlen(src), "/%s", dsg_design_files[f]);
            snprintf(dst, sizeof dst, "%s/%s", stage, dsg_design_files[f]);
            if (access(src, F_OK) != 0)
                continue;
            if (link(src, dst) != 0) {
                snprintf(err, errlen, "cannot link %s to %s: %s", src, dst, strerror(errno));
                return -1;
            }
            break;
        }
    return 0;
}

/* The per-gait files of every joined gait, from its part into the generation. */
static int gather_files(const char *dir, const dsg_config *cfg, int n_shards, const merge_state *s,
                        const char *stage, char *err, size_t errlen)
{
    for (int i = 0; i < cfg->n_gaits; i++) {
        char part[1100];
        dsg_shard_dir(part, sizeof part, dir, s->shard_of[i], n_shards);
        if (s->done[i] && dsg_link_gait_outputs(part, stage, &s->rows[i], err, errlen))
            return -1;
    }
    return 0;
}

/* 1 when DIR's current generation is a run's or a merge's that had every gait: its
 * run.yaml says "status: finished". */
static int current_is_complete(const char *dir)
{
    char path[1400], text[8192];
    snprintf(path, sizeof path, "%s/current/run.yaml", dir);
    FILE *f = fopen(path, "r");
    if (!f)
        return 0;
    size_t n = fread(text, 1, sizeof text - 1, f);
    fclose(f);
    text[n] = '\0';
    return strstr(text, "\nstatus: finished\n") != NULL;
}

static int merge(const char *dir, const dsg_config *cfg, int n_shards, const dsg_merge_options *o)
{
    FILE *msg = o->msg, *errs = o->errs;
    time_t start = time(NULL);
    int n = cfg->n_gaits ? cfg->n_gaits : 1;
    merge_state s = {.rows = calloc((size_t)n, sizeof *s.rows),
                     .done = calloc((size_t)n, sizeof(int)),
                     .failed = calloc((size_t)n, sizeof(int)),
                     .shard_of = calloc((size_t)n, sizeof(int)),
                     .missing = calloc((size_t)n_shards, sizeof(int)),
                     .errs = errs};
    dsg_run_options ro = dsg_run_options_default();
    if (!s.rows || !s.done || !s.failed || !s.shard_of || !s.missing ||
        dsg_shard_of_gaits(cfg, &ro, n_shards, s.shard_of)) {
        say(errs, "out of memory");
        merge_state_free(&s);
        return 2;
    }
    char err[1400];
    dsg_generation gen;
    /* Exclusive for the whole merge: a shard (which holds DIR's lock shared) cannot start
     * or write while the parts are joined and published. */
    int lock = dsg_lock_dir(dir, DSG_LOCK_FILE, o->wait, msg, NULL, err, sizeof err);
    if (lock < 0 || parts_idle(dir, n_shards, err, sizeof err) ||
        dsg_generation_begin(&gen, dir, err, sizeof err)) {
        say(errs, "%s", err);
        if (lock >= 0)
            close(lock);
        merge_state_free(&s);
        return 2;
    }
    int n_missing = join_parts(dir, cfg, n_shards, &s, err, sizeof err);
    if (n_missing > 0 && current_is_complete(dir)) {
        snprintf(err, sizeof err,
                 "%s holds a complete generation: a merge missing %d of %d shards is not "
                 "published over it; re-run them, then merge again",
                 dir, n_missing, n_shards);
        n_missing = -1;
    }
    if (n_missing < 0) {
        say(errs, "%s", err);
        dsg_generation_abandon(&gen);
        say(errs, "nothing was published; %s holds the previous results", dir);
        close(lock);
        merge_state_free(&s);
        return 2;
    }
    int n_failed = 0;
    for (int i = 0; i < cfg->n_gaits; i++)
        n_failed += s.failed[i] || !s.done[i];
    if (o->table)
        dsg_print_results(o->table, cfg, s.rows, cfg->n_gaits);
    int rc = n_failed || n_missing ? 1 : 0, bad = 0;
    if (gather_files(dir, cfg, n_shards, &s, gen.stage, err, sizeof err) ||
        gather_design(dir, n_shards, gen.stage, err, sizeof err) ||
        dsg_finish_library(gen.stage, cfg, s.rows, s.done, NULL, 1, msg, errs, err, sizeof err)) {
        say(errs, "%s", err);
        bad = 1;
    }
    dsg_run_record rec = {.argc = o->argc,
                          .argv = o->argv,
                          .n_shards = n_shards,
                          .merged = 1,
                          .missing = s.missing,
                          .n_missing = n_missing,
                          .start = start,
                          .end = time(NULL),
                          .status = n_missing ? "incomplete" : "finished",
                          .n_gaits = cfg->n_gaits,
                          .n_failed = n_failed};
    int pst = dsg_publish(&gen, cfg, &rec, bad, errs, msg);
    if (pst)
        rc = pst;
    close(lock);
    if (msg && n_missing)
        fprintf(msg, "merged %d of %d shards: re-run the missing ones, then merge again\n",
                n_shards - n_missing, n_shards);
    merge_state_free(&s);
    return rc;
}

int dsg_merge_library(const char *dir, const dsg_config *cfg, const dsg_merge_options *o)
{
    int n_shards;
    char *text = NULL, path[1400], err[2048];
    size_t len = 0;
    if (dsg_shard_find(dir, &n_shards, &text, &len, path, sizeof path, err, sizeof err)) {
        say(o->errs, "%s", err);
        return 2;
    }
    int rc;
    if (cfg) {
        if (len != cfg->text_len || memcmp(text, cfg->text, len) != 0) {
            say(o->errs, "%s is not the config of the shards (%s)", cfg->source, path);
            rc = 2;
        } else {
            rc = merge(dir, cfg, n_shards, o);
        }
    } else {
        dsg_config own;
        if (dsg_library_load_data(text, len, path, &own, err, sizeof err)) {
            say(o->errs, "%s", err);
            rc = 2;
        } else {
            rc = merge(dir, &own, n_shards, o);
            dsg_config_free(&own);
        }
    }
    free(text);
    return rc;
}
