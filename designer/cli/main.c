/* gaitdesign: natural gaits for a biped with compliant feet (SPEC 6 command line). */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "dsg_analyze.h"
#include "dsg_answer.h"
#include "dsg_cli.h"
#include "dsg_config.h"
#include "dsg_design.h"
#include "dsg_file_names.h"
#include "dsg_finish.h"
#include "dsg_freq.h"
#include "dsg_generation.h"
#include "dsg_io.h"
#include "dsg_library_load.h"
#include "dsg_merge.h"
#include "dsg_provenance.h"
#include "dsg_run.h"
#include "dsg_shard.h"
#include "dsg_summary.h"

/* Set by SIGINT/SIGTERM: the work in progress stops (Ipopt at its next iteration, a
 * simulation at its next step) and the run keeps the previous results. */
static volatile sig_atomic_t interrupted = 0;
/* Armed by the first signal: a factorisation cannot be interrupted, so what has not
 * stopped by then is ended (SIGALRM, on_hard_stop). */
static timer_t hard_stop;
static volatile sig_atomic_t have_hard_stop = 0;

static void on_signal(int sig)
{
    /* The first signal stops the run; a second one stops it at once. */
    if (interrupted) {
        signal(sig, SIG_DFL);
        raise(sig);
        return;
    }
    interrupted = 1;
    if (have_hard_stop) {
        struct itimerspec t = {.it_value = {.tv_sec = 0, .tv_nsec = 800000000L}};
        timer_settime(hard_stop, 0, &t, NULL);
    }
}

static void on_hard_stop(int sig)
{
    (void)sig;
    static const char msg[] = "gaitdesign: stopped; the previous results were left as they were\n";
    ssize_t w = write(STDERR_FILENO, msg, sizeof msg - 1);
    (void)w;
    _exit(130);
}

typedef struct {
    const char *command;
    const char *config;
    const char *out;
    int jobs;
    int quiet;
    int wait;            /* --wait: for the output directory's lock */
    int shard, n_shards; /* n_shards 0: the whole library */
    int merge;           /* run --merge, or the merge command */
    int help;            /* COMMAND --help: the help is printed, nothing run */
} cli_args;

/* The option argv[*i] of command cmd into a; -1 with a message that names the fix. */
static int parse_option(int argc, char **argv, int *i, unsigned cmd, cli_args *a)
{
    const char *name = argv[*i];
    const dsg_cli_option *o = dsg_cli_find(name);
    if (!o) {
        fprintf(stderr, "gaitdesign: %s has no option '%s' (gaitdesign help %s lists them)\n",
                a->command, name, a->command);
        return -1;
    }
    if (!(o->commands & cmd)) {
        fprintf(stderr, "gaitdesign: %s has no %s (gaitdesign help %s lists its options)\n",
                a->command, name, a->command);
        return -1;
    }
    if (o->arg && *i + 1 >= argc) {
        fprintf(stderr, "gaitdesign: %s needs a value: %s %s\n", name, name, o->arg);
        return -1;
    }
    const char *v = o->arg ? argv[++*i] : ""; /* "" for a flag: never read as a value */
    if (strcmp(name, "--out") == 0) {
        a->out = v;
    } else if (strcmp(name, "--jobs") == 0) {
        char *end;
        long j = strtol(v, &end, 10);
        if (*end || end == v || j < 1 || j > 256) {
            fprintf(stderr, "gaitdesign: --jobs takes a whole number from 1 to 256\n");
            return -1;
        }
        a->jobs = (int)j;
    } else if (strcmp(name, "--shard") == 0) {
        if (dsg_shard_parse(v, &a->shard, &a->n_shards)) {
            fprintf(stderr, "gaitdesign: --shard takes K/N with 0 <= K < N\n");
            return -1;
        }
    } else if (strcmp(name, "--merge") == 0) {
        a->merge = 1;
    } else if (strcmp(name, "--wait") == 0) {
        a->wait = 1;
    } else if (strcmp(name, "--quiet") == 0) {
        a->quiet = 1;
    } else {
        a->help = 1;
    }
    return 0;
}

