#include "dsg_gnuplot.h"

#include <stdlib.h>
#include <string.h>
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
