/* Benchmark (not part of ctest): `cmake --build build --target bench`.
 * Optimiser: for the nominal walking and jogging gaits, iterations per continuation stage,
 * the median wall time of 5 runs, ms per iteration, the objective and T_opt at each N;
 * then, at N = 100, the first stage on the full mesh instead of the coarse one, and the exact
 * Hessian against limited-memory.
 * Simulation: for the same gaits, the omega_nl simulation (natural-oscillation feedback) as
 * before (bdf at rtol 1e-10) and with each integrator (bdf, erk), and the controller's
 * start scenario with each: simulated cycles per second of CPU time (the machine may be
 * shared) and its ratio to the first row of the kind, RHS evaluations, steps and events per
 * cycle, and CPU time per RHS evaluation (integrator and root finding included).
 * Sweep: a 20-value F_w walking sweep solved cold, and warm-started from each solved
 * neighbour (chains of 5, the default, and one chain of 20): iterations and ms per gait.
 * Resonance: the nominal walking gait's curve (61 points), by continuation in T from the
 * optimum with each degree of predictor (0: each point from the last, the path before the
 * predictor) against a cold fixed-period solve at every point: iterations and CPU ms per
 * point; then the built-in library's six curves and effort_at_* as the run solves them,
 * from the last point against the predictor: iterations and CPU s; and the floor of a point
 * of the walking curve (its solution as the start, and the same 1e-5 away in T: what the best
 * predictor leaves) by Hermite-Simpson and by the trapezoidal rule (the smallest KKT system).
 * Co-design: the walking gait with both stiffnesses free against its fixed-parameter solve,
 * the two-gait shared design against its two fixed-parameter solves (SPEC 9.1).
 * Runtime: ns per gaitctl_step (runtime/gaitctl.c) on 1 kHz samples of each gait, against
 * one evaluation of the continuous loop's feedback and oscillator (`gd_bench runtime`).
 * Monodromy: for the three cycles of the nominal walking and jogging gaits, the monodromy
 * by CVODES sensitivities (rtol 1e-10) against central differences of one period
 * (2 n simulations at rtol 1e-12): median CPU ms of 3 runs each and their difference.
 * Memory: peak RSS of `analyze` on 200 and 2,000 gaits and of `run` on 200 and 400 gaits,
 * against 200: of the largest process of the run (wait4: gaitdesign, its workers and plot
 * processes), of the gaitdesign process alone and of the largest gnuplot. The run library
 * is a cheap one (10 intervals, one mesh, ERK simulations, no resonance curve, Floquet
 * multipliers or animations). `gd_bench memory` runs only these rows, `gd_bench sim` only
 * the simulation rows, `gd_bench resonance` only the resonance rows.
 * Plots: the built-in library run as `gaitdesign run --jobs 1` runs it (into a plain
 * directory), its images drawn after the last gait or each gait's as soon as it has
 * finished, with every stage and without the animations: wall time, the part of it after
 * the last gait, and CPU time (this process and its gnuplot processes). `gd_bench plots`
 * runs only these rows.
 * Floquet stage: dsg_floquet_gait on every gait of the built-in library, median CPU ms of 3
 * runs, and per cycle the monodromies Newton evaluated, their steps and its iterations;
 * `gd_bench floquet` runs only these rows and the monodromy rows.
 * The whole run: `gd_bench run --before GAITDESIGN` (bench_run.c) runs only the table of
 * the run's six figures, the given binary against this build's. */
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <sys/ptrace.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "bench_run.h"
#include "bench_runtime.h"
#include "dsg_config.h"
#include "dsg_finish.h"
#include "dsg_floquet.h"
#include "dsg_freq.h"
#include "dsg_gait.h"
#include "dsg_optimise.h"
#include "dsg_outputs.h"
#include "dsg_reference.h"
#include "dsg_resonance.h"
#include "dsg_run.h"
#include "dyn_natural.h"
#include "dyn_track.h"
#include "ocp_resolve.h"

enum { RUNS = 5 };

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static int bench_one(const dsg_config *cfg, int gi, const dsg_row *row, ocp_options opt,
                     const char *label)
{
    ocp_problem prob = dsg_ocp_problem(cfg, gi, row);
    double ms[RUNS];
    ocp_result res;
    char err[256];
    for (int r = 0; r < RUNS; r++) {
        if (ocp_solve(&prob, &opt, NULL, &res, err, sizeof err)) {
            fprintf(stderr, "bench: %s\n", err);
            return -1;
        }
        ms[r] = res.solve_ms;
        if (r + 1 < RUNS)
            ocp_result_free(&res);
    }
    qsort(ms, RUNS, sizeof ms[0], cmp);
    char stages[64] = "";
    size_t off = 0;
    for (int s = 0; s < res.n_stages_run; s++)
        off += (size_t)snprintf(stages + off, sizeof stages - off, "%s%d", s ? "+" : "",
                                res.stage_iterations[s]);
    printf("| %-10s | %-14s | %5d | %-12s | %5d | %9.2f | %7.3f | %12.6f | %9.6f | %-4s |\n",
           cfg->gaits[gi].name, label, opt.intervals, stages, res.iterations, ms[RUNS / 2],
           ms[RUNS / 2] / (res.iterations ? res.iterations : 1), res.objective, res.T_opt,
           res.status_text);
    ocp_result_free(&res);
    return 0;
}

/* SPEC 10.1, 10.2: a hip-motor and an electrical solve against today's legs/effort solve of
 * the same gait in the same run (a hip motor solves the free gait only: docs/actuation.md). */
static int bench_actuation(void)
{
    static const char yaml[] =
        "library: b\nactuation: { motor: { torque_constant: 0.1, resistance: 4, gear_ratio: 100 "
        "} }\ngaits:\n"
        "  - { name: walk_F100, type: walking, alpha: 0.4, F_w: 100 }\n"
        "  - { name: jog_F100, type: jogging, alpha: 0.4, delta: 0.3, match_area: walk_F100 }\n"
        "  - { name: free, type: free, alpha: 0.4 }\n"
        "  - { name: free_hip, type: free, alpha: 0.4, actuation: hip }\n";
    dsg_config cfg;
    char err[512];
    if (dsg_config_load_data(yaml, sizeof yaml - 1, "bench", &cfg, err, sizeof err)) {
        fprintf(stderr, "bench: %s\n", err);
        return -1;
    }
    dsg_row *rows = calloc(4, sizeof *rows); /* (a row is large) */
    if (!rows) {
        dsg_config_free(&cfg);
        return -1;
    }
    for (int k = 0; k < 4; k++)
        dsg_analyze_gait(&cfg, k, &rows[k]);
    printf("\n| gait       | actuation      |     N | it per stage |  it   | median ms | ms / it |"
           "    objective |     T_opt | stat |\n");
    printf("|------------|----------------|-------|--------------|-------|-----------|---------|"
           "--------------|-----------|------|\n");
    int st = 0;
    ocp_options elec = cfg.ocp;
    elec.objective = OCP_OBJECTIVE_ELECTRICAL;
    for (int k = 0; k < 2; k++) {
        st |= bench_one(&cfg, k, &rows[k], cfg.ocp, "legs, effort");
        st |= bench_one(&cfg, k, &rows[k], elec, "electrical");
    }
    st |= bench_one(&cfg, 2, &rows[2], cfg.ocp, "legs, effort");
    st |= bench_one(&cfg, 3, &rows[3], cfg.ocp, "hip, effort");
    st |= bench_one(&cfg, 2, &rows[2], elec, "electrical");
    st |= bench_one(&cfg, 3, &rows[3], elec, "hip, elec.");
    free(rows);
    dsg_config_free(&cfg);
    return st;
}

