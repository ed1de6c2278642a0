#include "dsg_run.h"

#include <errno.h>
#include <poll.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "dsg_freq.h"
#include "dsg_gait.h"
#include "dsg_hint.h"
#include "dsg_optimise.h"

dsg_run_options dsg_run_options_default(void)
{
    return (dsg_run_options){.jobs = 1, .warm_sweeps = 1, .chain_length = 5};
}

void dsg_warm_chains(const dsg_config *cfg, int chain_length, int warm, int *from)
{
    for (int i = 0; i < cfg->n_gaits; i++) {
        const dsg_gait *g = &cfg->gaits[i], *p = i ? &cfg->gaits[i - 1] : NULL;
        int next = p && p->entry == g->entry && p->sweep_index + 1 == g->sweep_index;
        from[i] =
            warm && next && chain_length > 1 && g->sweep_index % chain_length != 0 ? i - 1 : -1;
    }
}

int dsg_optimise_chains(const dsg_config *cfg, int chain_length, int warm, double *T,
                        double *effort, double *ms)
{
    int *from = malloc((size_t)(cfg->n_gaits ? cfg->n_gaits : 1) * sizeof *from);
    if (!from)
        return -1;
    dsg_warm_chains(cfg, chain_length, warm, from);
    ocp_warm prev = {0};
    int total = 0;
    for (int i = 0; i < cfg->n_gaits && total >= 0; i++) {
        dsg_row row;
        ocp_result res;
        char err[256];
        if (dsg_analyze_gait(cfg, i, &row)) {
            total = -1;
            break;
        }
        ocp_problem prob = dsg_ocp_problem(cfg, i, &row);
        if (ocp_solve(&prob, &cfg->ocp, from[i] >= 0 ? &prev : NULL, &res, err, sizeof err)) {
            total = -1;
            break;
        }
        T[i] = res.T_opt;
        effort[i] = res.effort_rms;
        *ms += res.solve_ms;
        total = dsg_status_of_solve(&res) == DSG_STATUS_OK && ocp_warm_copy(&prev, &res.warm) == 0
                    ? total + res.iterations
                    : -1;
        ocp_result_free(&res);
    }
    ocp_warm_free(&prev);
    free(from);
    return total;
}

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return 1e3 * (double)ts.tv_sec + 1e-6 * (double)ts.tv_nsec;
}

static void progress_line(const dsg_run_options *o, const dsg_config *cfg, int i, int n_done,
                          int total, const dsg_row *r)
{
    if (!o->progress)
        return;
    char text[sizeof r->track_status + 8];
    fprintf(o->progress, "[%d/%d] %-24s %-36s omega_opt %9.5f rad/s %5d it %9.1f ms\n", n_done,
            total, cfg->gaits[i].name, dsg_row_outcome(r, text, sizeof text), r->omega_opt,
            r->iterations, r->wall_ms);
    fflush(o->progress);
}

/* The gaits of one chain, in order; warm starts pass along it. Calls report after each. */
typedef void (*report_fn)(void *ctx, int gait, const dsg_row *row, int failed);

static void run_chain(const dsg_config *cfg, const char *dir, const int *from, int first, int last,
                      dsg_row *rows, volatile sig_atomic_t *stop, report_fn report, void *ctx)
{
    ocp_warm warm = {0};
    int have = 0;
    for (int i = first; i <= last && !(stop && *stop); i++) {
        double t0 = now_ms();
        ocp_warm next = {0};
        int use = from[i] == i - 1 && have;
        int failed = dsg_run_gait(cfg, i, dir, use ? &warm : NULL, &rows[i], &next);
        rows[i].wall_ms = now_ms() - t0;
        ocp_warm_free(&warm);
        warm = next;
        have = next.n > 0;
        report(ctx, i, &rows[i], failed);
    }
    ocp_warm_free(&warm);
}

/* Chains: maximal runs of gaits each warm-started from the one before. */
static int chains_build(const dsg_config *cfg, const int *from, int *start, int *end)
{
    int n = 0;
    for (int i = 0; i < cfg->n_gaits; i++) {
        if (i == 0 || from[i] != i - 1)
            start[n++] = i;
        end[n - 1] = i;
    }
    return n;
}