static int parse_args(int argc, char **argv, cli_args *a)
{
    *a = (cli_args){.jobs = dsg_cli_default_jobs()};
    if (argc < 2) {
        fprintf(stderr, "gaitdesign: which command? (gaitdesign --help lists them)\n");
        return -1;
    }
    a->command = argv[1];
    unsigned cmd = dsg_cli_command(a->command);
    if (!cmd) {
        fprintf(stderr, "gaitdesign: unknown command '%s' (gaitdesign --help lists them)\n",
                a->command);
        return -1;
    }
    a->merge = cmd == DSG_CMD_MERGE;
    for (int i = 2; i < argc; i++) {
        if (argv[i][0] == '-' && argv[i][1]) {
            if (parse_option(argc, argv, &i, cmd, a))
                return -1;
        } else if (!a->config) {
            a->config = argv[i];
        } else {
            fprintf(stderr, "gaitdesign: more than one CONFIG ('%s')\n", argv[i]);
            return -1;
        }
    }
    if (a->help)
        return 0;
    if (a->merge && a->n_shards) {
        fprintf(stderr, "gaitdesign: --shard runs a part, --merge joins them: give one\n");
        return -1;
    }
    if (cmd == DSG_CMD_MERGE && !a->config) {
        fprintf(stderr, "gaitdesign: merge needs the output directory of the shards\n");
        return -1;
    }
    return 0;
}

/* --help, --version and help [COMMAND]: 0 or 2 when argv is one of them, else -1. */
static int answer_help(int argc, char **argv)
{
    if (argc == 2 && (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0)) {
        dsg_cli_help(stdout, NULL);
        return 0;
    }
    if (argc == 2 && strcmp(argv[1], "--version") == 0) {
        dsg_cli_version(stdout);
        return 0;
    }
    if (argc < 2 || strcmp(argv[1], "help") != 0)
        return -1;
    if (argc > 3 || (argc == 3 && !dsg_cli_command(argv[2]))) {
        fprintf(stderr, "gaitdesign: help takes one of run, analyze, merge\n");
        return 2;
    }
    dsg_cli_help(stdout, argc == 3 ? argv[2] : NULL);
    return 0;
}

/* The shard's gaits that did not finish, after an interrupt (all gaits: n_shards 0). */
static void name_unfinished(const dsg_config *cfg, const int *done, const int *shard_of, int k)
{
    int n_done = 0, n_mine = 0;
    for (int i = 0; i < cfg->n_gaits; i++) {
        n_mine += !shard_of || shard_of[i] == k;
        n_done += done[i];
    }
    if (n_done == n_mine) {
        fprintf(stderr,
                "gaitdesign: interrupted after all %d gaits had finished, before their "
                "results were published\n",
                n_mine);
        return;
    }
    fprintf(stderr, "gaitdesign: interrupted after %d of %d gaits; not finished:", n_done, n_mine);
    for (int i = 0; i < cfg->n_gaits; i++)
        if (!done[i] && (!shard_of || shard_of[i] == k))
            fprintf(stderr, " %s", cfg->gaits[i].name);
    fputc('\n', stderr);
}

/* The rows of a shard's gaits, in order, for its table on stdout. */
static void print_shard_summary(const dsg_config *cfg, const dsg_row *rows, const int *done)
{
    dsg_row *mine = malloc((size_t)(cfg->n_gaits ? cfg->n_gaits : 1) * sizeof *mine);
    if (!mine)
        return;
    int n = 0;
    for (int i = 0; i < cfg->n_gaits; i++)
        if (done[i])
            mine[n++] = rows[i];
    dsg_print_results(stdout, cfg, mine, n);
    free(mine);
}

/* DIR/config.yaml and DIR/run.yaml; a failure is reported and makes the exit status 2. */
static int record_run(const char *dir, const dsg_config *cfg, const dsg_run_record *rec)
{
    char err[1024];
    if (dsg_write_config_copy(dir, cfg, err, sizeof err) ||
        dsg_write_run_record(dir, cfg, rec, err, sizeof err)) {
        fprintf(stderr, "gaitdesign: %s\n", err);
        return -1;
    }
    return 0;
}

/* Publishes a whole run's generation (SPEC 9.7) when every file was written (unwritten: a
 * file of the library was not), else nothing: a failed write never replaces the previous
 * results, and the run failed (exit 1: SPEC 6 keeps 2 for bad input). Returns the exit
 * status. */
