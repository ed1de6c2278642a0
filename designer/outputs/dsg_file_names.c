/* qsort_r (glibc): the comparison needs the config. */
#define _GNU_SOURCE
#include "dsg_file_names.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dsg_library_outputs.h"
#include "dsg_outputs.h"

/* A file of the run as two numbers, its name composed from the config when needed (a list
 * of the names themselves would take more memory than the library). */
typedef struct {
    int src;  /* the gait it is named after: a gait's, or a sweep's first (-1: neither) */
    int code; /* < dsg_n_library_outputs: library output code; then gait output code -
               * dsg_n_library_outputs */
} named_file;

typedef struct {
    const dsg_config *cfg;
} names_ctx;

/* The gait that writes f, or -1 for the library's (its own files and the sweeps'). */
static int owner(const named_file *f)
{
    return f->code >= dsg_n_library_outputs ? f->src : -1;
}

/* The name of f, in three parts. */
static void name_parts(const names_ctx *x, const named_file *f, const char *part[3])
{
    int out = f->code - dsg_n_library_outputs;
    part[1] = part[2] = "";
    if (out >= 0) {
        part[0] = x->cfg->gaits[f->src].name;
        part[1] = dsg_gait_outputs[out]->suffix;
        return;
    }
    const dsg_library_output *o = dsg_library_outputs[f->code];
    part[0] = o->name;
    if (o->suffix) {
        part[1] = x->cfg->gaits[f->src].base;
        part[2] = o->suffix;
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
    return c ? c : owner(a) - owner(b);
}

/* Visits every file of the run; returns their count. */
static int each_file(const dsg_config *cfg, void (*visit)(void *ctx, int n, named_file f),
                     void *ctx)
{
    int n = 0;
    for (int k = 0; k < dsg_n_library_outputs; k++)
        for (int h = dsg_library_first(cfg, k); h != DSG_LIB_END; h = dsg_library_next(cfg, k, h))
            visit(ctx, n++, (named_file){h, k});
    for (int i = 0; i < cfg->n_gaits; i++)
        for (int k = 0; k < dsg_n_gait_outputs; k++)
            visit(ctx, n++, (named_file){i, dsg_n_library_outputs + k});
    return n;
}

static void count_file(void *ctx, int n, named_file f)
{
    (void)ctx;
    (void)n;
    (void)f;
}

static void store_file(void *ctx, int n, named_file f)
{
    ((named_file *)ctx)[n] = f;
}

/* Every file of the run; returns their count, or -1 out of memory. */
static int list_files(const dsg_config *cfg, named_file **out)
{
    int n = each_file(cfg, count_file, NULL);
    named_file *f = malloc((n ? (size_t)n : 1) * sizeof *f);
    if (!f)
        return -1;
    *out = f;
    return each_file(cfg, store_file, f);
}

int dsg_file_names_collision(const dsg_config *cfg, int *gi, int *other, char *file, size_t len)
{
    names_ctx x = {cfg};
    named_file *f;
    int n = list_files(cfg, &f);
    if (n < 0)
        return -1;
    qsort_r(f, (size_t)n, sizeof *f, by_name, &x);
    int found = 0;
    for (int k = 1; k < n && !found; k++) {
        if (compare_names(&x, &f[k], &f[k - 1]) != 0 || owner(&f[k]) == owner(&f[k - 1]))
            continue;
        /* Sorted by gait within a name: the library's (-1) or the earlier gait first. */
        *gi = owner(&f[k]);
        *other = owner(&f[k - 1]);
        name_text(&x, &f[k], file, len);
        found = 1;
    }
    free(f);
    return found;
}

typedef struct {
    names_ctx x;
    size_t longest;
} longest_ctx;

static void measure_file(void *ctx, int n, named_file f)
{
    (void)n;
    longest_ctx *c = ctx;
    char name[DSG_NAME_MAX + 64];
    name_text(&c->x, &f, name, sizeof name);
    size_t l = strlen(name);
    c->longest = l > c->longest ? l : c->longest;
}

size_t dsg_file_names_longest(const dsg_config *cfg)
{
    longest_ctx c = {{cfg}, 0};
    each_file(cfg, measure_file, &c);
    return c.longest;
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