int dsg_shard_of_gaits(const dsg_config *cfg, const dsg_run_options *o, int n_shards, int *shard)
{
    int n = cfg->n_gaits;
    int *from = malloc((size_t)(n ? n : 1) * sizeof *from);
    int *load = calloc((size_t)(n_shards > 1 ? n_shards : 1), sizeof *load);
    if (!from || !load) {
        free(from);
        free(load);
        return -1;
    }
    dsg_warm_chains(cfg, o->chain_length, o->warm_sweeps, from);
    /* Each chain, in order, to the part with the fewest gaits so far (the first of equals):
     * balanced, and fixed by the config alone. */
    for (int i = 0; i < n;) {
        int len = 1;
        while (i + len < n && from[i + len] == i + len - 1)
            len++;
        int best = 0;
        for (int k = 1; k < n_shards; k++)
            if (load[k] < load[best])
                best = k;
        load[best] += len;
        for (int j = i; j < i + len; j++)
            shard[j] = best;
        i += len;
    }
    free(from);
    free(load);
    return 0;
}

typedef struct {
    const dsg_run_options *o;
    const dsg_config *cfg;
    int *done, n_done, failed, total;
} local_ctx;

static void note_failed(const dsg_run_options *o, int gait, int failed)
{
    if (o->gait_failed && failed)
        o->gait_failed[gait] = 1;
}

static void local_report(void *ctx, int gait, const dsg_row *row, int failed)
{
    local_ctx *c = ctx;
    /* A gait that ends after the stop signal was cut short. */
    c->done[gait] = !(c->o->interrupted && *c->o->interrupted);
    c->failed += failed;
    note_failed(c->o, gait, failed);
    progress_line(c->o, c->cfg, gait, ++c->n_done, c->total, row);
    if (c->o->on_gait && c->done[gait])
        c->o->on_gait(c->o->on_gait_ctx, gait, row);
}

/* ---- Worker processes: the parent hands out chains, a worker sends back each row. ---- */

typedef struct {
    int gait, failed;
    dsg_row row;
} row_msg;

typedef struct {
    int fd;
} worker_ctx;

static int write_all(int fd, const void *buf, size_t n)
{
    const char *p = buf;
    while (n) {
        ssize_t w = write(fd, p, n);
        if (w < 0 && errno == EINTR)
            continue;
        if (w <= 0)
            return -1;
        p += w;
        n -= (size_t)w;
    }
    return 0;
}

/* Reads n bytes: 1 done, 0 end of file, -1 error. */
static int read_all(int fd, void *buf, size_t n)
{
    char *p = buf;
    size_t got = 0;
    while (got < n) {
        ssize_t r = read(fd, p + got, n - got);
        if (r < 0 && errno == EINTR)
            continue;
        if (r <= 0)
            return r == 0 && got == 0 ? 0 : -1;
        got += (size_t)r;
    }
    return 1;
}

/* A worker is a process of its own: it ends with _exit (no atexit handlers or stdio
 * buffers of the parent run twice), and when its parent has gone there is nobody to
 * report to. */
static void worker_report(void *ctx, int gait, const dsg_row *row, int failed)
{
    worker_ctx *w = ctx;
    row_msg m = {.gait = gait, .failed = failed, .row = *row};
    if (write_all(w->fd, &m, sizeof m))
        _exit(3);
}

static void worker_main(const dsg_config *cfg, const char *dir, const int *from, const int *start,
                        const int *end, dsg_row *rows, int cmd_fd, int res_fd,
                        volatile sig_atomic_t *stop)
{
    worker_ctx w = {.fd = res_fd};
    int chain;
    while (!(stop && *stop) && read_all(cmd_fd, &chain, sizeof chain) == 1 && chain >= 0)
        run_chain(cfg, dir, from, start[chain], end[chain], rows, stop, worker_report, &w);
    _exit(0);
}

typedef struct {
    pid_t pid;
    int cmd, res;  /* parent's ends */
    int chain;     /* chain being run, -1 idle */
    int remaining; /* gaits of that chain still to come */
} worker;

