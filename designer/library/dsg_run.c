#include "dsg_run.h"

#include <errno.h>
#include <poll.h>
#include <pthread.h>
#include <signal.h>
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

static void run_chain(const dsg_config *cfg, const char *dir, const dsg_run_options *o,
                      const int *from, int first, int last, dsg_row *rows, report_fn report,
                      void *ctx)
{
    volatile sig_atomic_t *stop = o->interrupted;
    ocp_warm warm = {0};
    int have = 0;
    for (int i = first; i <= last && !(stop && *stop); i++) {
        double t0 = now_ms();
        ocp_warm next = {0};
        int use = from[i] == i - 1 && have;
        int failed = dsg_run_gait(cfg, i, dir, o->sinks ? &o->sinks[i] : NULL, use ? &warm : NULL,
                                  &rows[i], &next);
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
    dsg_sink *sinks; /* the gaits' files in memory, sent after their rows, or NULL */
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

/* A gait's files in memory after its row: their count, then each one's name and data
 * lengths and bytes. */
static int send_sink(int fd, const dsg_sink *s)
{
    int n = s ? s->n : 0;
    if (write_all(fd, &n, sizeof n))
        return -1;
    for (int k = 0; k < n; k++) {
        const dsg_blob *b = &s->blobs[k];
        size_t len[2] = {strlen(b->name), b->len};
        if (write_all(fd, len, sizeof len) || write_all(fd, b->name, len[0]) ||
            write_all(fd, b->data, len[1]))
            return -1;
    }
    return 0;
}

static int receive_blob(int fd, dsg_sink *s)
{
    size_t len[2];
    if (read_all(fd, len, sizeof len) != 1 || len[0] == 0 || len[0] > 4096 ||
        len[1] > ((size_t)1 << 32))
        return -1;
    char *name = malloc(len[0] + 1), *data = malloc(len[1] + 1);
    int ok = name && data && read_all(fd, name, len[0]) == 1 &&
             (len[1] == 0 || read_all(fd, data, len[1]) == 1);
    if (ok) {
        name[len[0]] = data[len[1]] = '\0';
        ok = dsg_sink_take(s, name, data, len[1]) == 0;
        data = NULL;
    }
    free(name);
    free(data);
    return ok ? 0 : -1;
}

/* Reads what send_sink sent into s (NULL: read and dropped), whole or not at all (a worker
 * that dies midway leaves its gait no table). Returns 0, or -1. */
static int receive_sink(int fd, dsg_sink *s)
{
    int n;
    if (read_all(fd, &n, sizeof n) != 1 || n < 0 || n > 4096)
        return -1;
    dsg_sink got = {0};
    for (int k = 0; k < n; k++)
        if (receive_blob(fd, &got)) {
            dsg_sink_free(&got);
            return -1;
        }
    if (s) {
        dsg_sink_free(s);
        *s = got;
    } else {
        dsg_sink_free(&got);
    }
    return 0;
}

/* A worker is a process of its own: it ends with _exit (no atexit handlers or stdio
 * buffers of the parent run twice), and when its parent has gone there is nobody to
 * report to. */
static void worker_report(void *ctx, int gait, const dsg_row *row, int failed)
{
    worker_ctx *w = ctx;
    row_msg m = {.gait = gait, .failed = failed, .row = *row};
    if (write_all(w->fd, &m, sizeof m) || send_sink(w->fd, w->sinks ? &w->sinks[gait] : NULL))
        _exit(3);
    if (w->sinks)
        dsg_sink_free(&w->sinks[gait]);
}

static void worker_main(const dsg_config *cfg, const char *dir, const dsg_run_options *o,
                        const int *from, const int *start, const int *end, dsg_row *rows,
                        int cmd_fd, int res_fd)
{
    worker_ctx w = {.fd = res_fd, .sinks = o->sinks};
    int chain;
    while (!(o->interrupted && *o->interrupted) && read_all(cmd_fd, &chain, sizeof chain) == 1 &&
           chain >= 0)
        run_chain(cfg, dir, o, from, start[chain], end[chain], rows, worker_report, &w);
    _exit(0);
}

typedef struct {
    pid_t pid;
    int cmd, res;  /* parent's ends */
    int chain;     /* chain being run, -1 idle */
    int remaining; /* gaits of that chain still to come */
} worker;

/* The worker pool's state in the parent. */
typedef struct {
    const dsg_config *cfg;
    const dsg_run_options *o;
    const int *start, *end;
    int n_chains, total;
    dsg_row *rows;
    int *done;
    worker *w;
    int nw;
    int next, n_done, failed;
} pool;

/* Forks up to nw workers; returns how many started. */
static int start_workers(pool *p, const char *dir, const int *from)
{
    fflush(NULL);
    pid_t parent = getpid();
    int started = 0;
    for (; started < p->nw; started++) {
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
            /* A worker ends with its parent, however the parent ends, and at the pool's
             * SIGTERM whatever the host program did with the signal. */
            if (prctl(PR_SET_PDEATHSIG, SIGTERM) != 0 || getppid() != parent)
                _exit(3);
            signal(SIGTERM, SIG_DFL);
            sigset_t term;
            sigemptyset(&term);
            sigaddset(&term, SIGTERM);
            pthread_sigmask(SIG_UNBLOCK, &term, NULL);
            close(c[1]);
            close(r[0]);
            for (int k = 0; k < started; k++) {
                close(p->w[k].cmd);
                close(p->w[k].res);
            }
            worker_main(p->cfg, dir, p->o, from, p->start, p->end, p->rows, c[0], r[1]);
        }
        close(c[0]);
        close(r[1]);
        p->w[started] = (worker){.pid = pid, .cmd = c[1], .res = r[0], .chain = -1};
    }
    return started;
}

static int stopping(const pool *p)
{
    return p->o->interrupted && *p->o->interrupted;
}

/* Hands worker k the next chain (-1: none left, it ends). Returns 0, or -1 when it is gone. */
static int hand_out(pool *p, int k)
{
    int cmd = -1;
    if (p->next < p->n_chains && !stopping(p)) {
        cmd = p->next++;
        p->w[k].remaining = p->end[cmd] - p->start[cmd] + 1;
    }
    p->w[k].chain = cmd;
    return write_all(p->w[k].cmd, &cmd, sizeof cmd);
}

/* A row from worker k. Returns 0 while the worker works on, -1 when it is gone. */
static int take_row(pool *p, int k)
{
    const dsg_run_options *o = p->o;
    row_msg m;
    if (read_all(p->w[k].res, &m, sizeof m) != 1 || m.gait < 0 || m.gait >= p->cfg->n_gaits ||
        receive_sink(p->w[k].res, o->sinks ? &o->sinks[m.gait] : NULL) != 0)
        return -1;
    p->rows[m.gait] = m.row;
    p->done[m.gait] = !stopping(p);
    p->failed += m.failed;
    note_failed(o, m.gait, m.failed);
    progress_line(o, p->cfg, m.gait, ++p->n_done, p->total, &m.row);
    if (o->on_gait && p->done[m.gait])
        o->on_gait(o->on_gait_ctx, m.gait, &p->rows[m.gait]);
    if (--p->w[k].remaining > 0)
        return 0;
    return hand_out(p, k);
}

/* Worker k is gone: a crash mid-chain fails the gait it was running; the rest of its chain
 * never ran (marked with the chains never handed out). */
static void worker_gone(pool *p, int k)
{
    worker *w = &p->w[k];
    if (w->chain >= 0 && !stopping(p)) {
        int i = p->end[w->chain] - w->remaining + 1;
        dsg_row_set_status(&p->rows[i], DSG_STATUS_WORKER_CRASHED, NULL);
        dsg_row_hint(p->cfg, i, NULL, &p->rows[i]);
        p->done[i] = 1;
        p->failed++;
        note_failed(p->o, i, 1);
        progress_line(p->o, p->cfg, i, ++p->n_done, p->total, &p->rows[i]);
    }
    close(w->res);
    close(w->cmd);
    w->res = w->cmd = -1;
}

/* Rows as they come, until every worker has ended. */
static void collect(pool *p, struct pollfd *pf)
{
    int alive = p->nw, told = 0;
    while (alive > 0) {
        /* A signal to this process alone (kill, timeout) stops the workers too. */
        if (!told && stopping(p)) {
            for (int k = 0; k < p->nw; k++)
                kill(p->w[k].pid, SIGTERM);
            told = 1;
        }
        for (int k = 0; k < p->nw; k++)
            pf[k] = (struct pollfd){.fd = p->w[k].res, .events = POLLIN};
        if (poll(pf, (nfds_t)p->nw, 250) < 0) {
            if (errno == EINTR)
                continue;
            break;
        }
        for (int k = 0; k < p->nw; k++) {
            if (p->w[k].res < 0 || !(pf[k].revents & (POLLIN | POLLHUP | POLLERR)))
                continue;
            if (take_row(p, k) == 0)
                continue;
            worker_gone(p, k);
            alive--;
        }
        /* pollfd with fd -1 is ignored by poll. */
    }
}

/* Takes back a SIGPIPE the pool's writes raised while it was blocked (one that was pending
 * before stays), then restores the mask. */
static void drop_sigpipe(const sigset_t *old_mask)
{
    sigset_t pending, pipe_sig;
    sigemptyset(&pipe_sig);
    sigaddset(&pipe_sig, SIGPIPE);
    if (!sigismember(old_mask, SIGPIPE) && sigpending(&pending) == 0 &&
        sigismember(&pending, SIGPIPE)) {
        struct timespec zero = {0, 0};
        sigtimedwait(&pipe_sig, NULL, &zero);
    }
    pthread_sigmask(SIG_SETMASK, old_mask, NULL);
}

static int run_workers(const dsg_config *cfg, const char *dir, const dsg_run_options *o,
                       const int *from, const int *start, const int *end, int n_chains, int total,
                       dsg_row *rows, int *done, char *err, size_t errlen)
{
    pool p = {.cfg = cfg,
              .o = o,
              .start = start,
              .end = end,
              .n_chains = n_chains,
              .total = total,
              .rows = rows,
              .done = done};
    p.nw = o->jobs < n_chains ? o->jobs : n_chains;
    p.w = calloc((size_t)p.nw, sizeof *p.w);
    struct pollfd *pf = calloc((size_t)p.nw, sizeof *pf);
    if (!p.w || !pf) {
        free(p.w);
        free(pf);
        snprintf(err, errlen, "out of memory for %d workers", p.nw);
        return -1;
    }
    /* A worker gone is an EPIPE on its pipe, never a SIGPIPE to the host program. */
    sigset_t pipe_sig, old_mask;
    sigemptyset(&pipe_sig);
    sigaddset(&pipe_sig, SIGPIPE);
    pthread_sigmask(SIG_BLOCK, &pipe_sig, &old_mask);
    p.nw = start_workers(&p, dir, from);
    if (p.nw == 0) {
        pthread_sigmask(SIG_SETMASK, &old_mask, NULL);
        free(p.w);
        free(pf);
        snprintf(err, errlen, "cannot start worker processes: %s", strerror(errno));
        return -1;
    }
    for (int k = 0; k < p.nw; k++)
        if (p.next < n_chains)
            hand_out(&p, k);
    collect(&p, pf);
    for (int k = 0; k < p.nw; k++) {
        if (p.w[k].cmd >= 0)
            close(p.w[k].cmd);
        if (p.w[k].res >= 0)
            close(p.w[k].res);
        while (waitpid(p.w[k].pid, NULL, 0) < 0 && errno == EINTR)
            ;
    }
    drop_sigpipe(&old_mask);
    free(p.w);
    free(pf);
    return p.failed;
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
            run_chain(cfg, dir, o, from, start[k], end[k], rows, local_report, &c);
        failed = c.failed;
    }
    free(from);
    free(start);
    free(end);
    return failed;
}