static int publish(dsg_generation *gen, const dsg_config *cfg, const dsg_row *rows, int n_rows,
                   const dsg_run_record *rec, int rc, int unwritten, int quiet)
{
    char err[1400];
    int bad = unwritten;
    for (int i = 0; i < n_rows; i++)
        if (rows[i].code == DSG_STATUS_IO) {
            fprintf(stderr, "gaitdesign: %s: %s\n", rows[i].gait, rows[i].status + 3);
            bad = 1;
        }
    if (!bad && record_run(gen->stage, cfg, rec))
        bad = 1;
    int pst = bad ? 0 : dsg_generation_publish(gen, err, sizeof err);
    if (pst) {
        fprintf(stderr, "gaitdesign: %s\n", err);
        bad = pst == -2 ? 2 : 1;
    }
    if (bad) {
        dsg_generation_abandon(gen);
        fprintf(stderr, "gaitdesign: nothing was published; %s holds the previous results\n",
                gen->dir);
        return bad == 2 ? 2 : 1;
    }
    if (!quiet)
        fprintf(stderr, "published %s (generation %ld)\n", gen->dir, gen->number);
    return rc;
}

/* Descriptors 0-2 that the caller closed are opened on /dev/null, so that no file of the
 * run (a lock, a temporary) gets one of them and receives the progress lines. */
static void open_std_fds(void)
{
    for (int fd = 0; fd <= 2; fd++)
        if (fcntl(fd, F_GETFD) < 0 && errno == EBADF) {
            int got = open("/dev/null", fd == 0 ? O_RDONLY : O_WRONLY);
            if (got >= 0 && got != fd)
                close(got); /* a lower one was closed too and is taken: not ours to move */
        }
}

/* The command's status, made 1 when what it wrote on stdout did not all arrive (a full
 * disk, a closed pipe): the results in DIR are published all the same (SIGPIPE is
 * ignored, so a reader that went away costs the table, not the run). */
static int check_stdout(int rc)
{
    int bad = fflush(stdout) != 0 || ferror(stdout);
    int e = errno;
    if (fclose(stdout) != 0 && !bad) {
        bad = 1;
        e = errno;
    }
    if (!bad)
        return rc;
    fprintf(stderr, "gaitdesign: cannot write to stdout: %s\n", strerror(e));
    return rc == 0 ? 1 : rc;
}

static int run_command(int argc, char **argv);

int main(int argc, char **argv)
{
    open_std_fds();
    /* A closed reader of stdout is a write error (checked at the end), never a signal
     * that kills a run, a merge or an analysis before it has published. A worker that
     * has ended is an EPIPE on its pipe, handled there. */
    signal(SIGPIPE, SIG_IGN);
    return check_stdout(run_command(argc, argv));
}

