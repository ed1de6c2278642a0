/* Runs of the public API: a library's gaits through the pipeline, into memory or into an
 * output directory published whole (the command line's run, analyze and shard). */
#define _GNU_SOURCE /* fopencookie */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "dsg_analyze.h"
#include "dsg_answer.h"
#include "dsg_design.h"
#include "dsg_file_names.h"
#include "dsg_finish.h"
#include "dsg_freq.h"
#include "dsg_generation.h"
#include "dsg_io.h"
#include "dsg_merge.h"
#include "dsg_publish.h"
#include "dsg_run.h"
#include "dsg_shard.h"
#include "gd_api_impl.h"

/* One run's state, from the options to the results. */
typedef struct {
    const gd_run_options *o;
    dsg_config cfg;     /* the caller's, with this run's stop flag and progress */
    dsg_gait *gaits;    /* this run's copy when a shared design writes into its gaits */
    int analyze;        /* 1: the natural frequencies alone */
    int jobs;           /* worker processes (o->jobs, or one per CPU) */
    int files;          /* 1: into an output directory */
    int keep;           /* 1: the caller wants the results */
    char dir[1024];     /* the output directory */
    char rec_dir[1100]; /* where run.yaml goes: dir, or the shard's part */
    char gen_dir[1100]; /* where the generation is published: dir, or dir/analyze */
    const char *out;    /* where the gaits' files go while the run lasts, NULL: memory */
    dsg_generation gen;
    int have_gen;
    dsg_plotter plotter;
    dsg_row *rows;
    int *done, *gait_failed, *shard_of;
    dsg_sink *sinks;
    dsg_sink library;
    dsg_run_record rec;
    int lock, dir_lock;
    int n_reported; /* gaits finished so far */
    int failed;     /* a gait failed */
    int unwritten;  /* a file of the results could not be written: nothing is published */
    char *err;
    size_t errlen;
    volatile sig_atomic_t no_stop;
} run_state;

static int stopped(const run_state *s)
{
    return s->o->stop && *s->o->stop;
}

/* An error: on o->errors as the command line prints it, the first one into err. Returns
 * code. */
static int run_error(run_state *s, int code, const char *fmt, ...)
{
    char msg[2048];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (s->o->errors)
        fprintf(s->o->errors, "gaitdesign: %s\n", msg);
    if (s->err && s->errlen && !s->err[0])
        snprintf(s->err, s->errlen, "%s", msg);
    return code;
}

static int default_jobs(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n < 1 ? 1 : n > 256 ? 256 : (int)n;
}

void gd_run_options_init(gd_run_options *o)
{
    *o = (gd_run_options){.jobs = default_jobs()};
}

/* The config as this run sees it: the caller's stop flag and progress; the gaits copied
 * when the shared design writes its values into them (the caller's config stays as it is). */
static int view_config(run_state *s, const dsg_config *cfg)
{
    s->cfg = *cfg;
    s->cfg.stop = s->o->stop ? s->o->stop : &s->no_stop;
    s->cfg.progress = s->o->messages;
    s->cfg.progress_ms = 5000.0;
    if (cfg->shared_design.n_gaits == 0 || s->analyze)
        return 0;
    s->gaits = malloc((size_t)(cfg->n_gaits ? cfg->n_gaits : 1) * sizeof *s->gaits);
    if (!s->gaits)
        return -1;
    memcpy(s->gaits, cfg->gaits, (size_t)cfg->n_gaits * sizeof *s->gaits);
    s->cfg.gaits = s->gaits;
    return 0;
}