static int run_workers(const dsg_config *cfg, const char *dir, const dsg_run_options *o,
                       const int *from, const int *start, const int *end, int n_chains, int total,
                       dsg_row *rows, int *done, char *err, size_t errlen)
{
    int nw = o->jobs < n_chains ? o->jobs : n_chains;
    worker *w = calloc((size_t)nw, sizeof *w);
    struct pollfd *pf = calloc((size_t)nw, sizeof *pf);
    if (!w || !pf) {
        free(w);
        free(pf);
        snprintf(err, errlen, "out of memory for %d workers", nw);
        return -1;
    }
    fflush(NULL);
    pid_t parent = getpid();
    int started = 0;
    for (; started < nw; started++) {
        int c[2], r[2];
        if (pipe(c))
            break;
        if (pipe(r)) {
            close(c[0]);
            close(c[1]);
            break;
        }
        pid_t pid = fork();
        if (pid < 0) {
            close(c[0]);
            close(c[1]);
            close(r[0]);
            close(r[1]);
            break;
        }
        if (pid == 0) {
            /* A worker ends with its parent, however the parent ends. */
            if (prctl(PR_SET_PDEATHSIG, SIGTERM) != 0 || getppid() != parent)
                _exit(3);
            close(c[1]);
            close(r[0]);
            for (int k = 0; k < started; k++) {
                close(w[k].cmd);
                close(w[k].res);
            }
            worker_main(cfg, dir, from, start, end, rows, c[0], r[1], o->interrupted);
        }
        close(c[0]);
        close(r[1]);
        w[started] = (worker){.pid = pid, .cmd = c[1], .res = r[0], .chain = -1};
    }
    if (started == 0) {
        free(w);
        free(pf);
        snprintf(err, errlen, "cannot start worker processes: %s", strerror(errno));
        return -1;
    }
    nw = started;
    int next = 0, n_done = 0, failed = 0, alive = nw, told = 0;
    for (int k = 0; k < nw; k++) {
        if (next < n_chains && write_all(w[k].cmd, &next, sizeof next) == 0) {
            w[k].chain = next;
            w[k].remaining = end[next] - start[next] + 1;
            next++;
        }
    }
    while (alive > 0) {
        /* A signal to this process alone (kill, timeout) stops the workers too. */
        if (!told && o->interrupted && *o->interrupted) {
            for (int k = 0; k < nw; k++)
                kill(w[k].pid, SIGTERM);
            told = 1;
        }
        for (int k = 0; k < nw; k++)
            pf[k] = (struct pollfd){.fd = w[k].res, .events = POLLIN};
        if (poll(pf, (nfds_t)nw, 250) < 0) {
            if (errno == EINTR)
                continue;
            break;
        }
        for (int k = 0; k < nw; k++) {
            if (w[k].res < 0 || !(pf[k].revents & (POLLIN | POLLHUP | POLLERR)))
                continue;
            row_msg m;
            int got = read_all(w[k].res, &m, sizeof m);
            if (got == 1 && m.gait >= 0 && m.gait < cfg->n_gaits) {
                rows[m.gait] = m.row;
                done[m.gait] = !(o->interrupted && *o->interrupted);
                failed += m.failed;
                note_failed(o, m.gait, m.failed);
                progress_line(o, cfg, m.gait, ++n_done, total, &m.row);
                if (o->on_gait && done[m.gait])
                    o->on_gait(o->on_gait_ctx, m.gait, &rows[m.gait]);
                if (--w[k].remaining > 0)
                    continue;
                int cmd = -1;
                if (next < n_chains && !(o->interrupted && *o->interrupted)) {
                    cmd = next;
                    w[k].chain = next;
                    w[k].remaining = end[next] - start[next] + 1;
                    next++;
                } else {
                    w[k].chain = -1;
                }
                if (write_all(w[k].cmd, &cmd, sizeof cmd) == 0)
                    continue;
            }
            /* The worker is gone: a crash mid-chain fails the gait it was running; the
             * rest of its chain never ran (marked with the chains never handed out). */
            if (w[k].chain >= 0 && !(o->interrupted && *o->interrupted)) {
                int i = end[w[k].chain] - w[k].remaining + 1;
                dsg_row_set_status(&rows[i], DSG_STATUS_WORKER_CRASHED, NULL);
                dsg_row_hint(cfg, i, NULL, &rows[i]);
                done[i] = 1;
                failed++;
                note_failed(o, i, 1);
                progress_line(o, cfg, i, ++n_done, total, &rows[i]);
            }
            close(w[k].res);
            close(w[k].cmd);
            w[k].res = w[k].cmd = -1;
            alive--;
        }
        /* pollfd with fd -1 is ignored by poll. */
    }
    for (int k = 0; k < nw; k++) {
        if (w[k].cmd >= 0)
            close(w[k].cmd);
        if (w[k].res >= 0)
            close(w[k].res);
        while (waitpid(w[k].pid, NULL, 0) < 0 && errno == EINTR)
            ;
    }
    free(w);
    free(pf);
    return failed;
}

