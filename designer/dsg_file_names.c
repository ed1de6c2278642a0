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

typedef struct {
    char name[DSG_NAME_MAX + 64];
    int gait; /* -1: the library's */
} named_file;

static int by_name(const void *a, const void *b)
{
    const named_file *x = a, *y = b;
    int c = strcmp(x->name, y->name);
    return c ? c : x->gait - y->gait;
}

/* Every file of the run; returns their count, or -1 out of memory. */
static int list_files(const dsg_config *cfg, named_file **out)
{
    int n_lib = 0;
    while (dsg_library_files[n_lib])
        n_lib++;
    size_t cap = (size_t)n_lib + (size_t)cfg->n_gaits * (size_t)(dsg_n_gait_outputs + 2);
    named_file *f = malloc((cap ? cap : 1) * sizeof *f);
    if (!f)
        return -1;
    int n = 0;
    for (int k = 0; k < n_lib; k++) {
        snprintf(f[n].name, sizeof f[n].name, "%s", dsg_library_files[k]);
        f[n++].gait = -1;
    }
    for (int i = 0; i < cfg->n_gaits; i++) {
        const dsg_gait *g = &cfg->gaits[i];
        for (int k = 0; k < dsg_n_gait_outputs; k++) {
            dsg_output_file(f[n].name, sizeof f[n].name, g->name, k);
            f[n++].gait = i;
        }
        /* The sweep's own plot and data, once per swept entry (the library's). */
        if (g->sweep_total > 1 && g->sweep_index == 0)
            for (int e = 0; e < 2; e++) {
                snprintf(f[n].name, sizeof f[n].name, "sweep_%s.%s", g->base, e ? "png" : "csv");
                f[n++].gait = -1;
            }
    }
    *out = f;
    return n;
}

int dsg_file_names_collision(const dsg_config *cfg, int *gi, int *other, char *file, size_t len)
{
    named_file *f;
    int n = list_files(cfg, &f);
    if (n < 0)
        return -1;
    qsort(f, (size_t)n, sizeof *f, by_name);
    int found = 0;
    for (int k = 1; k < n && !found; k++) {
        if (strcmp(f[k].name, f[k - 1].name) != 0 || f[k].gait == f[k - 1].gait)
            continue;
        /* Sorted by gait within a name: the library's (-1) or the earlier gait first. */
        *gi = f[k].gait;
        *other = f[k - 1].gait;
        snprintf(file, len, "%s", f[k].name);
        found = 1;
    }
    free(f);
    return found;
}

size_t dsg_file_names_longest(const dsg_config *cfg)
{
    named_file *f;
    int n = list_files(cfg, &f);
    size_t longest = n < 0 ? DSG_NAME_MAX + 64 : 0;
    for (int k = 0; k < n; k++) {
        size_t l = strlen(f[k].name);
        longest = l > longest ? l : longest;
    }
    if (n >= 0)
        free(f);
    return longest;
}