static int alloc_rows(run_state *s)
{
    const dsg_config *cfg = &s->cfg;
    int streamed = s->analyze && !s->keep;
    size_t n = (size_t)(cfg->n_gaits && !streamed ? cfg->n_gaits : 1);
    s->rows = calloc(n, sizeof *s->rows);
    s->done = calloc(n, sizeof *s->done);
    s->gait_failed = calloc(n, sizeof *s->gait_failed);
    s->shard_of = s->o->n_shards ? calloc(n, sizeof *s->shard_of) : NULL;
    s->sinks = s->files || s->analyze ? NULL : calloc(n, sizeof *s->sinks);
    dsg_run_options ro = dsg_run_options_default();
    if (!s->rows || !s->done || !s->gait_failed || (s->o->n_shards && !s->shard_of) ||
        (!s->files && !s->analyze && !s->sinks) ||
        (s->shard_of && dsg_shard_of_gaits(cfg, &ro, s->o->n_shards, s->shard_of)))
        return run_error(s, GD_ENOMEM, "out of memory");
    s->rec.n_gaits = cfg->n_gaits;
    if (s->shard_of) {
        s->rec.n_gaits = 0;
        for (int i = 0; i < cfg->n_gaits; i++)
            s->rec.n_gaits += s->shard_of[i] == s->o->shard;
    }
    return GD_OK;
}

/* The output directory: its name checked, locked (a shard locks its part and DIR shared),
 * and where the run writes made ready (a generation's staging, or the shard's part). */
static int begin_dir(run_state *s)
{
    const gd_run_options *o = s->o;
    snprintf(s->dir, sizeof s->dir, "%s", o->out);
    /* The temporary path of every file (staging directory or shard part, pid, name) must
     * fit, or a name would be cut short: refused before any work. */
    size_t need = strlen(s->dir) + 64 + dsg_file_names_longest(&s->cfg);
    if (need >= sizeof((dsg_afile *)0)->tmp)
        return run_error(s, GD_EINPUT,
                         "the output directory is too long for the files of this run (%zu "
                         "characters with its longest file name; at most %zu): %.60s...",
                         need, sizeof((dsg_afile *)0)->tmp - 1, s->dir);
    snprintf(s->rec_dir, sizeof s->rec_dir, "%s", s->dir);
    if (o->n_shards)
        dsg_shard_dir(s->rec_dir, sizeof s->rec_dir, s->dir, o->shard, o->n_shards);
    char err[1400];
    s->lock = o->n_shards ? dsg_shard_lock(s->dir, o->shard, o->n_shards, o->wait, o->messages,
                                           s->cfg.stop, &s->dir_lock, err, sizeof err)
                          : dsg_lock_dir(s->rec_dir, DSG_LOCK_FILE, o->wait, o->messages,
                                         s->cfg.stop, err, sizeof err);
    if (s->lock < 0) /* -2: held by another run (or not the tool's file), -1: the system's */
        return stopped(s)      ? run_error(s, GD_ESTOPPED, "interrupted while waiting")
               : s->lock == -2 ? run_error(s, GD_EBUSY, "%s", err)
                               : run_error(s, GD_EINPUT, "%s", err);
    /* An analysis goes to DIR/analyze when DIR holds a run's results (never over them). */
    snprintf(s->gen_dir, sizeof s->gen_dir, "%s", s->dir);
    if (s->analyze && dsg_holds_run_results(s->dir)) {
        snprintf(s->gen_dir, sizeof s->gen_dir, "%s/%s", s->dir, DSG_ANALYZE_DIR);
        if (o->messages)
            fprintf(o->messages, "%s holds the results of a run: the analysis goes to %s\n", s->dir,
                    s->gen_dir);
    }
    if (o->n_shards ? dsg_shard_begin(s->dir, o->shard, o->n_shards, err, sizeof err)
                    : dsg_prepare_dir(s->gen_dir, err, sizeof err) ||
                          dsg_generation_begin(&s->gen, s->gen_dir, err, sizeof err))
        return run_error(s, GD_EINPUT, "%s", err);
    s->have_gen = !o->n_shards;
    s->out = o->n_shards ? s->rec_dir : s->gen.stage;
    return GD_OK;
}

