#include "dsg_gp_live.h"

#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

/* 1 when the image at path is whole: a PNG ends with its IEND chunk, a GIF with its
 * trailer byte (gnuplot does not report a write that failed, on a full disk say), any
 * other file is not empty. */
static int image_whole(const char *path)
{
    static const unsigned char iend[12] = {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xae, 0x42, 0x60, 0x82};
    static const unsigned char trailer[1] = {0x3b};
    struct stat sb;
    if (stat(path, &sb) != 0 || sb.st_size <= 0)
        return 0;
    size_t n = strlen(path);
    const unsigned char *end = NULL;
    long len = 0;
    if (n >= 4 && strcmp(path + n - 4, ".png") == 0) {
        end = iend;
        len = (long)sizeof iend;
    } else if (n >= 4 && strcmp(path + n - 4, ".gif") == 0) {
        end = trailer;
        len = (long)sizeof trailer;
    }
    if (!end)
        return 1;
    unsigned char tail[12];
    FILE *f = fopen(path, "rb");
    int ok = f && sb.st_size >= len && fseek(f, -len, SEEK_END) == 0 &&
             fread(tail, 1, (size_t)len, f) == (size_t)len && memcmp(tail, end, (size_t)len) == 0;
    if (f)
        fclose(f);
    return ok;
}

/* gnuplot's first complaint in a log. */
static void first_complaint(const char *path, char *line, size_t len)
{
    FILE *lf = fopen(path, "r");
    line[0] = '\0';
    while (lf && fgets(line, (int)len, lf) && strspn(line, " \t\n^") == strlen(line))
        ;
    if (lf)
        fclose(lf);
    line[strcspn(line, "\n")] = '\0';
}

/* The line a process prints when it has drawn a block. */
static const char ACK[] = "gd-block-drawn";

int dsg_gp_live_begin(dsg_gp_live *g, const char *dir, const char *header)
{
    memset(g, 0, sizeof *g);
    g->bad = -1;
    snprintf(g->dir, sizeof g->dir, "%s", dir);
    snprintf(g->prefix, sizeof g->prefix, ".gd-tmp-%ld-", (long)getpid());
    size_t n = strlen(header) + sizeof g->prefix + 64;
    g->header = strdup(header);
    g->preamble = malloc(n);
    if (!g->header || !g->preamble)
        return -1;
    /* print goes to stdout: the acknowledgements. */
    snprintf(g->preamble, n, "prefix = '%s'\nset print '-'\n", g->prefix);
    return 0;
}

dsg_gp_script *dsg_gp_live_block(dsg_gp_live *g)
{
    if (g->s.f) {
        fclose(g->s.f);
        free(g->block);
    }
    g->block = NULL;
    g->block_len = 0;
    g->s.f = open_memstream(&g->block, &g->block_len);
    /* Every block from the same state, whichever process draws it after whichever. */
    if (g->s.f)
        fprintf(g->s.f, "reset\n%s", g->header);
    return g->s.f ? &g->s : NULL;
}

static int append(dsg_gp_proc *p, const char *text, size_t n)
{
    if (n == 0)
        return 0;
    if (p->out_off == p->out_len)
        p->out_off = p->out_len = 0;
    if (p->out_len + n > p->out_cap) {
        size_t cap = 2 * (p->out_len + n);
        char *q = realloc(p->out, cap);
        if (!q)
            return -1;
        p->out = q;
        p->out_cap = cap;
    }
    memcpy(p->out + p->out_len, text, n);
    p->out_len += n;
    return 0;
}

static void fail(dsg_gp_live *g, int k)
{
    g->failed = 1;
    if (g->bad < 0)
        g->bad = k;
}

/* Starts process n_proc: gnuplot in dir reading the socket, its stdout the
 * acknowledgements, its stderr a log. Returns 0, or -1. */