/* After the workers: a gait of the run's chains without a row never ran (its worker died
 * before it, or every worker did); it is a failed row "not_run", never "ok". Not after a
 * stop signal (nothing is published then). Returns how many. */
static int mark_not_run(const dsg_run_options *o, const int *start, const int *end, int n_chains,
                        dsg_row *rows, int *done)
{
    if (o->interrupted && *o->interrupted)
        return 0;
    int n = 0;
    for (int k = 0; k < n_chains; k++)
        for (int i = start[k]; i <= end[k]; i++) {
            if (done[i])
                continue;
            dsg_row_set_status(&rows[i], DSG_STATUS_NOT_RUN, NULL);
            done[i] = 1;
            note_failed(o, i, 1);
            n++;
        }
    return n;
}

int dsg_run_library(const dsg_config *cfg, const char *dir, const dsg_run_options *o, dsg_row *rows,
                    int *done, char *err, size_t errlen)
{
    int n = cfg->n_gaits, failed = 0;
    int *from = malloc((size_t)(n ? n : 1) * sizeof *from);
    int *start = malloc((size_t)(n ? n : 1) * sizeof *start);
    int *end = malloc((size_t)(n ? n : 1) * sizeof *end);
    if (!from || !start || !end) {
        free(from);
        free(start);
        free(end);
        snprintf(err, errlen, "out of memory for %d gaits", n);
        return -1;
    }
    memset(done, 0, (size_t)n * sizeof *done);
    dsg_warm_chains(cfg, o->chain_length, o->warm_sweeps, from);
    int n_chains = chains_build(cfg, from, start, end);
    /* A shard keeps its chains (dsg_shard_of_gaits). */
    int *part = o->n_shards > 1 ? malloc((size_t)(n ? n : 1) * sizeof *part) : NULL;
    if (o->n_shards > 1 && (!part || dsg_shard_of_gaits(cfg, o, o->n_shards, part))) {
        free(part);
        free(from);
        free(start);
        free(end);
        snprintf(err, errlen, "out of memory for %d gaits", n);
        return -1;
    }
    int kept = 0, total = 0;
    for (int k = 0; k < n_chains; k++) {
        if (part && part[start[k]] != o->shard)
            continue;
        start[kept] = start[k];
        end[kept] = end[k];
        total += end[k] - start[k] + 1;
        kept++;
    }
    free(part);
    n_chains = kept;
    if (o->jobs > 1 && n_chains > 1) {
        failed =
            run_workers(cfg, dir, o, from, start, end, n_chains, total, rows, done, err, errlen);
        if (failed >= 0)
            failed += mark_not_run(o, start, end, n_chains, rows, done);
    } else {
        local_ctx c = {.o = o, .cfg = cfg, .done = done, .total = total};
        for (int k = 0; k < n_chains && !(o->interrupted && *o->interrupted); k++)
            run_chain(cfg, dir, from, start[k], end[k], rows, o->interrupted, local_report, &c);
        failed = c.failed;
    }
    free(from);
    free(start);
    free(end);
    return failed;
}