static int run_analysis(run_state *s)
{
    char err[1400];
    int st = dsg_analyze_library(&s->cfg, s->out, s->o->table, s->keep ? s->rows : NULL, err,
                                 sizeof err);
    s->rec.status = "finished";
    if (st < 0) {
        /* Reported here; the publish step then says that nothing was published. */
        run_error(s, GD_EIO, "%s", err);
        s->unwritten = 1;
        st = 1;
    }
    s->failed = st;
    for (int i = 0; s->keep && i < s->cfg.n_gaits; i++)
        s->done[i] = 1;
    return GD_OK;
}

/* After each finished gait: its images (a whole run into a directory), then the caller's
 * progress callback. */
static void on_gait(void *ctx, int gait, const dsg_row *row)
{
    run_state *s = ctx;
    dsg_plot_on_gait(&s->plotter, gait, row); /* draws nothing unless the drawing began */
    s->n_reported++;
    if (s->o->progress) {
        char text[sizeof row->track_status + 8];
        s->o->progress(s->o->progress_ctx, gait, s->n_reported, s->rec.n_gaits,
                       dsg_row_outcome(row, text, sizeof text), row->wall_ms);
    }
}

/* The options of the worker pool for this run. */
static dsg_run_options pool_options(run_state *s)
{
    dsg_run_options ro = dsg_run_options_default();
    ro.jobs = s->jobs;
    ro.shard = s->o->shard;
    ro.n_shards = s->o->n_shards;
    ro.gait_failed = s->gait_failed;
    ro.progress = s->o->messages;
    ro.interrupted = s->o->stop ? s->o->stop : &s->no_stop;
    ro.sinks = s->sinks;
    /* A whole run draws each gait's images as soon as the gait has finished (the plotter
     * stays off without gnuplot or memory). */
    if (s->files && !s->o->n_shards)
        (void)dsg_plot_begin(&s->plotter, s->out, &s->cfg);
    ro.on_gait = on_gait;
    ro.on_gait_ctx = s;
    return ro;
}

static int run_gaits(run_state *s)
{
    char err[1400];
    for (int i = 0; i < s->cfg.n_gaits; i++)
        s->failed |= dsg_analyze_gait(&s->cfg, i, &s->rows[i]) != 0;
    /* A shared design couples its gaits: solved before they run (SPEC 9.1). */
    int ds =
        dsg_design_shared(&s->cfg, s->rows, s->out, s->out ? NULL : &s->library, err, sizeof err);
    if (ds < 0)
        return run_error(s, GD_EIO, "%s", err);
    s->failed |= ds;
    dsg_run_options ro = pool_options(s);
    int nf = -2;
    /* A shard says at once that it started (the merge names a part that never ends). */
    if (!s->o->n_shards || dsg_write_config_copy(s->rec_dir, &s->cfg, err, sizeof err) == 0)
        if (!s->o->n_shards ||
            dsg_write_run_record(s->rec_dir, &s->cfg, &s->rec, err, sizeof err) == 0)
            nf = dsg_run_library(&s->cfg, s->out, &ro, s->rows, s->done, err, sizeof err);
    if (nf < 0)
        return run_error(s, GD_EIO, "%s", err);
    s->failed |= nf > 0;
    for (int i = 0; i < s->cfg.n_gaits; i++)
        s->rec.n_failed += s->gait_failed[i];
    return GD_OK;
}

/* The shard's gaits that did not finish, after a stop (all gaits: not a shard). */
static void name_unfinished(const run_state *s)
{
    FILE *f = s->o->errors;
    const dsg_config *cfg = &s->cfg;
    int n_done = 0, n_mine = 0;
    for (int i = 0; i < cfg->n_gaits; i++) {
        n_mine += !s->shard_of || s->shard_of[i] == s->o->shard;
        n_done += s->done[i];
    }
    if (!f)
        return;
    if (n_done == n_mine) {
        fprintf(f,
                "gaitdesign: interrupted after all %d gaits had finished, before their "
                "results were published\n",
                n_mine);
        return;
    }
    fprintf(f, "gaitdesign: interrupted after %d of %d gaits; not finished:", n_done, n_mine);
    for (int i = 0; i < cfg->n_gaits; i++)
        if (!s->done[i] && (!s->shard_of || s->shard_of[i] == s->o->shard))
            fprintf(f, " %s", cfg->gaits[i].name);
    fputc('\n', f);
}