static int proc_start(dsg_gp_live *g)
{
    int k = g->n_proc, sv[2], ack[2];
    if (k >= DSG_GP_MAX_PROCS || socketpair(AF_UNIX, SOCK_STREAM, 0, sv) != 0)
        return -1;
    if (pipe(ack) != 0) {
        close(sv[0]);
        close(sv[1]);
        return -1;
    }
    char log[128];
    snprintf(log, sizeof log, "%sgnuplot.%d.log", g->prefix, k);
    pid_t parent = getpid();
    pid_t pid = fork();
    if (pid == 0) {
        /* gnuplot ends with gaitdesign, however gaitdesign ends, and holds none of its
         * files (another process's socket, the lock, a worker's pipes). */
        if (prctl(PR_SET_PDEATHSIG, SIGKILL) != 0 || getppid() != parent || chdir(g->dir) != 0)
            _exit(126);
        int fd = open(log, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (fd < 0 || dup2(sv[1], 0) < 0 || dup2(ack[1], 1) < 0 || dup2(fd, 2) < 0)
            _exit(126);
        closefrom(3);
        execlp("gnuplot", "gnuplot", (char *)NULL);
        _exit(127);
    }
    close(sv[1]);
    close(ack[1]);
    if (pid < 0) {
        close(sv[0]);
        close(ack[0]);
        return -1;
    }
    fcntl(ack[0], F_SETFL, O_NONBLOCK);
    dsg_gp_proc *p = &g->proc[k];
    *p = (dsg_gp_proc){.pid = pid, .cmd = sv[0], .ack = ack[0]};
    g->n_proc++;
    return append(p, g->preamble, strlen(g->preamble));
}

/* Counts the blocks process k has drawn; its end of output before we closed its input is a
 * failure. */
static void proc_read(dsg_gp_live *g, int k)
{
    dsg_gp_proc *p = &g->proc[k];
    char buf[256];
    while (p->ack >= 0) {
        ssize_t r = read(p->ack, buf, sizeof buf);
        if (r < 0 && errno == EINTR)
            continue;
        if (r < 0)
            return;
        if (r == 0) {
            close(p->ack);
            p->ack = -1;
            if (p->cmd >= 0)
                fail(g, k);
            return;
        }
        for (ssize_t i = 0; i < r; i++) {
            if (buf[i] != '\n') {
                if (p->ack_n < sizeof p->ack_line - 1)
                    p->ack_line[p->ack_n++] = buf[i];
                continue;
            }
            p->ack_line[p->ack_n] = '\0';
            if (strcmp(p->ack_line, ACK) == 0 && p->in_flight > 0)
                p->in_flight--;
            p->ack_n = 0;
        }
    }
}

static void proc_write(dsg_gp_live *g, int k)
{
    dsg_gp_proc *p = &g->proc[k];
    while (p->cmd >= 0 && p->out_off < p->out_len) {
        ssize_t w =
            send(p->cmd, p->out + p->out_off, p->out_len - p->out_off, MSG_NOSIGNAL | MSG_DONTWAIT);
        if (w > 0) {
            p->out_off += (size_t)w;
        } else if (w < 0 && errno == EINTR) {
            continue;
        } else {
            if (w == 0 || (errno != EAGAIN && errno != EWOULDBLOCK)) {
                p->out_off = p->out_len;
                fail(g, k);
            }
            return;
        }
    }
}

/* The running process with the fewest blocks in hand, or -1. */
static int least_busy(const dsg_gp_live *g)
{
    int best = -1;
    for (int k = 0; k < g->n_proc; k++) {
        const dsg_gp_proc *p = &g->proc[k];
        if (p->cmd >= 0 && p->ack >= 0 && (best < 0 || p->in_flight < g->proc[best].in_flight))
            best = k;
    }
    return best;
}

static void drop_queue(dsg_gp_live *g)
{
    for (int i = 0; i < g->q_n; i++)
        free(g->queue[g->q_head + i]);
    g->q_head = g->q_n = 0;
}

void dsg_gp_live_pump(dsg_gp_live *g, int max_procs, int depth)
{
    max_procs = max_procs > DSG_GP_MAX_PROCS ? DSG_GP_MAX_PROCS : max_procs;
    for (int k = 0; k < g->n_proc; k++) {
        proc_read(g, k);
        proc_write(g, k);
    }
    while (!g->failed && g->q_n > 0) {
        int k = least_busy(g);
        if ((k < 0 || g->proc[k].in_flight > 0) && g->n_proc < max_procs) {
            if (proc_start(g) != 0) {
                fail(g, g->n_proc);
                break;
            }
            k = g->n_proc - 1;
        }
        if (k < 0 || g->proc[k].in_flight >= depth)
            break;
        char *b = g->queue[g->q_head];
        if (append(&g->proc[k], b, strlen(b)) != 0) {
            fail(g, k);
            break;
        }
        free(b);
        g->q_head++;
        g->q_n--;
        g->proc[k].in_flight++;
        proc_write(g, k);
    }
    if (g->failed)
        drop_queue(g);
}

void dsg_gp_live_send(dsg_gp_live *g, int max_procs, int depth)
{
    if (!g->s.f)
        return;
    fprintf(g->s.f, "print '%s'\n", ACK);
    int bad = fclose(g->s.f) != 0 || g->s.out_of_memory || !g->block;
    g->s.f = NULL;
    if (!bad && g->q_head + g->q_n == g->q_cap) {
        if (g->q_head > 0) {
            memmove(g->queue, g->queue + g->q_head, (size_t)g->q_n * sizeof *g->queue);
            g->q_head = 0;
        } else {
            int cap = g->q_cap ? 2 * g->q_cap : 16;
            char **q = realloc(g->queue, (size_t)cap * sizeof *q);
            if (q) {
                g->queue = q;
                g->q_cap = cap;
            }
        }
    }
    if (bad || g->q_head + g->q_n == g->q_cap) {
        free(g->block);
        fail(g, -1);
    } else {
        g->queue[g->q_head + g->q_n++] = g->block;
    }
    g->block = NULL;
    dsg_gp_live_pump(g, max_procs, depth);
}

static int pending(const dsg_gp_live *g)
{
    int n = g->q_n;
    for (int k = 0; k < g->n_proc; k++)
        n += g->proc[k].ack >= 0 &&
             (g->proc[k].in_flight > 0 || g->proc[k].out_off < g->proc[k].out_len);
    return n;
}

/* Ends the processes (killed unless they finished their work) and reaps them; a process
 * that did not exit with 0 fails the drawing. */
static void procs_end(dsg_gp_live *g, int kill_them)
{
    for (int k = 0; k < g->n_proc; k++) {
        dsg_gp_proc *p = &g->proc[k];
        if (kill_them && p->pid > 0)
            kill(p->pid, SIGKILL);
        if (p->cmd >= 0)
            close(p->cmd);
        p->cmd = -1;
    }
    for (int k = 0; k < g->n_proc; k++) {
        dsg_gp_proc *p = &g->proc[k];
        int status = 0;
        if (p->pid > 0) {
            while (waitpid(p->pid, &status, 0) < 0 && errno == EINTR)
                ;
            if (!kill_them && !(WIFEXITED(status) && WEXITSTATUS(status) == 0))
                fail(g, k);
        }
        p->pid = -1;
        if (p->ack >= 0)
            close(p->ack);
        p->ack = -1;
        free(p->out);
        p->out = NULL;
    }
}

/* Renames the whole images into place when st is 0, else removes them; removes the logs
 * (the complaint of the failed one into err); frees g. Returns st, or -1. */
static int live_close(dsg_gp_live *g, int st, char *err, size_t errlen)
{
    char path[2048], tmp[2048];
    for (int k = 0; k < g->s.n; k++) {
        snprintf(tmp, sizeof tmp, "%s/%s%s", g->dir, g->prefix, g->s.files[k]);
        snprintf(path, sizeof path, "%s/%s", g->dir, g->s.files[k]);
        if (st == 0 && image_whole(tmp)) {
            if (rename(tmp, path) != 0)
                st = -1;
        } else {
            unlink(tmp);
            st = -1;
        }
    }
    if (st && err && errlen && !err[0])
        snprintf(err, errlen, "%s in %s",
                 g->bad >= g->n_proc ? "cannot start gnuplot" : "gnuplot failed drawing", g->dir);
    for (int k = 0; k < g->n_proc; k++) {
        snprintf(tmp, sizeof tmp, "%s/%sgnuplot.%d.log", g->dir, g->prefix, k);
        if (st && err && errlen && k == (g->bad < 0 ? 0 : g->bad)) {
            char line[200];
            first_complaint(tmp, line, sizeof line);
            if (line[0])
                snprintf(err, errlen, "gnuplot failed drawing in %s: %s", g->dir, line);
        }
        unlink(tmp);
    }
    if (g->s.f)
        fclose(g->s.f);
    free(g->block);
    drop_queue(g);
    free(g->queue);
    free(g->s.files);
    free(g->header);
    free(g->preamble);
    memset(g, 0, sizeof *g);
    return st;
}

int dsg_gp_live_finish(dsg_gp_live *g, int max_procs, const volatile sig_atomic_t *stop, char *err,
                       size_t errlen)
{
    if (errlen)
        err[0] = '\0';
    if (g->s.out_of_memory) {
        snprintf(err, errlen, "out of memory for the list of plots of %s", g->dir);
        fail(g, -1);
    }
    max_procs = max_procs < 1 ? 1 : max_procs > DSG_GP_MAX_PROCS ? DSG_GP_MAX_PROCS : max_procs;
    for (;;) {
        /* One block at a time each, so that the last ones spread over the processes. */
        dsg_gp_live_pump(g, max_procs, 1);
        if (g->failed || (stop && *stop) || !pending(g))
            break;
        struct pollfd pf[2 * DSG_GP_MAX_PROCS];
        nfds_t n = 0;
        for (int k = 0; k < g->n_proc; k++) {
            const dsg_gp_proc *p = &g->proc[k];
            if (p->ack >= 0)
                pf[n++] = (struct pollfd){.fd = p->ack, .events = POLLIN};
            if (p->cmd >= 0 && p->out_off < p->out_len)
                pf[n++] = (struct pollfd){.fd = p->cmd, .events = POLLOUT};
        }
        poll(pf, n, 250);
    }
    int stopped = stop && *stop;
    procs_end(g, g->failed || stopped);
    if (stopped)
        snprintf(err, errlen, "stopped by a signal");
    return live_close(g, g->failed || stopped ? -1 : 0, stopped ? NULL : err, errlen);
}

void dsg_gp_live_abort(dsg_gp_live *g)
{
    procs_end(g, 1);
    live_close(g, -1, NULL, 0);
}
