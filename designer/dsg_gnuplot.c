#include "dsg_gnuplot.h"

#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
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
    if (s->n < DSG_GP_MAX_FILES)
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

/* Runs gnuplot on the script in dir with the temporary prefix; its output goes to log. */
static int run_gnuplot(const char *dir, const char *script, const char *prefix, const char *log)
{
    pid_t pid = fork();
    if (pid < 0)
        return -1;
    if (pid == 0) {
        if (chdir(dir) != 0)
            _exit(126);
        int fd = open(log, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (fd >= 0) {
            dup2(fd, 1);
            dup2(fd, 2);
            close(fd);
        }
        char arg[256];
        snprintf(arg, sizeof arg, "prefix='%s'", prefix);
        execlp("gnuplot", "gnuplot", "-e", arg, script, (char *)NULL);
        _exit(127);
    }
    int status;
    while (waitpid(pid, &status, 0) < 0)
        if (errno != EINTR)
            return -1;
    return WIFEXITED(status) && WEXITSTATUS(status) == 0 ? 0 : -1;
}

int dsg_gp_draw(const char *dir, const char *script, const dsg_gp_script *s, char *err,
                size_t errlen)
{
    char prefix[64], log[128];
    snprintf(prefix, sizeof prefix, ".gd-tmp-%ld-", (long)getpid());
    snprintf(log, sizeof log, "%s%s.log", prefix, script);
    int st = run_gnuplot(dir, script, prefix, log);
    char path[2048], tmp[2048];
    for (int k = 0; k < s->n; k++) {
        snprintf(tmp, sizeof tmp, "%s/%s%s", dir, prefix, s->files[k]);
        snprintf(path, sizeof path, "%s/%s", dir, s->files[k]);
        struct stat sb;
        if (st == 0 && stat(tmp, &sb) == 0 && sb.st_size > 0) {
            if (rename(tmp, path) != 0)
                st = -1;
        } else {
            unlink(tmp);
            st = -1;
        }
    }
    snprintf(tmp, sizeof tmp, "%s/%s", dir, log);
    if (st) {
        /* gnuplot's first complaint, for the message. */
        FILE *lf = fopen(tmp, "r");
        char line[200] = "";
        while (lf && fgets(line, sizeof line, lf) && strspn(line, " \t\n^") == strlen(line))
            ;
        if (lf)
            fclose(lf);
        line[strcspn(line, "\n")] = '\0';
        snprintf(err, errlen, "gnuplot failed on %s/%s%s%s", dir, script, line[0] ? ": " : "",
                 line);
    }
    unlink(tmp);
    return st;
}