static double cpu_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return 1e3 * (double)ts.tv_sec + 1e-6 * (double)ts.tv_nsec;
}

static double median3(double a, double b, double c)
{
    return fmax(fmin(a, b), fmin(fmax(a, b), c));
}

/* One row of the simulation table; base_rate is the first row's cycles/s of this kind. */
static double sim_line(const char *gait, const char *what, const char *how, double cycles,
                       double ms, const dyn_sim_stats *st, double base_rate)
{
    double rate = 1e3 * cycles / ms;
    printf("| %-10s | %-16s | %-22s | %6.1f | %8.2f | %8.0f | %6.2f | %9.1f | %9.1f | %7.1f | "
           "%7.2f | %6.0f |\n",
           gait, what, how, cycles, ms, rate, base_rate > 0.0 ? rate / base_rate : 1.0,
           (double)st->rhs_evals / cycles, (double)st->steps / cycles,
           (double)st->rejected / cycles, (double)st->events / cycles,
           1e6 * ms / (double)st->rhs_evals);
    return rate;
}

/* The simulations of one gait, median CPU time of RUNS: the omega_nl one as before this
 * issue (bdf at rtol 1e-10) and with each integrator at the defaults, then the controller's
 * start scenario (40 T) with each integrator. */
static int bench_sim(const dsg_config *cfg, int gi, dsg_row *row)
{
    const dsg_gait *g = &cfg->gaits[gi];
    const dyn_sim_integrator *bdf = dyn_sim_integrator_named("bdf"),
                             *erk = dyn_sim_integrator_named("erk");
    struct {
        const dyn_sim_integrator *ig;
        double rtol;
        const char *how;
    } nl_v[] = {{bdf, 1e-10, "bdf, rtol 1e-10"},
                {bdf, DYN_NL_RTOL, "bdf"},
                {erk, DYN_NL_RTOL, "erk"}},
      tr_v[] = {{bdf, DYN_TRACK_RTOL, "bdf, colloc. ref"},
                {erk, DYN_TRACK_RTOL, "erk, colloc. ref"},
                {bdf, DYN_TRACK_RTOL, "bdf"},
                {erk, DYN_TRACK_RTOL, "erk"}};
    double base = 0.0, ms[RUNS];
    for (size_t v = 0; v < sizeof nl_v / sizeof nl_v[0]; v++) {
        dyn_nl_setup nl = {.model = &g->model,
                           .contact = &g->contact,
                           .mode = {row->mode_ql[0], row->mode_ql[1]},
                           .omega0 = row->omega_ql,
                           .cycles = 10,
                           .integrator = nl_v[v].ig,
                           .rtol = nl_v[v].rtol};
        dyn_nl_result r;
        for (int k = 0; k < RUNS; k++) {
            double t0 = cpu_ms();
            dyn_measure_omega_nl(&nl, &r);
            ms[k] = cpu_ms() - t0;
        }
        qsort(ms, RUNS, sizeof ms[0], cmp);
        double rate =
            sim_line(g->name, "omega_nl", nl_v[v].how, r.stats.t_end * r.omega_nl / (2.0 * M_PI),
                     ms[RUNS / 2], &r.stats, base);
        base = v ? base : rate;
    }
    base = 0.0;
    ocp_result res;
    dsg_job job = dsg_job_of(cfg, gi);
    if (dsg_optimise_gait(&job, NULL, row, &res)) {
        ocp_result_free(&res);
        return -1;
    }
    /* The pipeline's reference (dsg_reference.c) with the default gains. */
    dsg_reference ref;
    char err[256];
    if (dsg_reference_init(&ref, &res, err, sizeof err)) {
        ocp_result_free(&res);
        return -1;
    }
    dyn_tracker tr;
    dyn_tracker_defaults(&tr, &g->model, row->mode_ql, res.omega_opt, g->contact.alpha);
    tr.ref_ctx = &ref;
    int failed = 0;
    for (size_t v = 0; v < sizeof tr_v / sizeof tr_v[0] && !failed; v++) {
        /* The first two rows play the collocation interpolant (the reference before the
         * spline). */
        tr.ref = v < 2 ? dsg_reference_collocation_at : dsg_reference_at;
        tr.ref_half = v < 2 ? NULL : dsg_reference_half_at;
        dyn_track_scenario sc = {.plant = &g->model,
                                 .contact = &g->contact,
                                 .x0 = {0.1, -0.1, 0.0, 0.0},
                                 .omega0 = row->omega_ql,
                                 .t_end = 40.0 * res.T_opt,
                                 .sample_dt = res.T_opt / 100.0,
                                 .integrator = tr_v[v].ig};
        dyn_track_run run = {0};
        for (int k = 0; k < RUNS && !failed; k++) {
            dyn_track_run_free(&run);
            double t0 = cpu_ms();
            failed = dyn_track_simulate(&tr, &sc, &run, err, sizeof err) != 0;
            ms[k] = cpu_ms() - t0;
        }
        if (failed)
            break;
        qsort(ms, RUNS, sizeof ms[0], cmp);
        double rate = sim_line(g->name, "controller start", tr_v[v].how, 40.0, ms[RUNS / 2],
                               &run.stats, base);
        base = v ? base : rate;
        dyn_track_run_free(&run);
    }
    dsg_reference_free(&ref);
    ocp_result_free(&res);
    return failed ? -1 : 0;
}

