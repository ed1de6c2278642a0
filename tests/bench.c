/* Benchmark (not part of ctest): `cmake --build build --target bench`.
 * Optimiser: for the nominal walking and jogging gaits, iterations per continuation stage,
 * the median wall time of 5 runs, ms per iteration, the objective and T_opt at each N;
 * then, at N = 100, the first stage on the full mesh instead of the coarse one, and the exact
 * Hessian against limited-memory.
 * Simulation: for the same gaits, the omega_nl simulation (natural-oscillation feedback)
 * and the controller's start scenario: simulated cycles per second of wall time, RHS
 * evaluations, steps and events per cycle.
 * Sweep: a 20-value F_w walking sweep solved cold, and warm-started from each solved
 * neighbour (chains of 5, the default, and one chain of 20): iterations and ms per gait.
 * Resonance: the nominal walking gait's curve (61 points), by continuation in T from the
 * optimum against a cold fixed-period solve at every point: iterations and ms per point. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <time.h>
#include <unistd.h>

#include "dsg_config.h"
#include "dsg_freq.h"
#include "dsg_gait.h"
#include "dsg_optimise.h"
#include "dsg_outputs.h"
#include "dsg_resonance.h"
#include "dsg_run.h"
#include "dyn_natural.h"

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

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return 1e3 * (double)ts.tv_sec + 1e-6 * (double)ts.tv_nsec;
}

static void sim_line(const char *gait, const char *what, double cycles, double ms, long rhs,
                     long steps, long events)
{
    printf("| %-10s | %-23s | %7.1f | %9.2f | %9.0f | %10.1f | %9.1f | %10.2f |\n", gait, what,
           cycles, ms, 1e3 * cycles / ms, rhs / cycles, steps / cycles, events / cycles);
}

/* The simulations of one gait: median of RUNS for the omega_nl one, the controller's
 * start scenario from the pipeline. */
static int bench_sim(const dsg_config *cfg, int gi, dsg_row *row)
{
    const dsg_gait *g = &cfg->gaits[gi];
    double ms[RUNS], w = NAN, a = NAN, spread = NAN;
    dyn_sim_stats st = {0};
    for (int r = 0; r < RUNS; r++) {
        double t0 = now_ms();
        dyn_measure_omega_nl(&g->model, &g->contact, row->mode_ql, row->omega_ql, 10, &w, &a,
                             &spread, &st);
        ms[r] = now_ms() - t0;
    }
    qsort(ms, RUNS, sizeof ms[0], cmp);
    sim_line(g->name, "omega_nl (feedback)", st.t_end * w / (2.0 * M_PI), ms[RUNS / 2],
             st.rhs_evals, st.steps, st.events);
    char dir[] = "/tmp/gd-bench-XXXXXX";
    if (!mkdtemp(dir))
        return -1;
    int failed = dsg_run_gait(cfg, gi, dir, NULL, row, NULL);
    dsg_remove_gait_outputs(dir, g->name);
    rmdir(dir);
    if (failed)
        return -1;
    double cycles = row->track_sim_cycles + 1.0;
    sim_line(g->name, "controller start (40 T)", cycles, row->track_sim_ms, row->track_rhs_evals,
             row->track_steps, row->track_events);
    return 0;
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

/* The resonance curve of gait gi by continuation, then each point solved cold. */
static int bench_resonance(const dsg_config *cfg, int gi, const dsg_row *row)
{
    enum { P = 61 };
    ocp_problem prob = dsg_ocp_problem(cfg, gi, row);
    ocp_result opt;
    char err[256];
    if (ocp_solve(&prob, &cfg->ocp, NULL, &opt, err, sizeof err)) {
        fprintf(stderr, "bench: %s\n", err);
        return -1;
    }
    double omega[P];
    dsg_resonance_point warm[P];
    dsg_resonance_grid(opt.omega_opt, 0.7, 1.3, P, omega);
    int st =
        dsg_resonance_solve(&prob, &cfg->ocp, &opt, P, omega, warm, 0, NULL, NULL, err, sizeof err);
    int it_w = 0, it_c = 0, ok_w = 0, ok_c = 0;
    double ms_w = 0.0, ms_c = 0.0, diff = 0.0;
    for (int k = 0; k < P && !st; k++) {
        it_w += warm[k].iterations;
        ms_w += warm[k].solve_ms;
        ok_w += strcmp(warm[k].status_text, "ok") == 0;
        ocp_options o = cfg->ocp;
        o.fixed_period = 2.0 * M_PI / omega[k];
        ocp_result res;
        if (ocp_solve(&prob, &o, NULL, &res, err, sizeof err)) {
            st = -1;
            break;
        }
        it_c += res.iterations;
        ms_c += res.solve_ms;
        if (strcmp(res.status_text, "ok") == 0) {
            ok_c++;
            diff = fmax(diff, fabs(res.effort_rms - warm[k].effort_rms) / res.effort_rms);
        }
        ocp_result_free(&res);
    }
    ocp_result_free(&opt);
    if (st)
        return -1;
    char title[64];
    snprintf(title, sizeof title, "resonance curve of %s, %d points", cfg->gaits[gi].name, P);
    printf("\n| %-39s | solved | it / point | ms / point | total ms | max |d effort| / effort |\n",
           title);
    printf(
        "|-----------------------------------------|--------|------------|------------|----------|"
        "------------------------|\n");
    printf("| %-39s | %6d | %10.2f | %10.2f | %8.1f | %22s |\n",
           "continuation in T from the optimum", ok_w, (double)it_w / P, ms_w / P, ms_w, "");
    printf("| %-39s | %6d | %10.2f | %10.2f | %8.1f | %22.2e |\n", "cold fixed-period solve", ok_c,
           (double)it_c / P, ms_c / P, ms_c, diff);
    return 0;
}

int main(void)
{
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
    printf("| gait       | hessian        |     N | it per stage |  it   | median ms | ms / it |"
           "    objective |     T_opt | stat |\n");
    printf("|------------|----------------|-------|--------------|-------|-----------|---------|"
           "--------------|-----------|------|\n");
    static const int Ns[] = {25, 50, 100, 200, 400, 800};
    int st = 0;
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
    printf(
        "\n| gait       | simulation              |  cycles |   wall ms | cycles/s  | RHS/cycle  | "
        "steps/cyc | events/cyc |\n");
    printf("|------------|-------------------------|---------|-----------|-----------|------------|"
           "-----------|------------|\n");
    for (int k = 0; k < 2; k++)
        st |= bench_sim(&cfg, gaits[k], &rows[k]);
    st |= bench_sweeps();
    st |= bench_resonance(&cfg, gaits[0], &rows[0]);
    dsg_config_free(&cfg);
    return st ? 1 : 0;
}
