/* `gd_bench run [--before GAITDESIGN]` (or GD_BENCH_BEFORE): the six figures of issue 27 for
 * the before binary and for this build's gaitdesign, their runs interleaved (median of 3),
 * each a fresh `gaitdesign run` process whose CPU time is getrusage(RUSAGE_CHILDREN) around
 * it (the run, its workers and its gnuplot processes):
 * - the default run of the built-in library (default --jobs): wall and CPU;
 * - a resonance point: walk_F100 alone, the CPU of the run with its curve (points + 3
 *   solves) less the run without, per solve (no gnuplot on the PATH, no animations or
 *   Floquet multipliers in either);
 * - the optimiser's first solve of walk_F100 (N = 100): solve_ms of the run without;
 * - one GIF of the optimal gait: walk_F100 alone with gnuplot, the CPU of the run with its
 *   animations less the run without, times the optimal gait's share of the frames (its
 *   frame file's rows against both frame files');
 * - the Floquet stage of the built-in library: the CPU with its multipliers less without
 *   (no gnuplot, resonance curves or animations in either). */
#include "bench_run.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "dsg_config.h"

enum { REPS = 3, BINS = 2, FIGS = 6 };

typedef struct {
    double wall, cpu;
} run_cost;

static double wall_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double children_cpu_s(void)
{
    struct rusage ru;
    getrusage(RUSAGE_CHILDREN, &ru);
    return (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec +
           (double)ru.ru_stime.tv_sec + 1e-6 * (double)ru.ru_stime.tv_usec;
}

/* `bin run [config] --quiet --out out`, PATH set to path when not NULL. */
static int run_gd(const char *bin, const char *config, const char *out, const char *path,
                  run_cost *c)
{
    double t0 = wall_s(), c0 = children_cpu_s();
    pid_t pid = fork();
    if (pid < 0)
        return -1;
    if (pid == 0) {
        if (path)
            setenv("PATH", path, 1);
        if (!freopen("/dev/null", "w", stdout) || !freopen("/dev/null", "w", stderr))
            _exit(127);
        if (config)
            execl(bin, bin, "run", config, "--quiet", "--out", out, (char *)NULL);
        else
            execl(bin, bin, "run", "--quiet", "--out", out, (char *)NULL);
        _exit(127);
    }
    int status;
    if (waitpid(pid, &status, 0) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        fprintf(stderr, "bench: %s run %s failed\n", bin, config ? config : "(built-in)");
        return -1;
    }
    c->wall = wall_s() - t0;
    c->cpu = children_cpu_s() - c0;
    return 0;
}

static int write_text(const char *path, const char *a, size_t na, const char *b)
{
    FILE *f = fopen(path, "w");
    if (!f)
        return -1;
    fwrite(a, 1, na, f);
    fputs(b, f);
    return fclose(f) ? -1 : 0;
}

/* The configs: the built-in library, and its head (up to `gaits:`) with walk_F100 alone,
 * each with the stages a figure leaves out turned off. */
static const char *const NO_RES = "analysis: { resonance: { points: 0 } }\n";
static const char *const NO_RES_FLOQUET =
    "analysis: { resonance: { points: 0 }, floquet: false }\n";
static const char *const NO_FLOQUET = "analysis: { floquet: false }\n";
static const char *const NO_ANIM = "animation: { cycles: 0 }\n";

enum { C_LIB_FL, C_LIB_NOFL, C_WALK_RES, C_WALK_NONE, C_WALK_ANIM, N_CONFIGS };

static int write_configs(const char *dir, char paths[N_CONFIGS][512])
{
    const char *lib = dsg_builtin_paper_yaml;
    const char *gaits = strstr(lib, "\ngaits:\n"), *walk = strstr(lib, "  - { name: walk_F100,");
    if (!gaits || !walk)
        return -1;
    const char *walk_end = strchr(walk, '\n');
    char walk_only[4096];
    if (!walk_end)
        return -1;
    size_t head = (size_t)(gaits - lib) + 8, line = (size_t)(walk_end - walk) + 1;
    if (head + line >= sizeof walk_only)
        return -1;
    memcpy(walk_only, lib, head);
    memcpy(walk_only + head, walk, line);
    size_t n_walk = head + line;
    static const char *const names[N_CONFIGS] = {"lib_fl", "lib_nofl", "walk_res", "walk_none",
                                                 "walk_anim"};
    char tail[N_CONFIGS][256];
    snprintf(tail[C_LIB_FL], sizeof tail[0], "%s%s", NO_RES, NO_ANIM);
    snprintf(tail[C_LIB_NOFL], sizeof tail[0], "%s%s", NO_RES_FLOQUET, NO_ANIM);
    snprintf(tail[C_WALK_RES], sizeof tail[0], "%s%s", NO_FLOQUET, NO_ANIM);
    snprintf(tail[C_WALK_NONE], sizeof tail[0], "%s%s", NO_RES_FLOQUET, NO_ANIM);
    snprintf(tail[C_WALK_ANIM], sizeof tail[0], "%s", NO_RES_FLOQUET);
    for (int k = 0; k < N_CONFIGS; k++) {
        snprintf(paths[k], sizeof paths[k], "%s/%s.yaml", dir, names[k]);
        int is_lib = k == C_LIB_FL || k == C_LIB_NOFL;
        if (write_text(paths[k], is_lib ? lib : walk_only,
                       is_lib ? dsg_builtin_paper_yaml_len : n_walk, tail[k]))
            return -1;
    }
    return 0;
}

/* Data rows of a CSV file (its lines less the header), or -1. */
static long csv_rows(const char *path)
{
    FILE *f = fopen(path, "r");
    if (!f)
        return -1;
    long n = 0;
    int ch;
    while ((ch = fgetc(f)) != EOF)
        n += ch == '\n';
    fclose(f);
    return n - 1;
}

/* The solve_ms column of the first row of summary.csv in dir, or NAN. */
static double summary_solve_ms(const char *dir)
{
    char path[1024], line[16384];
    snprintf(path, sizeof path, "%s/summary.csv", dir);
    FILE *f = fopen(path, "r");
    if (!f)
        return NAN;
    int col = -1, k = 0;
    double v = NAN;
    if (fgets(line, sizeof line, f)) {
        for (char *tok = strtok(line, ",\n"); tok; tok = strtok(NULL, ",\n"), k++)
            if (strcmp(tok, "solve_ms") == 0)
                col = k;
    }
    if (col >= 0 && fgets(line, sizeof line, f)) {
        /* No empty-field handling needed before solve_ms: split on every comma. */
        char *p = line;
        for (k = 0; k < col && p; k++) {
            p = strchr(p, ',');
            p = p ? p + 1 : NULL;
        }
        if (p)
            v = strtod(p, NULL);
    }
    fclose(f);
    return v;
}

/* The runs of one repetition for one binary: figures into fig[FIGS]. */
static int measure(const char *bin, const char *tmp, char cfgs[N_CONFIGS][512], int points,
                   double fig[FIGS])
{
    char out[N_CONFIGS + 1][600], nogp[600];
    snprintf(nogp, sizeof nogp, "%s/empty", tmp);
    for (int k = 0; k <= N_CONFIGS; k++)
        snprintf(out[k], sizeof out[k], "%s/out%d", tmp, k);
    run_cost c[N_CONFIGS + 1];
    run_cost walk_none_gp;
    int st = run_gd(bin, NULL, out[N_CONFIGS], NULL, &c[N_CONFIGS]);
    for (int k = 0; k < N_CONFIGS && !st; k++)
        st = run_gd(bin, cfgs[k], out[k], k == C_WALK_ANIM ? NULL : nogp, &c[k]);
    char gp_none[640];
    snprintf(gp_none, sizeof gp_none, "%s/out_none_gp", tmp);
    st = st || run_gd(bin, cfgs[C_WALK_NONE], gp_none, NULL, &walk_none_gp);
    if (st)
        return -1;
    char a[700], b[700];
    snprintf(a, sizeof a, "%s/walk_F100_frames.csv", out[C_WALK_ANIM]);
    snprintf(b, sizeof b, "%s/walk_F100_track_frames.csv", out[C_WALK_ANIM]);
    long fa = csv_rows(a), fb = csv_rows(b);
    fig[0] = c[N_CONFIGS].wall;
    fig[1] = c[N_CONFIGS].cpu;
    fig[2] = 1e3 * (c[C_WALK_RES].cpu - c[C_WALK_NONE].cpu) / (points + 3);
    fig[3] = summary_solve_ms(out[C_WALK_NONE]);
    fig[4] = fa > 0 && fb >= 0
                 ? (c[C_WALK_ANIM].cpu - walk_none_gp.cpu) * (double)fa / (double)(fa + fb)
                 : NAN;
    fig[5] = c[C_LIB_FL].cpu - c[C_LIB_NOFL].cpu;
    char cmd[700];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'/out*", tmp);
    return system(cmd) == 0 ? 0 : -1;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static void print_table(const char *const bins[BINS], double fig[BINS][FIGS][REPS])
{
    static const struct {
        const char *label, *unit, *target;
    } rows[FIGS] = {
        {"default run, built-in library, wall", "s", "<= 1.5 s"},
        {"the same, CPU of the run and its children", "s", "<= 2.5 s"},
        {"resonance point, CPU, walk_F100's curve", "ms", "<= 2 ms"},
        {"optimiser first solve walk_F100 N = 100", "ms", "ratio <= 0.5"},
        {"one GIF of the optimal gait, CPU", "s", "<= 0.05 s"},
        {"Floquet stage of the built-in library, CPU", "s", "<= 0.4 s"},
    };
    printf("before: %s\nafter:  %s\n", bins[0], bins[1]);
    printf("\n| %-45s | before | after   | after / before | target       |\n",
           "figure (median of 3)");
    printf("|-----------------------------------------------|--------|---------|----------------|--"
           "------------|\n");
    for (int f = 0; f < FIGS; f++) {
        double m[BINS];
        for (int b = 0; b < BINS; b++) {
            qsort(fig[b][f], REPS, sizeof fig[b][f][0], cmp_double);
            m[b] = fig[b][f][REPS / 2];
        }
        char label[96];
        snprintf(label, sizeof label, "%s, %s", rows[f].label, rows[f].unit);
        printf("| %-45s | %6.3g | %7.3g | %14.2f | %-12s |\n", label, m[0], m[1], m[1] / m[0],
               rows[f].target);
    }
}

int bench_run(int argc, char **argv)
{
    const char *before = getenv("GD_BENCH_BEFORE");
    for (int i = 1; i + 1 < argc; i++)
        if (strcmp(argv[i], "--before") == 0)
            before = argv[i + 1];
    if (!before || access(before, X_OK) != 0) {
        fprintf(stderr, "usage: gd_bench run --before GAITDESIGN (or GD_BENCH_BEFORE): the "
                        "gaitdesign binary to compare against\n");
        return 1;
    }
    dsg_config cfg;
    char err[512], tmp[] = "/tmp/gd-bench-run-XXXXXX", cfgs[N_CONFIGS][512], empty[600];
    if (dsg_config_load_data(dsg_builtin_paper_yaml, dsg_builtin_paper_yaml_len, "built-in", &cfg,
                             err, sizeof err)) {
        fprintf(stderr, "bench: %s\n", err);
        return 1;
    }
    int points = cfg.resonance.points;
    dsg_config_free(&cfg);
    if (!mkdtemp(tmp))
        return 1;
    snprintf(empty, sizeof empty, "%s/empty", tmp);
    int st = mkdir(empty, 0700) || write_configs(tmp, cfgs);
    const char *const bins[BINS] = {before, GD_GAITDESIGN};
    static double fig[BINS][FIGS][REPS];
    for (int r = 0; r < REPS && !st; r++)
        for (int b = 0; b < BINS && !st; b++) {
            double one[FIGS] = {0};
            st = measure(bins[b], tmp, cfgs, points, one);
            for (int f = 0; f < FIGS; f++)
                fig[b][f][r] = one[f];
        }
    char cmd[700];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmp);
    if (system(cmd) != 0)
        fprintf(stderr, "bench: could not remove %s\n", tmp);
    if (st)
        return 1;
    print_table(bins, fig);
    return 0;
}