/* The rows of a shard's gaits, in order, for its table. */
static void print_shard_table(const run_state *s)
{
    const dsg_config *cfg = &s->cfg;
    dsg_row *mine = malloc((size_t)(cfg->n_gaits ? cfg->n_gaits : 1) * sizeof *mine);
    if (!mine)
        return;
    int n = 0;
    for (int i = 0; i < cfg->n_gaits; i++)
        if (s->done[i])
            mine[n++] = s->rows[i];
    dsg_print_results(s->o->table, cfg, mine, n);
    free(mine);
}

static int finish_shard(run_state *s)
{
    char err[1400];
    const gd_run_options *o = s->o;
    if (o->table)
        print_shard_table(s);
    int code = s->failed ? GD_FAILED : GD_OK;
    if (dsg_shard_save(s->dir, o->shard, o->n_shards, &s->cfg, s->rows, s->done, s->gait_failed,
                       err, sizeof err)) {
        s->unwritten = 1;
        code = run_error(s, GD_EIO, "%s", err);
    } else if (o->messages) {
        fprintf(o->messages, "wrote the rows of shard %d/%d to %s\n", o->shard, o->n_shards,
                s->rec_dir);
    }
    s->rec.status = s->unwritten ? "incomplete" : "finished";
    s->rec.end = time(NULL);
    if (dsg_write_config_copy(s->rec_dir, &s->cfg, err, sizeof err) ||
        dsg_write_run_record(s->rec_dir, &s->cfg, &s->rec, err, sizeof err))
        code = run_error(s, GD_EIO, "%s", err);
    return code;
}

/* After a stop: nothing is published, the previous results stay. */
static int abandon(run_state *s)
{
    if (s->o->n_shards) {
        char err[1400];
        s->rec.status = "interrupted";
        s->rec.end = time(NULL);
        dsg_write_run_record(s->rec_dir, &s->cfg, &s->rec, err, sizeof err);
        return GD_ESTOPPED;
    }
    dsg_plot_abort(&s->plotter);
    if (s->have_gen)
        dsg_generation_abandon(&s->gen);
    s->have_gen = 0;
    if (s->o->errors)
        fprintf(s->o->errors, "gaitdesign: nothing was published; %s holds the previous results\n",
                s->dir);
    return GD_ESTOPPED;
}

/* A whole run's or an analysis' end: the library's files, then the one publish step. */
static int finish_whole(run_state *s, int code)
{
    char err[1400];
    if (!s->analyze) {
        if (s->o->table)
            dsg_print_results(s->o->table, &s->cfg, s->rows, s->cfg.n_gaits);
        if (dsg_finish_library(s->out, &s->cfg, s->rows, s->done, &s->plotter, s->jobs,
                               s->o->messages, s->o->errors, err, sizeof err)) {
            run_error(s, GD_EIO, "%s", err);
            s->unwritten = 1;
        }
        s->rec.status = s->unwritten ? "incomplete" : "finished";
        for (int i = 0; i < s->cfg.n_gaits; i++)
            if (s->rows[i].code == DSG_STATUS_IO) {
                run_error(s, GD_EIO, "%s: %s", s->rows[i].gait, s->rows[i].status + 3);
                s->unwritten = 1;
            }
    }
    /* A stop while the library's files were written: nothing is published either. */
    if (stopped(s))
        return abandon(s);
    s->rec.end = time(NULL);
    int pst = dsg_publish(&s->gen, &s->cfg, &s->rec, s->unwritten, s->o->errors, s->o->messages);
    s->have_gen = 0;
    if (pst)
        return pst == 2 ? GD_EINPUT : GD_EIO;
    return code;
}

