/* qsort_r (glibc): the comparison needs the config. */
#define _GNU_SOURCE
#include "dsg_file_names.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dsg_outputs.h"

const char *const dsg_library_files[] = {"summary.csv",
                                         "analysis.csv",
                                         "frequencies.csv",
                                         "contact_forces.csv",
                                         "plots.gp",
                                         "fig1a_angle.png",
                                         "fig1b_force.png",
                                         "fig1c_frequencies.png",
                                         "resonance.png",
                                         "config.yaml",
                                         "run.yaml",
                                         "index.html",
                                         "design.csv",
                                         "design_gaits.csv",
                                         NULL};

/* A file of the run as two numbers, its name composed from the config when needed (a list
 * of the names themselves would take more memory than the library). */
typedef struct {
    int src;  /* the gait it is named after (-1: a library file) */
    int code; /* < n_lib: library file code; then gait output code - n_lib; then the sweep
               * files of src's entry (csv, png) */
} named_file;

typedef struct {
    const dsg_config *cfg;
    int n_lib;
} names_ctx;

static int n_library_files(void)
{
    int n = 0;
    while (dsg_library_files[n])
        n++;
    return n;
}

/* The gait that writes f, or -1 for the library's (its own files and the sweeps'). */
static int owner(const names_ctx *x, const named_file *f)
{
    int out = f->code - x->n_lib;
    return out >= 0 && out < dsg_n_gait_outputs ? f->src : -1;
}

/* The name of f, in three parts. */
static void name_parts(const names_ctx *x, const named_file *f, const char *part[3])
{
    int out = f->code - x->n_lib;
    part[1] = part[2] = "";
    if (out < 0) {
        part[0] = dsg_library_files[f->code];
    } else if (out < dsg_n_gait_outputs) {
        part[0] = x->cfg->gaits[f->src].name;
        part[1] = dsg_gait_outputs[out]->suffix;
    } else {
        part[0] = "sweep_";
        part[1] = x->cfg->gaits[f->src].base;
        part[2] = out == dsg_n_gait_outputs ? ".csv" : ".png";
    }
}

/* strcmp of the two names, part by part. */
static int compare_names(const names_ctx *x, const named_file *a, const named_file *b)
{
    const char *p[3], *q[3];
    name_parts(x, a, p);
    name_parts(x, b, q);
    int i = 0, j = 0;
    const char *s = p[0], *t = q[0];
    for (;;) {
        while (!*s && i < 2)
            s = p[++i];
        while (!*t && j < 2)
            t = q[++j];
        if (*s != *t || !*s)
            return (unsigned char)*s - (unsigned char)*t;
        s++;
        t++;
    }
}

static void name_text(const names_ctx *x, const named_file *f, char *buf, size_t len)
{
    const char *p[3];
    name_parts(x, f, p);
    snprintf(buf, len, "%s%s%s", p[0], p[1], p[2]);
}

/* By name, then by the gait that writes it (the library's, -1, first). */
static int by_name(const void *a, const void *b, void *ctx)
{
    const names_ctx *x = ctx;
    int c = compare_names(x, a, b);
    return c ? c : owner(x, a) - owner(x, b);
}

/* Every file of the run; returns their count, or -1 out of memory. */
static int list_files(const names_ctx *x, named_file **out)
{
    const dsg_config *cfg = x->cfg;
    size_t cap = (size_t)x->n_lib + (size_t)cfg->n_gaits * (size_t)(dsg_n_gait_outputs + 2);
    named_file *f = malloc((cap ? cap : 1) * sizeof *f);
    if (!f)
        return -1;
    int n = 0;
    for (int k = 0; k < x->n_lib; k++)
        f[n++] = (named_file){-1, k};
    for (int i = 0; i < cfg->n_gaits; i++) {
        const dsg_gait *g = &cfg->gaits[i];
        for (int k = 0; k < dsg_n_gait_outputs; k++)
            f[n++] = (named_file){i, x->n_lib + k};
        /* The sweep's own plot and data, once per swept entry (the library's). */
        if (g->sweep_total > 1 && g->sweep_index == 0)
            for (int e = 0; e < 2; e++)
                f[n++] = (named_file){i, x->n_lib + dsg_n_gait_outputs + e};
    }
    *out = f;
    return n;
}

int dsg_file_names_collision(const dsg_config *cfg, int *gi, int *other, char *file, size_t len)
{
    names_ctx x = {cfg, n_library_files()};
    named_file *f;
    int n = list_files(&x, &f);
    if (n < 0)
        return -1;
    qsort_r(f, (size_t)n, sizeof *f, by_name, &x);
    int found = 0;
    for (int k = 1; k < n && !found; k++) {
        if (compare_names(&x, &f[k], &f[k - 1]) != 0 || owner(&x, &f[k]) == owner(&x, &f[k - 1]))
            continue;
        /* Sorted by gait within a name: the library's (-1) or the earlier gait first. */
        *gi = owner(&x, &f[k]);
        *other = owner(&x, &f[k - 1]);
        name_text(&x, &f[k], file, len);
        found = 1;
    }
    free(f);
    return found;
}

size_t dsg_file_names_longest(const dsg_config *cfg)
{
    names_ctx x = {cfg, n_library_files()};
    named_file f[1];
    char name[DSG_NAME_MAX + 64];
    size_t longest = 0;
    for (int i = -1; i < cfg->n_gaits; i++)
        for (int k = 0; k < x.n_lib + dsg_n_gait_outputs + 2; k++) {
            f[0] = (named_file){i, k};
            if ((i < 0) != (k < x.n_lib) ||
                (i >= 0 && k >= x.n_lib + dsg_n_gait_outputs && cfg->gaits[i].sweep_total <= 1))
                continue;
            name_text(&x, f, name, sizeof name);
            size_t l = strlen(name);
            longest = l > longest ? l : longest;
        }
    return longest;
}

int dsg_file_names_check(const dsg_config *cfg, char *err, size_t errlen)
{
    int gi = 0, other = 0;
    char file[DSG_NAME_MAX + 64];
    int st = dsg_file_names_collision(cfg, &gi, &other, file, sizeof file);
    if (st < 0) {
        snprintf(err, errlen, "%s:1: key 'gaits': out of memory checking the file names",
                 cfg->source);
        return -1;
    }
    if (st == 0)
        return 0;
    const dsg_gait *g = &cfg->gaits[gi];
    int n = snprintf(err, errlen, "%s:%d: key 'gaits[%d].name': '%s': its file %s is ", cfg->source,
                     g->name_line, g->entry, g->name, file);
    size_t at = n < 0 ? 0 : (size_t)n < errlen ? (size_t)n : errlen;
    if (other < 0)
        snprintf(err + at, errlen - at, "one of the library's; choose another name");
    else
        snprintf(err + at, errlen - at, "also a file of gait '%s'; choose another name",
                 cfg->gaits[other].name);
    return -1;
}
