#include "dsg_gnuplot.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

void dsg_gp_quoted(FILE *f, const char *s)
{
    fputc('\'', f);
    for (; *s; s++) {
        if (*s == '\'')
            fputc('\'', f);
        fputc(*s, f);
    }
    fputc('\'', f);
}

void dsg_gp_output(dsg_gp_script *s, const char *file)
{
    fputs("set output prefix.", s->f);
    dsg_gp_quoted(s->f, file);
    fputc('\n', s->f);
    if (s->n == s->cap) {
        int cap = s->cap ? 2 * s->cap : 256;
        void *p = realloc(s->files, (size_t)cap * sizeof s->files[0]);
        if (!p) {
            s->out_of_memory = 1;
            return;
        }
        s->files = p;
        s->cap = cap;
    }
    snprintf(s->files[s->n++], sizeof s->files[0], "%s", file);
}

void dsg_gp_multiplot(dsg_gp_script *s, const char *png, int rows, const char *title)
{
    dsg_gp_output(s, png);
    fprintf(s->f, "set multiplot layout %d,1 title ", rows);
    dsg_gp_quoted(s->f, title);
    fputs("\nset key inside right top\n", s->f);
}

int dsg_gp_available(void)
{
    const char *path = getenv("PATH");
    if (!path)
        return 0;
    char buf[4096];
    snprintf(buf, sizeof buf, "%s", path);
    for (char *save = NULL, *d = strtok_r(buf, ":", &save); d; d = strtok_r(NULL, ":", &save)) {
        char p[4200];
        snprintf(p, sizeof p, "%s/gnuplot", *d ? d : ".");
        if (access(p, X_OK) == 0)
            return 1;
    }
    return 0;
}

/* Starts gnuplot on the script in dir with the temporary prefix and part k of n; its
 * output goes to log. Returns its pid, or -1. */
static pid_t start_gnuplot(const char *dir, const char *script, const char *prefix, int k, int n,
                           const char *log)
{
    pid_t parent = getpid();
    pid_t pid = fork();
    if (pid != 0)
        return pid;
    /* gnuplot ends with gaitdesign, however gaitdesign ends. */
    if (prctl(PR_SET_PDEATHSIG, SIGKILL) != 0 || getppid() != parent || chdir(dir) != 0)
        _exit(126);
    int fd = open(log, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
        dup2(fd, 1);
        dup2(fd, 2);
        close(fd);
    }
    char arg[256];
    snprintf(arg, sizeof arg, "prefix='%s'; part=%d; parts=%d", prefix, k, n);
    execlp("gnuplot", "gnuplot", "-e", arg, script, (char *)NULL);
    _exit(127);
}

static int wait_ok(pid_t pid)
{
    int status;
    while (waitpid(pid, &status, 0) < 0)
        if (errno != EINTR)
            return -1;
    return WIFEXITED(status) && WEXITSTATUS(status) == 0 ? 0 : -1;
}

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

int dsg_gp_draw(const char *dir, const char *script, const dsg_gp_script *s, int parts, char *err,
                size_t errlen)
{
    enum { MAX_PARTS = 64 };
    if (s->out_of_memory) {
        snprintf(err, errlen, "out of memory for the list of plots of %s/%s", dir, script);
        return -1;
    }
    parts = parts < 1 ? 1 : parts > MAX_PARTS ? MAX_PARTS : parts;
    char prefix[64], log[MAX_PARTS][128];
    pid_t pid[MAX_PARTS];
    snprintf(prefix, sizeof prefix, ".gd-tmp-%ld-", (long)getpid());
    for (int k = 0; k < parts; k++) {
        snprintf(log[k], sizeof log[k], "%s%s.%d.log", prefix, script, k);
        pid[k] = start_gnuplot(dir, script, prefix, k, parts, log[k]);
    }
    int st = 0, bad = -1;
    for (int k = 0; k < parts; k++)
        if (pid[k] < 0 || wait_ok(pid[k]) != 0) {
            st = -1;
            bad = bad < 0 ? k : bad;
        }
    char path[2048], tmp[2048];
    for (int k = 0; k < s->n; k++) {
        snprintf(tmp, sizeof tmp, "%s/%s%s", dir, prefix, s->files[k]);
        snprintf(path, sizeof path, "%s/%s", dir, s->files[k]);
        if (st == 0 && image_whole(tmp)) {
            if (rename(tmp, path) != 0)
                st = -1;
        } else {
            unlink(tmp);
            st = -1;
        }
    }
    for (int k = 0; k < parts; k++) {
        snprintf(tmp, sizeof tmp, "%s/%s", dir, log[k]);
        if (st && (k == bad || bad < 0)) {
            char line[200];
            first_complaint(tmp, line, sizeof line);
            snprintf(err, errlen, "gnuplot failed on %s/%s%s%s", dir, script, line[0] ? ": " : "",
                     line);
            bad = k;
        }
        unlink(tmp);
    }
    return st;
}