/* The files part of a run: the directory, the gaits, the end. */
static int run_into_dir(run_state *s)
{
    int code = begin_dir(s);
    if (code == GD_OK)
        code = alloc_rows(s);
    if (code == GD_OK)
        code = s->analyze ? run_analysis(s) : run_gaits(s);
    if (code != GD_OK && code != GD_ESTOPPED)
        return code;
    if (stopped(s)) {
        if (!s->analyze)
            name_unfinished(s);
        return abandon(s);
    }
    code = s->failed ? GD_FAILED : GD_OK;
    return s->o->n_shards ? finish_shard(s) : finish_whole(s, code);
}

static int run_in_memory(run_state *s)
{
    int code = alloc_rows(s);
    if (code == GD_OK)
        code = s->analyze ? run_analysis(s) : run_gaits(s);
    if (code != GD_OK)
        return code;
    if (stopped(s))
        return run_error(s, GD_ESTOPPED, "stopped: nothing returned");
    return s->failed ? GD_FAILED : GD_OK;
}

/* The results of a finished run: its rows, and each gait's tables (read back from the
 * published directory when the run wrote one). */
static int take_results(run_state *s, gd_results **res)
{
    int n = s->cfg.n_gaits;
    if (s->files && !s->analyze && !s->o->n_shards) {
        s->sinks = calloc((size_t)(n ? n : 1), sizeof *s->sinks);
        if (!s->sinks)
            return run_error(s, GD_ENOMEM, "out of memory");
        char err[1400];
        for (int i = 0; i < n; i++)
            if (s->done[i] &&
                gd_results_read_files(s->dir, &s->rows[i], &s->sinks[i], err, sizeof err))
                return run_error(s, GD_EIO, "%s", err);
    }
    int code = gd_results_make(n, s->analyze, s->rows, s->done, s->sinks, res, s->err, s->errlen);
    s->rows = NULL;
    s->done = NULL;
    s->sinks = NULL;
    return code;
}

static void run_free(run_state *s)
{
    dsg_plot_abort(&s->plotter);
    if (s->have_gen)
        dsg_generation_abandon(&s->gen);
    if (s->lock >= 0)
        close(s->lock);
    if (s->dir_lock >= 0)
        close(s->dir_lock);
    for (int i = 0; s->sinks && i < s->cfg.n_gaits; i++)
        dsg_sink_free(&s->sinks[i]);
    dsg_sink_free(&s->library);
    free(s->sinks);
    free(s->rows);
    free(s->done);
    free(s->gait_failed);
    free(s->shard_of);
    free(s->gaits);
}

static int run(const gd_config *cfg, const gd_run_options *o, int analyze, gd_results **res,
               char *err, size_t errlen)
{
    if (res)
        *res = NULL;
    if (err && errlen)
        err[0] = '\0';
    gd_run_options dflt;
    if (!o) {
        gd_run_options_init(&dflt);
        o = &dflt;
    }
    if (!cfg)
        return gd_fail(GD_EMISUSE, err, errlen, "gd_run: no config");
    if (o->n_shards && (!o->out || o->shard < 0 || o->shard >= o->n_shards || analyze))
        return gd_fail(GD_EMISUSE, err, errlen,
                       "a shard is part K of N (0 <= K < N) of a run "
                       "into an output directory");
    run_state *s = calloc(1, sizeof *s);
    if (!s)
        return gd_fail(GD_ENOMEM, err, errlen, "out of memory");
    *s = (run_state){.o = o,
                     .analyze = analyze,
                     .files = o->out != NULL,
                     .keep = res != NULL,
                     .lock = -1,
                     .dir_lock = -1,
                     .err = err,
                     .errlen = errlen};
    s->jobs = o->jobs > 0 ? o->jobs : default_jobs();
    s->rec = (dsg_run_record){.argc = o->argc,
                              .argv = o->argv,
                              .shard = o->shard,
                              .n_shards = o->n_shards,
                              .start = time(NULL),
                              .status = "running"};
    int code = view_config(s, &cfg->cfg) ? run_error(s, GD_ENOMEM, "out of memory")
               : s->files                ? run_into_dir(s)
                                         : run_in_memory(s);
    if ((code == GD_OK || code == GD_FAILED) && res && !o->n_shards) {
        int st = take_results(s, res);
        if (st != GD_OK)
            code = st;
    }
    run_free(s);
    free(s);
    return code;
}

