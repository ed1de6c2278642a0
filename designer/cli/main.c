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

#include "dsg_cli.h"
#include "gaitdesign.h"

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
        if (gd_shard_parse(v, &a->shard, &a->n_shards)) {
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

/* The exit status of SPEC 6 for what the library returned. */
static int exit_status(int code)
{
    switch (code) {
    case GD_OK:
        return 0;
    case GD_FAILED:
    case GD_EIO:
        return 1;
    case GD_ESTOPPED:
        return 130;
    default: /* bad input, a directory in use, misuse, out of memory */
        return 2;
    }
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

/* The library's options for the command line's arguments. */
static gd_run_options run_options(const cli_args *a, int argc, char **argv)
{
    gd_run_options o;
    gd_run_options_init(&o);
    o.jobs = a->jobs;
    o.wait = a->wait;
    o.shard = a->shard;
    o.n_shards = a->n_shards;
    o.messages = a->quiet ? NULL : stderr;
    o.errors = stderr;
    o.table = stdout;
    o.stop = &interrupted;
    o.argc = argc;
    o.argv = argv;
    return o;
}

/* A first signal stops the run; what has not stopped 0.8 s later is ended (on_hard_stop). */
static void catch_signals(void)
{
    signal(SIGINT, on_signal);
    signal(SIGTERM, on_signal);
    struct sigevent ev = {.sigev_notify = SIGEV_SIGNAL, .sigev_signo = SIGALRM};
    signal(SIGALRM, on_hard_stop);
    have_hard_stop = timer_create(CLOCK_MONOTONIC, &ev, &hard_stop) == 0;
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
    gd_run_options o = run_options(&a, argc, argv);
    char err[2048];
    if (strcmp(a.command, "merge") == 0)
        return exit_status(gd_merge(a.config, NULL, &o, err, sizeof err));
    gd_config *cfg;
    int st = a.config ? gd_config_from_file_progress(a.config, o.messages, &cfg, err, sizeof err)
                      : gd_config_builtin(&cfg, err, sizeof err);
    if (st) {
        fprintf(stderr, "gaitdesign: %s\n", err);
        return exit_status(st);
    }
    char dir[1024];
    snprintf(dir, sizeof dir, a.out ? "%s" : "outputs/%s", a.out ? a.out : gd_config_library(cfg));
    o.out = dir;
    if (a.merge) {
        st = gd_merge(dir, cfg, &o, err, sizeof err);
    } else {
        catch_signals();
        st = strcmp(a.command, "analyze") == 0 ? gd_analyze(cfg, &o, NULL, err, sizeof err)
                                               : gd_run(cfg, &o, NULL, err, sizeof err);
    }
    gd_config_free(cfg);
    return exit_status(st);
}