static int run_command(int argc, char **argv)
{
    int h = answer_help(argc, argv);
    if (h >= 0)
        return h;
    cli_args a;
    if (parse_args(argc, argv, &a))
        return 2;
    if (a.help) {
        dsg_cli_help(stdout, a.command);
        return 0;
    }
    if (strcmp(a.command, "merge") == 0)
        return dsg_merge_library(a.config, NULL, a.quiet ? NULL : stderr, a.wait, argc, argv);
    dsg_run_record rec = {.argc = argc,
                          .argv = argv,
                          .shard = a.shard,
                          .n_shards = a.n_shards,
                          .start = time(NULL),
                          .status = "running"};
    dsg_config cfg;
    char err[1024];
    int st = a.config
                 ? dsg_library_load_file_progress(a.config, a.quiet ? NULL : stderr, &cfg, err,
                                                  sizeof err)
                 : dsg_library_load_data(dsg_builtin_paper_yaml, dsg_builtin_paper_yaml_len,
                                         "<built-in configs/paper.yaml>", &cfg, err, sizeof err);
    if (st) {
        fprintf(stderr, "gaitdesign: %s\n", err);
        return 2;
    }
    /* From here on every exit goes through `cleanup`, which releases what the run holds. */
    int rc = 2;
    dsg_row *rows = NULL;
    int *done = NULL, *gait_failed = NULL, *shard_of = NULL;
    dsg_generation gen = {0};
    dsg_plotter plotter = {0};
    rec.n_gaits = cfg.n_gaits;
    char dir[1024];
    if (a.out)
        snprintf(dir, sizeof dir, "%s", a.out);
    else
        snprintf(dir, sizeof dir, "outputs/%s", cfg.library);
    /* The temporary path of every file (staging directory or shard part, pid, name) must
     * fit, or a name would be cut short: refused before any work. */
    size_t need = strlen(a.out ? a.out : dir) + 64 + dsg_file_names_longest(&cfg);
    if (need >= sizeof((dsg_afile *)0)->tmp) {
        fprintf(stderr,
                "gaitdesign: the output directory is too long for the files of this run "
                "(%zu characters with its longest file name; at most %zu): %.60s...\n",
                need, sizeof((dsg_afile *)0)->tmp - 1, dir);
        goto cleanup;
    }
    if (a.merge) {
        rc = dsg_merge_library(dir, &cfg, a.quiet ? NULL : stderr, a.wait, argc, argv);
        goto cleanup;
    }
    signal(SIGINT, on_signal);
    signal(SIGTERM, on_signal);
    /* One run per directory: a whole run or analysis locks DIR, a shard its part and DIR
     * shared (the parts of one library run side by side, never beside a merge). */
    char rec_dir[1100];
    snprintf(rec_dir, sizeof rec_dir, "%s", dir);
    if (a.n_shards)
        dsg_shard_dir(rec_dir, sizeof rec_dir, dir, a.shard, a.n_shards);
    int dir_lock = -1;
    int lock = a.n_shards
                   ? dsg_shard_lock(dir, a.shard, a.n_shards, a.wait, a.quiet ? NULL : stderr,
                                    &interrupted, &dir_lock, err, sizeof err)
                   : dsg_lock_dir(rec_dir, DSG_LOCK_FILE, a.wait, a.quiet ? NULL : stderr,
                                  &interrupted, err, sizeof err);
    if (lock < 0) {
        fprintf(stderr, "gaitdesign: %s\n", interrupted ? "interrupted while waiting" : err);
        rc = interrupted ? 130 : 2;
        goto cleanup;
    }
    /* A shard writes into its part, the merge publishes; a whole run builds a generation,
     * an analysis too, in DIR/analyze when DIR holds a run's results (never over them). */
    char gen_dir[1100];
    snprintf(gen_dir, sizeof gen_dir, "%s", dir);
    if (strcmp(a.command, "analyze") == 0 && dsg_holds_run_results(dir)) {
        snprintf(gen_dir, sizeof gen_dir, "%s/%s", dir, DSG_ANALYZE_DIR);
        if (!a.quiet)
            fprintf(stderr, "%s holds the results of a run: the analysis goes to %s\n", dir,
                    gen_dir);
    }
    if (a.n_shards ? dsg_shard_begin(dir, a.shard, a.n_shards, err, sizeof err)
                   : dsg_prepare_dir(gen_dir, err, sizeof err) ||
                         dsg_generation_begin(&gen, gen_dir, err, sizeof err)) {
        fprintf(stderr, "gaitdesign: %s\n", err);
        goto cleanup;
    }
    const char *out = a.n_shards ? rec_dir : gen.stage;
    struct sigevent ev = {.sigev_notify = SIGEV_SIGNAL, .sigev_signo = SIGALRM};
    signal(SIGALRM, on_hard_stop);
    have_hard_stop = timer_create(CLOCK_MONOTONIC, &ev, &hard_stop) == 0;
    cfg.stop = &interrupted;
    cfg.progress = a.quiet ? NULL : stderr;
    cfg.progress_ms = 5000.0;

    /* analyze streams its rows (dsg_analyze_library); a run keeps them. */
    int analyze = strcmp(a.command, "analyze") == 0;
    size_t n = (size_t)(cfg.n_gaits && !analyze ? cfg.n_gaits : 1);
    rows = calloc(n, sizeof *rows);
    done = calloc(n, sizeof *done);
    gait_failed = calloc(n, sizeof *gait_failed);
    shard_of = a.n_shards ? calloc(n, sizeof *shard_of) : NULL;
    dsg_run_options ro = dsg_run_options_default();
    if (!rows || !done || !gait_failed || (a.n_shards && !shard_of) ||
        (shard_of && dsg_shard_of_gaits(&cfg, &ro, a.n_shards, shard_of))) {
        fprintf(stderr, "gaitdesign: out of memory\n");
        dsg_generation_abandon(&gen);
        goto cleanup;
    }
    if (shard_of) {
        rec.n_gaits = 0;
        for (int i = 0; i < cfg.n_gaits; i++)
            rec.n_gaits += shard_of[i] == a.shard;
    }
    int failed = 0;
    int unwritten = 0; /* a file could not be written: nothing is published, exit 1 */
    for (int i = 0; !analyze && i < cfg.n_gaits; i++)
        if (dsg_analyze_gait(&cfg, i, &rows[i]))
            failed = 1;
    if (analyze) {
        rc = dsg_analyze_library(&cfg, out, stdout, err, sizeof err);
        if (rc < 0) {
            fprintf(stderr, "gaitdesign: %s\n", err);
            unwritten = 1;
            rc = 1;
        }
        rec.status = "finished";
    } else {
        /* A shared design couples its gaits: solved before they run (SPEC 9.1). */
        int ds = dsg_design_shared(&cfg, rows, out, err, sizeof err);
        if (ds < 0) {
            fprintf(stderr, "gaitdesign: %s\n", err);
            dsg_generation_abandon(&gen);
            rc = 1;
            goto cleanup;
        }
        failed |= ds;
        ro.jobs = a.jobs;
        ro.shard = a.shard;
        ro.n_shards = a.n_shards;
        ro.gait_failed = gait_failed;
        ro.progress = a.quiet ? NULL : stderr;
        ro.interrupted = &interrupted;
        /* A whole run draws each gait's images as soon as the gait has finished. */
        if (!a.n_shards && dsg_plot_begin(&plotter, out, &cfg) == 0) {
            ro.on_gait = dsg_plot_on_gait;
            ro.on_gait_ctx = &plotter;
        }
        /* A shard says at once that it started (the merge names a part that never ends); a
         * whole run records itself with its results. */
        int nf = a.n_shards && record_run(rec_dir, &cfg, &rec)
                     ? -2
                     : dsg_run_library(&cfg, out, &ro, rows, done, err, sizeof err);
        if (nf < 0) {
            if (nf == -1)
                fprintf(stderr, "gaitdesign: %s\n", err);
            dsg_plot_abort(&plotter);
            dsg_generation_abandon(&gen);
            rc = 1;
            goto cleanup;
        }
        failed |= nf > 0;
        for (int i = 0; i < cfg.n_gaits; i++)
            rec.n_failed += gait_failed[i];
        if (interrupted) {
            name_unfinished(&cfg, done, shard_of, a.shard);
            rec.status = "interrupted";
            rc = 130;
        } else if (a.n_shards) {
            print_shard_summary(&cfg, rows, done);
            if (dsg_shard_save(dir, a.shard, a.n_shards, &cfg, rows, done, gait_failed, err,
                               sizeof err)) {
                fprintf(stderr, "gaitdesign: %s\n", err);
                unwritten = 1;
                rc = 1;
            } else {
                if (!a.quiet)
                    fprintf(stderr, "wrote the rows of shard %d/%d to %s\n", a.shard, a.n_shards,
                            rec_dir);
                rc = failed;
            }
            rec.status = unwritten ? "incomplete" : "finished";
        } else {
            dsg_print_results(stdout, &cfg, rows, cfg.n_gaits);
            int fs = dsg_finish_library(out, &cfg, rows, done, &plotter, a.jobs,
                                        a.quiet ? NULL : stderr, err, sizeof err);
            if (fs) {
                fprintf(stderr, "gaitdesign: %s\n", err);
                unwritten = 1;
            }
            rc = failed;
            rec.status = unwritten ? "incomplete" : "finished";
        }
    }
    rec.end = time(NULL);
    if (a.n_shards) {
        if (record_run(rec_dir, &cfg, &rec) && rc != 130)
            rc = 1;
    } else if (rc == 130 || interrupted) {
        dsg_plot_abort(&plotter);
        dsg_generation_abandon(&gen);
        fprintf(stderr, "gaitdesign: nothing was published; %s holds the previous results\n", dir);
        rc = 130;
    } else {
        rc = publish(&gen, &cfg, rows, analyze ? 0 : cfg.n_gaits, &rec, rc, unwritten, a.quiet);
    }
cleanup:
    dsg_plot_abort(&plotter);
    free(rows);
    free(done);
    free(gait_failed);
    free(shard_of);
    dsg_config_free(&cfg);
    return rc;
}
