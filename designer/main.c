/* gaitdesign: natural gaits for a biped with compliant feet (SPEC 6 command line). */
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dsg_config.h"
#include "dsg_finish.h"
#include "dsg_freq.h"
#include "dsg_io.h"
#include "dsg_run.h"
#include "dsg_summary.h"

/* Set by SIGINT/SIGTERM: the run stops between gaits and keeps the previous results. */
static volatile sig_atomic_t interrupted = 0;

static void on_signal(int sig)
{
    /* The first signal stops the run between gaits; a second one stops it at once. */
    if (interrupted) {
        signal(sig, SIG_DFL);
        raise(sig);
        return;
    }
    interrupted = 1;
}

static void usage(FILE *f)
{
    fputs("usage: gaitdesign run [CONFIG] [--out DIR] [--jobs N] [--quiet]\n"
          "       gaitdesign analyze [CONFIG] [--out DIR] [--quiet]\n"
          "CONFIG defaults to the built-in copy of configs/paper.yaml; DIR to\n"
          "outputs/<library>.\n",
          f);
}

typedef struct {
    const char *command;
    const char *config;
    const char *out;
    int jobs;
    int quiet;
} cli_args;

static int parse_args(int argc, char **argv, cli_args *a)
{
    *a = (cli_args){.jobs = 1};
    if (argc < 2)
        return -1;
    a->command = argv[1];
    if (strcmp(a->command, "run") != 0 && strcmp(a->command, "analyze") != 0) {
        fprintf(stderr, "gaitdesign: unknown command '%s'\n", a->command);
        return -1;
    }
    for (int i = 2; i < argc; i++) {
        if (strcmp(argv[i], "--out") == 0 && i + 1 < argc) {
            a->out = argv[++i];
        } else if (strcmp(argv[i], "--jobs") == 0 && i + 1 < argc &&
                   strcmp(a->command, "run") == 0) {
            char *end;
            long j = strtol(argv[++i], &end, 10);
            if (*end || j < 1 || j > 256) {
                fprintf(stderr, "gaitdesign: --jobs takes a whole number from 1 to 256\n");
                return -1;
            }
            a->jobs = (int)j;
        } else if (strcmp(argv[i], "--quiet") == 0) {
            a->quiet = 1;
        } else if (argv[i][0] == '-') {
            fprintf(stderr, "gaitdesign: unknown or incomplete option '%s'\n", argv[i]);
            return -1;
        } else if (!a->config) {
            a->config = argv[i];
        } else {
            fprintf(stderr, "gaitdesign: more than one CONFIG ('%s')\n", argv[i]);
            return -1;
        }
    }
    return 0;
}

int main(int argc, char **argv)
{
    if (argc == 2 && (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0)) {
        usage(stdout);
        return 0;
    }
    cli_args a;
    if (parse_args(argc, argv, &a)) {
        usage(stderr);
        return 2;
    }
    dsg_config cfg;
    char err[1024];
    int st = a.config
                 ? dsg_config_load_file(a.config, &cfg, err, sizeof err)
                 : dsg_config_load_data(dsg_builtin_paper_yaml, dsg_builtin_paper_yaml_len,
                                        "<built-in configs/paper.yaml>", &cfg, err, sizeof err);
    if (st) {
        fprintf(stderr, "gaitdesign: %s\n", err);
        return 2;
    }
    char dir[1024];
    if (a.out)
        snprintf(dir, sizeof dir, "%s", a.out);
    else
        snprintf(dir, sizeof dir, "outputs/%s", cfg.library);
    if (dsg_prepare_dir(dir, err, sizeof err)) {
        fprintf(stderr, "gaitdesign: %s\n", err);
        dsg_config_free(&cfg);
        return 2;
    }
    signal(SIGINT, on_signal);
    signal(SIGTERM, on_signal);

    dsg_row *rows = calloc((size_t)cfg.n_gaits, sizeof *rows);
    if (!rows) {
        fprintf(stderr, "gaitdesign: out of memory\n");
        dsg_config_free(&cfg);
        return 2;
    }
    int failed = 0;
    for (int i = 0; i < cfg.n_gaits; i++)
        if (dsg_analyze_gait(&cfg, i, &rows[i]))
            failed = 1;
    int rc = 0;
    if (strcmp(a.command, "analyze") == 0) {
        dsg_print_analysis(stdout, &cfg, rows);
        if (dsg_write_analysis(dir, rows, cfg.n_gaits, err, sizeof err)) {
            fprintf(stderr, "gaitdesign: %s\n", err);
            rc = 2;
        } else if (!a.quiet) {
            fprintf(stderr, "wrote %s/analysis.csv\n", dir);
        }
        rc = rc ? rc : failed;
    } else {
        int *done = calloc((size_t)(cfg.n_gaits ? cfg.n_gaits : 1), sizeof *done);
        dsg_run_options ro = dsg_run_options_default();
        ro.jobs = a.jobs;
        ro.progress = a.quiet ? NULL : stderr;
        ro.interrupted = &interrupted;
        int nf = done ? dsg_run_library(&cfg, dir, &ro, rows, done, err, sizeof err) : -1;
        if (nf < 0) {
            fprintf(stderr, "gaitdesign: %s\n", done ? err : "out of memory");
            free(done);
            free(rows);
            dsg_config_free(&cfg);
            return 2;
        }
        failed |= nf > 0;
        if (interrupted) {
            dsg_remove_temporaries(dir);
            int n_done = 0;
            for (int i = 0; i < cfg.n_gaits; i++)
                n_done += done[i];
            fprintf(stderr, "gaitdesign: interrupted after %d of %d gaits; not finished:", n_done,
                    cfg.n_gaits);
            for (int i = 0; i < cfg.n_gaits; i++)
                if (!done[i])
                    fprintf(stderr, " %s", cfg.gaits[i].name);
            fprintf(stderr, "\ngaitdesign: summary.csv and analysis.csv were left as they "
                            "were\n");
            rc = 130;
        } else {
            dsg_print_summary(stdout, rows, cfg.n_gaits);
            if (dsg_finish_library(dir, &cfg, rows, done, a.quiet ? NULL : stderr, err,
                                   sizeof err)) {
                fprintf(stderr, "gaitdesign: %s\n", err);
                rc = 2;
            } else {
                rc = failed;
            }
        }
        free(done);
    }
    free(rows);
    dsg_config_free(&cfg);
    return rc;
}