int gd_run(const gd_config *cfg, const gd_run_options *o, gd_results **res, char *err,
           size_t errlen)
{
    return run(cfg, o, 0, res, err, errlen);
}

int gd_analyze(const gd_config *cfg, const gd_run_options *o, gd_results **res, char *err,
               size_t errlen)
{
    return run(cfg, o, 1, res, err, errlen);
}

/* A merge's errors go to the caller's stream as they come and are kept, the first line
 * for the message. */
typedef struct {
    FILE *to;  /* the caller's, or NULL */
    FILE *mem; /* the copy */
} tee;

static ssize_t tee_write(void *cookie, const char *buf, size_t n)
{
    tee *t = cookie;
    if (t->to)
        fwrite(buf, 1, n, t->to);
    fwrite(buf, 1, n, t->mem);
    return (ssize_t)n;
}

/* The first line of text, without the command's name. */
static void first_error(const char *text, char *err, size_t errlen)
{
    if (!err || !errlen || !text)
        return;
    const char *p = strncmp(text, "gaitdesign: ", 12) == 0 ? text + 12 : text;
    snprintf(err, errlen, "%.*s", (int)strcspn(p, "\n"), p);
}

int gd_merge(const char *dir, const gd_config *cfg, const gd_run_options *o, char *err,
             size_t errlen)
{
    if (err && errlen)
        err[0] = '\0';
    if (!dir)
        return gd_fail(GD_EMISUSE, err, errlen, "gd_merge: no directory");
    gd_run_options dflt;
    if (!o) {
        gd_run_options_init(&dflt);
        o = &dflt;
    }
    char *text = NULL;
    size_t len = 0;
    tee t = {.to = o->errors, .mem = open_memstream(&text, &len)};
    FILE *errs = t.mem ? fopencookie(&t, "w", (cookie_io_functions_t){.write = tee_write}) : NULL;
    if (!errs) {
        if (t.mem)
            fclose(t.mem);
        free(text);
        return gd_fail(GD_ENOMEM, err, errlen, "out of memory");
    }
    setvbuf(errs, NULL, _IOLBF, 0);
    dsg_merge_options mo = {.msg = o->messages,
                            .errs = errs,
                            .table = o->table,
                            .wait = o->wait,
                            .argc = o->argc,
                            .argv = o->argv};
    int rc = dsg_merge_library(dir, cfg ? &cfg->cfg : NULL, &mo);
    fclose(errs);
    fclose(t.mem);
    first_error(text, err, errlen);
    free(text);
    return rc == 0 ? GD_OK : rc == 2 ? GD_EINPUT : GD_FAILED;
}

const char *gd_code_text(int code)
{
    static const char *const text[] = {
        "ok",      "a gait failed", "bad input", "system error", "output directory in use",
        "stopped", "out of memory", "misuse"};
    return code >= 0 && code < (int)(sizeof text / sizeof text[0]) ? text[code] : "unknown";
}

const char *gd_version(void)
{
    return dsg_tool_version;
}

const char *gd_commit(void)
{
    return dsg_tool_commit;
}

int gd_shard_parse(const char *text, int *shard, int *n_shards)
{
    return text && shard && n_shards ? dsg_shard_parse(text, shard, n_shards) : -1;
}