static int bench_sweeps(void)
{
    static const char yaml[] =
        "library: bench-sweep\n"
        "gaits:\n"
        "  - { name: walk, type: walking, alpha: 0.4, F_w: 100,\n"
        "      sweep: { F_w: [30, 37, 44, 51, 58, 65, 72, 79, 86, 93, 100, 107, 114, 121, 128,\n"
        "                     135, 142, 149, 156, 163] } }\n";
    dsg_config cfg;
    char err[512];
    if (dsg_config_load_data(yaml, sizeof yaml - 1, "bench sweep", &cfg, err, sizeof err)) {
        fprintf(stderr, "bench: %s\n", err);
        return -1;
    }
    printf(
        "\n| F_w sweep, 20 walking gaits, N = 100 | total it | it / gait | total ms | ms / gait |"
        " max |dT|/T vs cold |\n");
    printf("|--------------------------------------|----------|-----------|----------|-----------|"
           "------------------|\n");
    double T_cold[20] = {0}, T_warm[20] = {0};
    struct {
        const char *label;
        int warm, chain;
    } v[] = {{"cold (natural-oscillation guess)", 0, 1},
             {"warm from neighbour, chains of 5", 1, 5},
             {"warm from neighbour, one chain", 1, 20}};
    int st = 0;
    for (size_t k = 0; k < sizeof v / sizeof v[0] && !st; k++) {
        double ms = 0.0, effort[20];
        int it = dsg_optimise_chains(&cfg, v[k].chain, v[k].warm, k ? T_warm : T_cold, effort, &ms);
        st = it < 0 ? -1 : 0;
        double dT = 0.0;
        for (int i = 0; k && i < cfg.n_gaits; i++)
            dT = fmax(dT, fabs(T_warm[i] - T_cold[i]) / T_cold[i]);
        printf("| %-36s | %8d | %9.2f | %8.1f | %9.2f | %16.2e |\n", v[k].label, it,
               (double)it / cfg.n_gaits, ms, ms / cfg.n_gaits, dT);
    }
    dsg_config_free(&cfg);
    return st;
}

/* gnuplot under `gd_bench rss-child LOG gnuplot ARGS...` (the PATH's gnuplot in the run
 * with plots): runs it, appends its peak RSS in KiB to LOG and exits with its status. */
