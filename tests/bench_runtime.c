/* The runtime controller's cost: ns per gaitctl_step on a stream of 1 kHz samples of a
 * slightly detuned gait, against the continuous loop's feedback and oscillator evaluated
 * at the same states (what one right-hand side of the closed loop costs the controller). */
#include "bench_runtime.h"

#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "dsg_optimise.h"
#include "dsg_reference.h"
#include "dsg_track.h"
#include "gaitctl.h"

enum { STREAM = 1000, REPEAT = 2000 };

static double cpu_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int bench_runtime(const dsg_config *cfg, int gi, dsg_row *row)
{
    ocp_result res;
    char err[256];
    dsg_job job = dsg_job_of(cfg, gi);
    if (dsg_optimise_gait(&job, NULL, row, &res))
        return 1;
    dsg_reference ref;
    if (dsg_reference_init(&ref, &res, err, sizeof err)) {
        ocp_result_free(&res);
        return 1;
    }
    dyn_tracker tr;
    dsg_tracker(job.gait, job.control, row, &ref, &tr);
    struct gaitctl_gait g;
    dsg_track_runtime_gait(&tr, &ref, &g);
    static double x[STREAM][4];
    double w = 0.97 * res.omega_opt, alpha = cfg->gaits[gi].contact.alpha;
    for (int k = 0; k < STREAM; k++) {
        double t = 1e-3 * k;
        x[k][0] = alpha * cos(w * t);
        x[k][1] = -x[k][0];
        x[k][2] = -alpha * w * sin(w * t);
        x[k][3] = -x[k][2];
    }
    struct gaitctl c;
    gaitctl_init(&c, &g);
    double u[2], sink = 0.0, t0 = cpu_s();
    for (int r = 0; r < REPEAT; r++)
        for (int k = 0; k < STREAM; k++) {
            gaitctl_step(&c, 1e-3, x[k], x[k] + 2, u);
            sink += u[0];
        }
    double ns_step = 1e9 * (cpu_s() - t0) / ((double)REPEAT * STREAM);
    dyn_track_loop loop;
    dyn_sim_setup s;
    dyn_track_setup(&tr, &cfg->gaits[gi].model, &cfg->gaits[gi].contact, &loop, &s);
    double du_dx[2][4], dxc[2];
    t0 = cpu_s();
    for (int r = 0; r < REPEAT; r++)
        for (int k = 0; k < STREAM; k++) {
            double xc[2] = {w * 1e-3 * k, w};
            s.feedback(s.feedback_ctx, 0.0, x[k], xc, u, du_dx, NULL);
            s.ctrl(s.feedback_ctx, 0.0, x[k], xc, dxc, NULL);
            sink += u[0] + dxc[1];
        }
    double ns_cont = 1e9 * (cpu_s() - t0) / ((double)REPEAT * STREAM);
    printf("| %-10s | %9d | %12.1f | %28.1f | %5.2f |%s\n", cfg->gaits[gi].name, REPEAT * STREAM,
           ns_step, ns_cont, ns_step / ns_cont, sink == 0.0 ? " " : "");
    dsg_reference_free(&ref);
    ocp_result_free(&res);
    return 0;
}

/* CPU s of `gaitdesign run CONFIG --quiet` and its children (NAN when it fails). */
static double run_cpu(const char *config, const char *out)
{
    pid_t pid = fork();
    if (pid == 0) {
        int devnull = open("/dev/null", O_WRONLY);
        dup2(devnull, 1);
        dup2(devnull, 2);
        execl(GD_GAITDESIGN, "gaitdesign", "run", config, "--out", out, "--quiet", (char *)NULL);
        _exit(127);
    }
    int status = 0;
    struct rusage ru;
    if (pid < 0 || wait4(pid, &status, 0, &ru) != pid || !WIFEXITED(status) ||
        WEXITSTATUS(status) != 0)
        return NAN;
    /* wait4 reports the child and every descendant it waited for (workers, gnuplot). */
    return (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec +
           (double)ru.ru_stime.tv_sec + 1e-6 * (double)ru.ru_stime.tv_usec;
}

int bench_margins(void)
{
    char dir[] = "/tmp/gd_bench_margins_XXXXXX";
    if (!mkdtemp(dir))
        return 1;
    char on[600], off[600], out[600];
    snprintf(on, sizeof on, "%s/on.yaml", dir);
    snprintf(off, sizeof off, "%s/off.yaml", dir);
    snprintf(out, sizeof out, "%s/out", dir);
    FILE *a = fopen(on, "w"), *b = fopen(off, "w");
    if (!a || !b) {
        if (a)
            fclose(a);
        if (b)
            fclose(b);
        return 1;
    }
    fwrite(dsg_builtin_paper_yaml, 1, dsg_builtin_paper_yaml_len, a);
    fwrite(dsg_builtin_paper_yaml, 1, dsg_builtin_paper_yaml_len, b);
    fputs("analysis: { margins: false }\n", b);
    fclose(a);
    fclose(b);
    double best_on = INFINITY, best_off = INFINITY;
    for (int k = 0; k < 3; k++) {
        best_on = fmin(best_on, run_cpu(on, out));
        best_off = fmin(best_off, run_cpu(off, out));
    }
    printf("\n| built-in library, run --quiet, CPU of the run and its children (best of 3) |"
           " s |\n|---|---|\n");
    printf("| margins off | %.2f |\n| margins on (the default) | %.2f |\n", best_off, best_on);
    printf("| the margins' share of the default run | %.1f %% |\n",
           100.0 * (best_on - best_off) / best_on);
    char cmd[700];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    return system(cmd) != 0 || !isfinite(best_on) || !isfinite(best_off);
}