static int rss_child(int argc, char **argv)
{
    if (argc < 4)
        return 127;
    pid_t pid = fork();
    if (pid == 0) {
        execv(argv[3], argv + 3);
        _exit(127);
    }
    int status = 0;
    struct rusage ru;
    if (pid < 0 || wait4(pid, &status, 0, &ru) != pid)
        return 127;
    FILE *log = fopen(argv[2], "a");
    if (log) {
        fprintf(log, "%ld\n", ru.ru_maxrss);
        fclose(log);
    }
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

/* VmHWM of a live (or exiting) process in KiB, or -1. */
static long vm_hwm_kib(pid_t pid)
{
    char path[64], line[256];
    snprintf(path, sizeof path, "/proc/%ld/status", (long)pid);
    FILE *f = fopen(path, "r");
    long kib = -1;
    while (f && fgets(line, sizeof line, f))
        if (strncmp(line, "VmHWM:", 6) == 0)
            kib = strtol(line + 6, NULL, 10);
    if (f)
        fclose(f);
    return kib;
}

typedef struct {
    long all;      /* KiB, largest process of the run (wait4: gaitdesign and descendants) */
    long parent;   /* KiB, the gaitdesign process itself (VmHWM at its exit) */
    long gnuplot;  /* KiB, largest gnuplot process, -1 without */
    double wall_s; /* s */
} peak_rss;

/* Runs gaitdesign COMMAND on a swept walking library of n gaits in a fresh directory and
 * measures its peak RSS: of the whole run from wait4, of the gaitdesign process alone at its
 * exit (traced with PTRACE_O_TRACEEXIT, its workers untraced), and of each gnuplot through
 * a wrapper on the PATH. Returns 0, or -1. */
static int peak_rss_kib(const char *self, const char *command, int n, const char *extra, int plots,
                        peak_rss *out)
{
    char dir[] = "/tmp/gd-bench-mem-XXXXXX";
    if (!mkdtemp(dir))
        return -1;
    char cfg_path[128], out_dir[128], bin[128], log[128], wrapper[256];
    snprintf(cfg_path, sizeof cfg_path, "%s/lib.yaml", dir);
    snprintf(out_dir, sizeof out_dir, "%s/out", dir);
    snprintf(bin, sizeof bin, "%s/bin", dir);
    snprintf(log, sizeof log, "%s/gnuplot-rss.log", dir);
    snprintf(wrapper, sizeof wrapper, "%s/gnuplot", bin);
    FILE *f = fopen(cfg_path, "w");
    if (!f)
        return -1;
    fprintf(f,
            "library: mem%d\n%sgaits:\n  - name: walk\n    type: walking\n    alpha: 0.4\n"
            "    F_w: 100\n    sweep:\n      F_w: [",
            n, extra);
    for (int i = 0; i < n; i++)
        fprintf(f, "%s%.2f", i ? ", " : "", 40.0 + 60.0 * i / n);
    fprintf(f, "]\n");
    fclose(f);
    const char *real_gnuplot = "/usr/bin/gnuplot";
    if (plots) {
        FILE *w = mkdir(bin, 0755) == 0 ? fopen(wrapper, "w") : NULL;
        if (!w)
            return -1;
        fprintf(w, "#!/bin/sh\nexec '%s' rss-child '%s' '%s' \"$@\"\n", self, log, real_gnuplot);
        fclose(w);
        if (chmod(wrapper, 0755) != 0)
            return -1;
    }
    struct timespec a, b;
    clock_gettime(CLOCK_MONOTONIC, &a);
    fflush(NULL);
    pid_t pid = fork();
    if (pid == 0) {
        if (!freopen("/dev/null", "w", stdout) || !freopen("/dev/null", "w", stderr))
            _exit(127);
        /* Without gnuplot on the PATH the run writes the plot data and script only; with
         * it, the wrapper's directory comes first. */
        char path[4096];
        snprintf(path, sizeof path, "%s:%s", bin, getenv("PATH") ? getenv("PATH") : "/usr/bin");
        setenv("PATH", plots ? path : "/nonexistent", 1);
        if (ptrace(PTRACE_TRACEME, 0, NULL, NULL) != 0)
            _exit(127);
        if (strcmp(command, "run") == 0)
            execl(GD_GAITDESIGN, "gaitdesign", command, cfg_path, "--out", out_dir, "--jobs", "2",
                  "--quiet", (char *)NULL);
        else
            execl(GD_GAITDESIGN, "gaitdesign", command, cfg_path, "--out", out_dir, "--quiet",
                  (char *)NULL);
        _exit(127);
    }
    int status = 0, st = -1, started = 0;
    struct rusage ru;
    *out = (peak_rss){-1, -1, -1, 0.0};
    /* Stopped after exec, at its exit (VmHWM still readable), and at each signal it gets
     * (passed on). */
    while (pid > 0 && wait4(pid, &status, 0, &ru) == pid) {
        if (WIFEXITED(status) || WIFSIGNALED(status)) {
            st = WIFEXITED(status) && WEXITSTATUS(status) <= 1 ? 0 : -1;
            out->all = ru.ru_maxrss;
            break;
        }
        int sig = WSTOPSIG(status);
        long pass = 0, options = PTRACE_O_TRACEEXIT;
        if (status >> 8 == (SIGTRAP | (PTRACE_EVENT_EXIT << 8)))
            out->parent = vm_hwm_kib(pid);
        else if (sig == SIGTRAP && !started)
            started = ptrace(PTRACE_SETOPTIONS, pid, NULL, options) == 0;
        else
            pass = sig;
        ptrace(PTRACE_CONT, pid, NULL, pass);
    }
    clock_gettime(CLOCK_MONOTONIC, &b);
    out->wall_s = (double)(b.tv_sec - a.tv_sec) + 1e-9 * (double)(b.tv_nsec - a.tv_nsec);
    FILE *lf = plots ? fopen(log, "r") : NULL;
    for (long kib; lf && fscanf(lf, "%ld", &kib) == 1;)
        out->gnuplot = kib > out->gnuplot ? kib : out->gnuplot;
    if (lf)
        fclose(lf);
    if (plots && out->gnuplot < 0)
        st = -1;
    char rm[256];
    snprintf(rm, sizeof rm, "rm -rf '%s'", dir);
    if (system(rm) != 0)
        fprintf(stderr, "bench: could not remove %s\n", dir);
    return out->parent < 0 ? -1 : st;
}

static void print_mib(long kib, long base)
{
    if (kib < 0)
        printf(" %8s | %5s |", "-", "");
    else
        printf(" %8.1f | %5.2f |", (double)kib / 1024.0,
               base > 0 ? (double)kib / (double)base : NAN);
}

static int bench_memory(const char *self)
{
    static const char cheap[] = "ocp: { intervals: 10, coarse_intervals: 0 }\n"
                                "sim: { integrator: erk }\n"
                                "analysis: { resonance: { points: 0 }, floquet: false }\n"
                                "animation: { cycles: 0 }\n";
    static const struct {
        const char *label, *command;
        const char *extra;
        int n;
        int plots;
    } rows[] = {{"analyze", "analyze", "", 200, 0},
                {"analyze", "analyze", "", 2000, 0},
                {"run --jobs 2, no gnuplot", "run", cheap, 200, 0},
                {"run --jobs 2, no gnuplot", "run", cheap, 400, 0},
                {"run --jobs 2, with gnuplot", "run", cheap, 200, 1},
                {"run --jobs 2, with gnuplot", "run", cheap, 400, 1}};
    printf("\n| memory: gaitdesign         | gaits | all, MiB | vs200 | parent   | vs200 |"
           " gnuplot  | vs200 | wall s |\n");
    printf("|----------------------------|-------|----------|-------|----------|-------|"
           "----------|-------|--------|\n");
    peak_rss base = {0, 0, 0, 0.0};
    int st = 0;
    for (size_t k = 0; k < sizeof rows / sizeof rows[0]; k++) {
        peak_rss m;
        if (peak_rss_kib(self, rows[k].command, rows[k].n, rows[k].extra, rows[k].plots, &m)) {
            st = -1;
            printf("| %-26s | %5d | failed   |       |          |       |          |       |"
                   "        |\n",
                   rows[k].label, rows[k].n);
            continue;
        }
        if (rows[k].n == 200)
            base = m; /* the row before is the same command on 200 gaits */
        printf("| %-26s | %5d |", rows[k].label, rows[k].n);
        print_mib(m.all, base.all);
        print_mib(m.parent, base.parent);
        print_mib(m.gnuplot, base.gnuplot);
        printf(" %6.1f |\n", m.wall_s);
        fflush(stdout);
    }
    return st;
}

/* The floor of a resonance point: each of the curve's periods re-solved from its own
 * solution (no iteration can be saved) and from it at a period 1e-5 away (one Newton step:
 * the best any predictor can do), by the resolver, for the given method. */
static int bench_point_floor(const dsg_config *cfg, int gi, const dsg_row *row, ocp_method m)
{
    enum { P = 61 };
    ocp_problem prob = dsg_ocp_problem(cfg, gi, row);
    ocp_options o = cfg->ocp;
    o.method = m;
    ocp_result opt, at[P];
    char err[256];
    if (ocp_solve(&prob, &o, NULL, &opt, err, sizeof err)) {
        fprintf(stderr, "bench: %s\n", err);
        return -1;
    }
    double omega[P];
    dsg_resonance_grid(opt.omega_opt, 0.7, 1.3, P, omega);
    ocp_resolver *rs = ocp_resolver_new(&prob, &o, err, sizeof err);
    int st = rs ? 0 : -1, n = 0;
    const ocp_warm *from = &opt.warm;
    for (; n < P && !st; n++) {
        st = ocp_resolver_solve(rs, 2.0 * M_PI / omega[n], from, 100, &at[n], err, sizeof err);
        from = &at[n].warm;
    }
    static const double shift[2] = {0.0, 1e-5};
    for (int r = 0; r < 2 && !st; r++) {
        double run[RUNS];
        int it = 0, ok = 0;
        for (int k = 0; k < RUNS && !st; k++) {
            it = ok = 0;
            double t0 = cpu_ms();
            for (int p = 0; p < P && !st; p++) {
                ocp_result res;
                st = ocp_resolver_solve(rs, at[p].T_opt * (1.0 + shift[r]), &at[p].warm, 100, &res,
                                        err, sizeof err);
                it += res.iterations;
                ok += strcmp(res.status_text, "ok") == 0;
                ocp_result_free(&res);
            }
            run[k] = cpu_ms() - t0;
        }
        qsort(run, RUNS, sizeof run[0], cmp);
        char label[64];
        snprintf(label, sizeof label, "%s, its solution%s",
                 m == OCP_TRAPEZOIDAL ? "trapezoidal" : "Hermite-Simpson",
                 r ? ", at T (1 + 1e-5)" : "");
        printf("| %-46s | %6d | %10.2f | %14.2f |\n", label, ok, (double)it / P, run[RUNS / 2] / P);
    }
    for (int p = 0; p < n; p++)
        ocp_result_free(&at[p]);
    ocp_resolver_free(rs);
    ocp_result_free(&opt);
    if (st)
        fprintf(stderr, "bench: %s\n", err);
    return st;
}

/* The resonance curve of gait gi by continuation with each degree of predictor (0: each
 * point from the last, the path before the predictor), the median CPU time of RUNS runs,
 * then each point solved cold; every row's efforts against the cold ones. */
static int bench_resonance(const dsg_config *cfg, int gi, const dsg_row *row)
{
    enum { P = 61, ROWS = DSG_RESONANCE_MAX_ORDER + 1 };
    ocp_problem prob = dsg_ocp_problem(cfg, gi, row);
    ocp_result opt;
    char err[256];
    if (ocp_solve(&prob, &cfg->ocp, NULL, &opt, err, sizeof err)) {
        fprintf(stderr, "bench: %s\n", err);
        return -1;
    }
    double omega[P], cold[P], ms_c = 0.0;
    dsg_resonance_point pts[ROWS][P];
    double ms[ROWS];
    dsg_resonance_grid(opt.omega_opt, 0.7, 1.3, P, omega);
    int st = 0, it_c = 0, ok_c = 0;
    /* The rows' runs interleaved, so that a load on the shared machine hits them alike. */
    double run[ROWS][RUNS];
    for (int k = 0; k < RUNS && !st; k++)
        for (int r = 0; r < ROWS && !st; r++) {
            double t0 = cpu_ms();
            st = dsg_resonance_solve_with(r, &prob, &cfg->ocp, &opt, P, omega, pts[r], 0, NULL,
                                          NULL, err, sizeof err);
            run[r][k] = cpu_ms() - t0;
        }
    for (int r = 0; r < ROWS && !st; r++) {
        qsort(run[r], RUNS, sizeof run[r][0], cmp);
        ms[r] = run[r][RUNS / 2];
    }
    for (int k = 0; k < P && !st; k++) {
        ocp_options o = cfg->ocp;
        o.fixed_period = 2.0 * M_PI / omega[k];
        ocp_result res;
        double t0 = cpu_ms();
        if (ocp_solve(&prob, &o, NULL, &res, err, sizeof err)) {
            st = -1;
            break;
        }
        ms_c += cpu_ms() - t0;
        it_c += res.iterations;
        ok_c += strcmp(res.status_text, "ok") == 0;
        cold[k] = strcmp(res.status_text, "ok") == 0 ? res.effort_rms : NAN;
        ocp_result_free(&res);
    }
    ocp_result_free(&opt);
    if (st) {
        fprintf(stderr, "bench: %s\n", err);
        return -1;
    }
    char title[64];
    snprintf(title, sizeof title, "resonance curve of %s, %d points", cfg->gaits[gi].name, P);
    printf("\n| %-46s | solved | it / point | CPU ms / point | ratio | max |d effort| / effort "
           "|\n",
           title);
    printf("|------------------------------------------------|--------|------------|---------------"
           "-|--"
           "-----|------------------------|\n");
    for (int r = 0; r < ROWS; r++) {
        int it = 0, ok = 0;
        double diff = 0.0;
        for (int k = 0; k < P; k++) {
            it += pts[r][k].iterations;
            ok += strcmp(pts[r][k].status_text, "ok") == 0;
            if (isfinite(cold[k]))
                diff = fmax(diff, fabs(pts[r][k].effort_rms - cold[k]) / cold[k]);
        }
        char label[64];
        if (r == 0)
            snprintf(label, sizeof label, "continuation, each from the last point");
        else
            snprintf(label, sizeof label, "continuation, predictor of degree %d%s", r,
                     r == DSG_RESONANCE_ORDER ? " (default)" : "");
        printf("| %-46s | %6d | %10.2f | %14.2f | %5.2f | %22.2e |\n", label, ok, (double)it / P,
               ms[r] / P, ms[r] / ms[0], diff);
    }
    printf("| %-46s | %6d | %10.2f | %14.2f | %5.2f | %22s |\n", "cold fixed-period solve", ok_c,
           (double)it_c / P, ms_c / P, ms_c / ms[0], "");
    return 0;
}

/* The floor of a point of gait gi's curve, by Hermite-Simpson and the trapezoidal rule. */
static int bench_point_floors(const dsg_config *cfg, int gi, const dsg_row *row)
{
    char title[64];
    snprintf(title, sizeof title, "the floor of a point of %s's curve", cfg->gaits[gi].name);
    printf("\n| %-46s | solved | it / point | CPU ms / point |\n", title);
    printf("|------------------------------------------------|--------|------------|---------------"
           "-|\n");
    return bench_point_floor(cfg, gi, row, OCP_HERMITE_SIMPSON) |
           bench_point_floor(cfg, gi, row, OCP_TRAPEZOIDAL);
}

/* The optimiser options of gait gi as the run sets them (dsg_resonance_gait). */
static ocp_options gait_options(const dsg_config *cfg, int gi)
{
    ocp_options o = cfg->ocp;
    o.u_max = cfg->gaits[gi].u_max;
    o.max_iter = cfg->gaits[gi].max_iter;
    return o;
}

/* The resonance curves of the whole library as the run solves them (each gait's band and
 * its effort_at_lin, _ql, _nl), each point from the last one against the predictor: total
 * iterations and the median CPU time of 3 runs (interleaved), efforts against the first. */
static int bench_resonance_library(const dsg_config *cfg)
{
    enum { RUNS_LIB = 3, MAX_GAITS = 16, MAX_PTS = 64 };
    const int orders[2] = {0, DSG_RESONANCE_ORDER};
    int ng = cfg->n_gaits < MAX_GAITS ? cfg->n_gaits : MAX_GAITS;
    int np = cfg->resonance.points < MAX_PTS - 3 ? cfg->resonance.points : MAX_PTS - 3;
    static dsg_resonance_point pts[2][MAX_GAITS][MAX_PTS];
    static ocp_result opt[MAX_GAITS];
    static double omega[MAX_GAITS][MAX_PTS], extra[MAX_GAITS][3];
    ocp_problem prob[MAX_GAITS];
    char err[256];
    int st = 0;
    for (int g = 0; g < ng && !st; g++) {
        dsg_row row;
        dsg_job job = dsg_job_of(cfg, g);
        st = dsg_analyze_gait(cfg, g, &row) || dsg_natural_gait(&job, &row);
        ocp_options o = gait_options(cfg, g);
        prob[g] = dsg_ocp_problem(cfg, g, &row);
        st = st || ocp_solve(&prob[g], &o, NULL, &opt[g], err, sizeof err);
        dsg_resonance_grid(opt[g].omega_opt, cfg->resonance.from, cfg->resonance.to, np, omega[g]);
        extra[g][0] = row.omega_lin;
        extra[g][1] = row.omega_ql;
        extra[g][2] = row.omega_nl;
    }
    double run[2][RUNS_LIB];
    for (int k = 0; k < RUNS_LIB && !st; k++)
        for (int r = 0; r < 2 && !st; r++) {
            double t0 = cpu_ms();
            for (int g = 0; g < ng && !st; g++) {
                ocp_options o = gait_options(cfg, g);
                st = dsg_resonance_solve_with(orders[r], &prob[g], &o, &opt[g], np, omega[g],
                                              pts[r][g], 3, extra[g], pts[r][g] + np, err,
                                              sizeof err);
            }
            run[r][k] = cpu_ms() - t0;
        }
    for (int g = 0; g < ng; g++)
        ocp_result_free(&opt[g]);
    if (st) {
        fprintf(stderr, "bench: resonance of the library failed\n");
        return -1;
    }
    printf("\n| %-46s | solves | iterations | CPU s | ratio | max |d effort| / effort |\n",
           "resonance curves of the built-in library");
    printf(
        "|------------------------------------------------|--------|------------|-------|-------|"
        "------------------------|\n");
    double base = 0.0;
    for (int r = 0; r < 2; r++) {
        qsort(run[r], RUNS_LIB, sizeof run[r][0], cmp);
        int it = 0;
        double diff = 0.0;
        for (int g = 0; g < ng; g++)
            for (int k = 0; k < np + 3; k++) {
                it += pts[r][g][k].iterations;
                double a = pts[0][g][k].effort_rms, b = pts[r][g][k].effort_rms;
                if (isfinite(a) && isfinite(b))
                    diff = fmax(diff, fabs(b - a) / a);
            }
        double s = 1e-3 * run[r][RUNS_LIB / 2];
        if (r == 0)
            base = s;
        char label[64];
        snprintf(label, sizeof label,
                 r == 0 ? "each from the last point" : "predictor of degree %d", orders[r]);
        printf("| %-46s | %6d | %10d | %5.2f | %5.2f | %22.2e |\n", label, ng * (np + 3), it, s,
               s / base, diff);
    }
    return 0;
}

/* Median solve time (ms) of RUNS solves of n gaits (one: ocp_solve; several: the shared
 * design over `shared`); iterations and effort of the last run into *it and effort[]. */
static double median_solve(const ocp_problem *p, int n, const ocp_free *shared, int n_shared,
                           const ocp_options *o, int *it, double *effort, char *status,
                           size_t status_len)
{
    static const double w[2] = {1.0, 1.0};
    double ms[RUNS];
    char err[256];
    for (int r = 0; r < RUNS; r++) {
        ocp_result res[2];
        int st = shared ? ocp_solve_shared(p, w, n, shared, n_shared, o, NULL, res, err, sizeof err)
                        : ocp_solve(p, o, NULL, res, err, sizeof err);
        if (st) {
            fprintf(stderr, "bench: %s\n", err);
            return NAN;
        }
        ms[r] = res[0].solve_ms;
        *it = res[0].iterations;
        snprintf(status, status_len, "%s", res[0].status_text);
        for (int k = 0; k < (shared ? n : 1); k++) {
            effort[k] = res[k].effort_rms;
            ocp_result_free(&res[k]);
        }
    }
    qsort(ms, RUNS, sizeof ms[0], cmp);
    return ms[RUNS / 2];
}

/* Co-design at N = 100: the nominal walking gait with both stiffnesses free against its
 * fixed-parameter solve at the same demanded period; the two-gait shared design against the
 * sum of its two fixed-parameter solves. */
static int bench_design(const dsg_config *cfg, const int *gaits, const dsg_row *rows)
{
    const double T[2] = {0.714, 0.625}; /* a walk at 1.4 Hz, a jog at 1.6 Hz */
    const ocp_free ks_kc[2] = {{OCP_KEY_LEG_STIFFNESS, 0.0, 400.0},
                               {OCP_KEY_HIP_STIFFNESS, 0.0, 400.0}};
    ocp_problem p[2];
    for (int k = 0; k < 2; k++) {
        p[k] = dsg_ocp_problem(cfg, gaits[k], &rows[k]);
        p[k].period = T[k];
        p[k].leg_stiffness = cfg->physical.leg_stiffness;
        p[k].hip_stiffness = cfg->physical.hip_stiffness;
    }
    ocp_options o = cfg->ocp;
    o.intervals = 100;
    printf("\n| co-design, N = 100                      |  it | median ms | ratio | effort N m "
           "          | stat |\n");
    printf("|-----------------------------------------|-----|-----------|-------|----------------"
           "------|------|\n");
    int it[4] = {0};
    double e[4][2] = {{0}}, ms[4];
    char stat[4][64] = {""};
    ms[0] = median_solve(&p[0], 1, NULL, 0, &o, &it[0], e[0], stat[0], sizeof stat[0]);
    ocp_problem d = p[0];
    d.n_free = 2;
    memcpy(d.free, ks_kc, sizeof ks_kc);
    ms[1] = median_solve(&d, 1, NULL, 0, &o, &it[1], e[1], stat[1], sizeof stat[1]);
    ms[2] = median_solve(&p[1], 1, NULL, 0, &o, &it[2], e[2], stat[2], sizeof stat[2]);
    ms[3] = median_solve(p, 2, ks_kc, 2, &o, &it[3], e[3], stat[3], sizeof stat[3]);
    if (isnan(ms[0]) || isnan(ms[1]) || isnan(ms[2]) || isnan(ms[3]))
        return -1;
    printf("| walk_F100 T 0.714 s, fixed parameters   | %3d | %9.2f | %5.2f | %20.6f | %-4s |\n",
           it[0], ms[0], 1.0, e[0][0], stat[0]);
    printf("| walk_F100 T 0.714 s, k_s and k_c free   | %3d | %9.2f | %5.2f | %20.6f | %-4s |\n",
           it[1], ms[1], ms[1] / ms[0], e[1][0], stat[1]);
    printf("| jog_F100 T 0.625 s, fixed parameters    | %3d | %9.2f |       | %20.6f | %-4s |\n",
           it[2], ms[2], e[2][0], stat[2]);
    printf("| both gaits, shared k_s and k_c          | %3d | %9.2f | %5.2f | %9.6f %10.6f | %-4s "
           "|\n",
           it[3], ms[3], ms[3] / (ms[0] + ms[2]), e[3][0], e[3][1], stat[3]);
    return 0;
}

/* The monodromy of each cycle of gait gi by sensitivities and by finite differences. */
static int bench_monodromy(const dsg_config *cfg, int gi, dsg_row *row)
{
    ocp_problem prob = dsg_ocp_problem(cfg, gi, row);
    ocp_result opt;
    char err[256];
    if (ocp_solve(&prob, &cfg->ocp, NULL, &opt, err, sizeof err))
        return -1;
    dsg_job job = dsg_job_of(cfg, gi);
    dsg_natural_gait(&job, row);
    dsg_floquet fl;
    int st = dsg_floquet_gait(&job, &opt, row, &fl);
    for (int k = 0; k < DSG_FLOQUET_CYCLES && !st; k++) {
        const dyn_floquet *c = &fl.cycle[k];
        if (!fl.ran[k] || c->status != DYN_SIM_OK)
            continue;
        double M[DYN_SIM_NX * DYN_SIM_NX], F[DYN_SIM_NX * DYN_SIM_NX];
        double ms_s[3] = {0}, ms_f[3] = {0};
        dyn_monodromy_options o = fl.options[k];
        dyn_sim_setup fd = fl.setup[k];
        fd.rtol = 1e-12;
        fd.atol = 1e-14;
        dyn_sim_stats ss;
        for (int r = 0; r < 3 && !st; r++) {
            double t0 = cpu_ms();
            st |= dyn_monodromy(&fl.setup[k], c->x0, c->T, &o, M, NULL, &ss, err, sizeof err);
            double t1 = cpu_ms();
            st |= dyn_monodromy_fd(&fd, c->x0, c->T, 1e-5, F, err, sizeof err);
            ms_s[r] = t1 - t0;
            ms_f[r] = cpu_ms() - t1;
        }
        double d = 0.0, m = 0.0;
        for (int j = 0; j < c->n * c->n; j++) {
            d = fmax(d, fabs(M[j] - F[j]));
            m = fmax(m, fabs(F[j]));
        }
        printf("| %-10s | %-5s | %2d | %20.2f | %17.2f | %9.1e |\n", cfg->gaits[gi].name,
               dsg_floquet_cycle_names[k], c->n, median3(ms_s[0], ms_s[1], ms_s[2]),
               median3(ms_f[0], ms_f[1], ms_f[2]), d / m);
    }
    dsg_floquet_free(&fl);
    ocp_result_free(&opt);
    return st ? -1 : 0;
}

static double plots_wall_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* CPU time of this process and of its children waited for (the gnuplot processes). */
static double plots_cpu_s(void)
{
    double s = 0.0;
    const int who[2] = {RUSAGE_SELF, RUSAGE_CHILDREN};
    for (int k = 0; k < 2; k++) {
        struct rusage ru;
        getrusage(who[k], &ru);
        s += (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec +
             (double)ru.ru_stime.tv_sec + 1e-6 * (double)ru.ru_stime.tv_usec;
    }
    return s;
}

/* One run of the built-in library with extra config text; live: images drawn as each gait
 * finishes. Returns the images drawn, or -1. */
static int plots_run(const char *extra, int live, double *wall, double *tail, double *cpu)
{
    size_t n_extra = strlen(extra), n = dsg_builtin_paper_yaml_len;
    char *text = malloc(n + n_extra + 1);
    dsg_config cfg;
    char err[1024], dir[] = "/tmp/gd-bench-plots-XXXXXX";
    if (!text)
        return -1;
    memcpy(text, dsg_builtin_paper_yaml, n);
    memcpy(text + n, extra, n_extra + 1);
    int st = dsg_config_load_data(text, n + n_extra, "bench", &cfg, err, sizeof err);
    free(text);
    if (st || !mkdtemp(dir)) {
        fprintf(stderr, "bench: %s\n", st ? err : "no temporary directory");
        if (!st)
            dsg_config_free(&cfg);
        return -1;
    }
    dsg_row *rows = calloc((size_t)cfg.n_gaits, sizeof *rows);
    int *done = calloc((size_t)cfg.n_gaits, sizeof *done);
    double t0 = plots_wall_s(), c0 = plots_cpu_s();
    for (int i = 0; rows && done && i < cfg.n_gaits; i++)
        dsg_analyze_gait(&cfg, i, &rows[i]);
    dsg_run_options ro = dsg_run_options_default();
    dsg_plotter p = {0};
    if (live && dsg_plot_begin(&p, dir, &cfg) == 0) {
        ro.on_gait = dsg_plot_on_gait;
        ro.on_gait_ctx = &p;
    }
    int images = -1;
    if (rows && done && dsg_run_library(&cfg, dir, &ro, rows, done, err, sizeof err) >= 0) {
        double t1 = plots_wall_s();
        if (dsg_finish_library(dir, &cfg, rows, done, live ? &p : NULL, 1, NULL, stderr, err,
                               sizeof err) == 0) {
            *wall = plots_wall_s() - t0;
            *tail = plots_wall_s() - t1;
            *cpu = plots_cpu_s() - c0;
            images = 0;
            for (int i = 0; i < cfg.n_gaits; i++)
                for (int k = 0; k < dsg_n_gait_outputs; k++)
                    images += dsg_output_is_image(k) && dsg_output_present(&rows[i], k, 1);
        }
    }
    if (images < 0)
        fprintf(stderr, "bench: %s\n", err);
    dsg_plot_abort(&p);
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0)
        fprintf(stderr, "bench: could not remove %s\n", dir);
    free(rows);
    free(done);
    dsg_config_free(&cfg);
    return images;
}

static int bench_plots(void)
{
    printf("\n| plots: built-in library, --jobs 1         | gait images | wall s | after last "
           "gait s | CPU s |\n");
    printf("|-------------------------------------------|-------------|--------|------------"
           "-------|-------|\n");
    static const struct {
        const char *label, *extra;
        int live;
    } runs[] = {{"every stage, drawn after the last gait", "", 0},
                {"every stage, each gait's as it finishes", "", 1},
                {"no animations, drawn after the last gait", "animation: { cycles: 0 }\n", 0},
                {"no animations, each gait's as it finishes", "animation: { cycles: 0 }\n", 1}};
    int st = 0;
    for (size_t k = 0; k < sizeof runs / sizeof runs[0]; k++) {
        double wall = 0, tail = 0, cpu = 0;
        int images = plots_run(runs[k].extra, runs[k].live, &wall, &tail, &cpu);
        if (images < 0) {
            st = -1;
            continue;
        }
        printf("| %-41s | %11d | %6.2f | %17.2f | %5.2f |\n", runs[k].label, images, wall, tail,
               cpu);
    }
    return st;
}

/* The Floquet stage of every gait of cfg (dsg_floquet_gait: its three orbits by Newton and
 * their monodromies): median CPU ms of 3 runs, and per cycle the monodromies evaluated,
 * their CVODES steps and the Newton iterations. */
static int bench_floquet_stage(const dsg_config *cfg)
{
    printf("\n| gait       | Floquet stage CPU ms | ff: monodromies, steps, it | nl | track |\n");
    printf("|------------|----------------------|----------------------------|----|-------|\n");
    double total = 0.0;
    for (int gi = 0; gi < cfg->n_gaits; gi++) {
        dsg_row row;
        ocp_result opt;
        char err[256];
        if (dsg_analyze_gait(cfg, gi, &row))
            return -1;
        ocp_problem prob = dsg_ocp_problem(cfg, gi, &row);
        if (ocp_solve(&prob, &cfg->ocp, NULL, &opt, err, sizeof err))
            return -1;
        dsg_job job = dsg_job_of(cfg, gi);
        dsg_natural_gait(&job, &row);
        double ms[3];
        dsg_floquet fl;
        for (int r = 0; r < 3; r++) {
            double t0 = cpu_ms();
            int st = dsg_floquet_gait(&job, &opt, &row, &fl);
            ms[r] = cpu_ms() - t0;
            if (r < 2)
                dsg_floquet_free(&fl);
            if (st) {
                ocp_result_free(&opt);
                return -1;
            }
        }
        double m = median3(ms[0], ms[1], ms[2]);
        total += m;
        printf("| %-10s | %20.1f |", cfg->gaits[gi].name, m);
        for (int k = 0; k < DSG_FLOQUET_CYCLES; k++) {
            const dyn_floquet *c = &fl.cycle[k];
            printf(" %d, %ld, %d |", c->monodromies, c->steps, c->newton_iterations);
        }
        printf("\n");
        dsg_floquet_free(&fl);
        ocp_result_free(&opt);
    }
    printf("| all        | %20.1f |\n", total);
    return 0;
}

/* The runtime table: ns per gaitctl_step of each gait against the continuous loop. */
static int bench_runtime_rows(const dsg_config *cfg, const int *gaits, dsg_row *rows)
{
    printf("\n| gait       |     steps | ns per step  | continuous feedback+osc. ns | ratio |\n");
    printf("|------------|-----------|--------------|-----------------------------|-------|\n");
    int st = 0;
    for (int k = 0; k < 2; k++)
        st |= bench_runtime(cfg, gaits[k], &rows[k]);
    return st;
}

int main(int argc, char **argv)
{
    if (argc > 1 && strcmp(argv[1], "rss-child") == 0)
        return rss_child(argc, argv);
    /* The wrapper runs in gnuplot's directory: this program by its absolute path. */
    char self[4096];
    ssize_t len = readlink("/proc/self/exe", self, sizeof self - 1);
    if (len <= 0)
        return 2;
    self[len] = '\0';
    if (argc > 1 && strcmp(argv[1], "memory") == 0)
        return bench_memory(self) ? 1 : 0;
    if (argc > 1 && strcmp(argv[1], "plots") == 0)
        return bench_plots() ? 1 : 0;
    if (argc > 1 && strcmp(argv[1], "run") == 0)
        return bench_run(argc - 1, argv + 1);
    if (argc > 1 && strcmp(argv[1], "actuation") == 0)
        return bench_actuation() ? 1 : 0;
    dsg_config cfg;
    char err[512];
    if (dsg_config_load_data(dsg_builtin_paper_yaml, dsg_builtin_paper_yaml_len, "built-in", &cfg,
                             err, sizeof err)) {
        fprintf(stderr, "bench: %s\n", err);
        return 2;
    }
    int gaits[2] = {0, 1}; /* walk_F100, jog_F100 */
    dsg_row rows[2];
    for (int k = 0; k < 2; k++)
        dsg_analyze_gait(&cfg, gaits[k], &rows[k]);
    int st = 0, only_sim = argc > 1 && strcmp(argv[1], "sim") == 0;
    if (argc > 1 && strcmp(argv[1], "runtime") == 0) {
        st = bench_runtime_rows(&cfg, gaits, rows) | bench_margins();
        dsg_config_free(&cfg);
        return st ? 1 : 0;
    }
    if (argc > 1 && strcmp(argv[1], "floquet") == 0) {
        st |= bench_floquet_stage(&cfg);
        goto monodromy;
    }
    if (argc > 1 && strcmp(argv[1], "resonance") == 0) {
        st = bench_resonance(&cfg, gaits[0], &rows[0]) |
             bench_point_floors(&cfg, gaits[0], &rows[0]) | bench_resonance_library(&cfg);
        dsg_config_free(&cfg);
        return st ? 1 : 0;
    }
    if (only_sim)
        goto sim;
    printf("| gait       | hessian        |     N | it per stage |  it   | median ms | ms / it |"
           "    objective |     T_opt | stat |\n");
    printf("|------------|----------------|-------|--------------|-------|-----------|---------|"
           "--------------|-----------|------|\n");
    static const int Ns[] = {25, 50, 100, 200, 400, 800};
    for (int k = 0; k < 2; k++) {
        for (size_t i = 0; i < sizeof Ns / sizeof Ns[0]; i++) {
            ocp_options o = cfg.ocp;
            o.intervals = Ns[i];
            st |= bench_one(&cfg, gaits[k], &rows[k], o, "exact");
        }
    }
    for (int k = 0; k < 2; k++) {
        ocp_options o = cfg.ocp;
        o.intervals = 100;
        o.coarse_intervals = 0;
        st |= bench_one(&cfg, gaits[k], &rows[k], o, "exact, 1 mesh");
    }
    for (int k = 0; k < 2; k++) {
        ocp_options o = cfg.ocp;
        o.intervals = 100;
        o.hessian = OCP_HESSIAN_LIMITED_MEMORY;
        st |= bench_one(&cfg, gaits[k], &rows[k], o, "limited-memory");
    }
    st |= bench_actuation();
sim:
    printf(
        "\n| gait       | simulation       | integrator             | cycles |   CPU ms | cycles/s "
        "| ratio  | RHS/cycle | steps/cyc | rej/cyc | ev/cyc  | ns/RHS |\n");
    printf("|------------|------------------|------------------------|--------|----------|---------"
           "-|--------|-----------|-----------|---------|---------|--------|\n");
    for (int k = 0; k < 2; k++)
        st |= bench_sim(&cfg, gaits[k], &rows[k]);
    if (only_sim) {
        dsg_config_free(&cfg);
        return st ? 1 : 0;
    }
    st |= bench_sweeps();
    st |= bench_resonance(&cfg, gaits[0], &rows[0]);
    st |= bench_point_floors(&cfg, gaits[0], &rows[0]);
    st |= bench_resonance_library(&cfg);
    st |= bench_design(&cfg, gaits, rows);
    st |= bench_floquet_stage(&cfg);
    st |= bench_runtime_rows(&cfg, gaits, rows) | bench_margins();
monodromy:
    printf("\n| gait       | cycle |  n | sensitivities CPU ms | central FD CPU ms | max |dM|/|M| "
           "|\n");
    printf("|------------|-------|----|----------------------|-------------------|-----------|\n");
    for (int k = 0; k < 2; k++)
        st |= bench_monodromy(&cfg, gaits[k], &rows[k]);
    if (argc > 1 && strcmp(argv[1], "floquet") == 0) {
        dsg_config_free(&cfg);
        return st ? 1 : 0;
    }
    st |= bench_memory(self);
    st |= bench_plots();
    dsg_config_free(&cfg);
    return st ? 1 : 0;
}
