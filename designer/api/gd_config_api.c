/* Configs of the public API: loaded from a file, a text, the built-in library or a gait
 * built in code. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dsg_library_load.h"
#include "gd_api_impl.h"

int gd_fail(int code, char *err, size_t errlen, const char *msg)
{
    if (err && errlen)
        snprintf(err, errlen, "%s", msg);
    return code;
}

/* Where a config comes from: a file (path), or a text of len bytes named source. */
typedef struct {
    const char *path;
    FILE *progress;
    const char *yaml;
    size_t len;
    const char *source;
} config_source;

/* A new handle loaded from src; the loader's message goes to err (a buffer of our own when
 * the caller gave none: the loaders need one). */
static int load_handle(const config_source *src, gd_config **cfg, char *err, size_t errlen)
{
    *cfg = NULL;
    gd_config *c = calloc(1, sizeof *c);
    if (!c)
        return gd_fail(GD_ENOMEM, err, errlen, "out of memory");
    char own[1024];
    char *e = err && errlen ? err : own;
    size_t elen = err && errlen ? errlen : sizeof own;
    e[0] = '\0';
    int st = src->path ? dsg_library_load_file_progress(src->path, src->progress, &c->cfg, e, elen)
                       : dsg_library_load_data(src->yaml, src->len, src->source, &c->cfg, e, elen);
    if (st) {
        free(c);
        return GD_EINPUT;
    }
    *cfg = c;
    return GD_OK;
}

int gd_config_from_file(const char *path, gd_config **cfg, char *err, size_t errlen)
{
    return gd_config_from_file_progress(path, NULL, cfg, err, errlen);
}

int gd_config_from_file_progress(const char *path, FILE *progress, gd_config **cfg, char *err,
                                 size_t errlen)
{
    if (!path || !cfg)
        return gd_fail(GD_EMISUSE, err, errlen, "gd_config_from_file: NULL argument");
    const config_source src = {.path = path, .progress = progress};
    return load_handle(&src, cfg, err, errlen);
}

int gd_config_from_text(const char *yaml, size_t len, const char *source, gd_config **cfg,
                        char *err, size_t errlen)
{
    if (!yaml || !cfg)
        return gd_fail(GD_EMISUSE, err, errlen, "gd_config_from_text: NULL argument");
    const config_source src = {.yaml = yaml, .len = len, .source = source ? source : "<text>"};
    return load_handle(&src, cfg, err, errlen);
}

int gd_config_builtin(gd_config **cfg, char *err, size_t errlen)
{
    return gd_config_from_text(dsg_builtin_paper_yaml, dsg_builtin_paper_yaml_len,
                               "<built-in configs/paper.yaml>", cfg, err, errlen);
}

void gd_config_free(gd_config *cfg)
{
    if (!cfg)
        return;
    dsg_config_free(&cfg->cfg);
    free(cfg);
}

const char *gd_config_library(const gd_config *cfg)
{
    return cfg ? cfg->cfg.library : NULL;
}

int gd_config_n_gaits(const gd_config *cfg)
{
    return cfg ? cfg->cfg.n_gaits : 0;
}

const char *gd_config_gait_name(const gd_config *cfg, int gait)
{
    return cfg && gait >= 0 && gait < cfg->cfg.n_gaits ? cfg->cfg.gaits[gait].name : NULL;
}

gd_model gd_model_nominal(void)
{
    return (gd_model){.leg_mass = 10.0,
                      .leg_length = 1.0,
                      .gravity = 9.81,
                      .leg_stiffness = 100.0,
                      .hip_stiffness = 100.0,
                      .damping = 0.2};
}

gd_gait gd_gait_walking(const char *name, double alpha, double F_w)
{
    return (gd_gait){.name = name,
                     .type = GD_WALKING,
                     .alpha = alpha,
                     .F_w = F_w,
                     .delta = NAN,
                     .gamma = NAN,
                     .u_max = NAN};
}

/* key: value on a line of its own (so that a message's line names the key), NaN left out. */
static void put_key(FILE *f, const char *indent, const char *key, double v)
{
    if (!isnan(v))
        fprintf(f, "%s%s: %.17g\n", indent, key, v);
}

/* The gait as the config text a user would write: the config's checks and defaults, and
 * its messages, are those of a file. */
static void write_gait_yaml(FILE *f, const gd_model *m, const gd_gait *g)
{
    static const char *const type[] = {"walking", "jogging", "free"};
    fputs("library: gd_solve\nmodel:\n", f);
    put_key(f, "  ", "leg_mass", m->leg_mass);
    put_key(f, "  ", "leg_length", m->leg_length);
    put_key(f, "  ", "gravity", m->gravity);
    put_key(f, "  ", "leg_stiffness", m->leg_stiffness);
    put_key(f, "  ", "hip_stiffness", m->hip_stiffness);
    put_key(f, "  ", "damping", m->damping);
    fprintf(f, "gaits:\n  - name: \"%s\"\n    type: %s\n", g->name,
            (unsigned)g->type < 3 ? type[g->type] : "unknown");
    put_key(f, "    ", "alpha", g->alpha);
    put_key(f, "    ", "F_w", g->F_w);
    put_key(f, "    ", "delta", g->delta);
    put_key(f, "    ", "gamma", g->gamma);
    put_key(f, "    ", "u_max", g->u_max);
}

int gd_config_from_gait(const gd_model *model, const gd_gait *gait, gd_config **cfg, char *err,
                        size_t errlen)
{
    if (!model || !gait || !gait->name || !cfg)
        return gd_fail(GD_EMISUSE, err, errlen, "gd_config_from_gait: NULL argument");
    *cfg = NULL;
    for (const char *c = gait->name; *c; c++)
        if (*c == '"' || *c == '\\' || *c == '\n')
            return gd_fail(GD_EINPUT, err, errlen,
                           "<gd_gait>: key 'gaits[0].name': a name of A-Za-z0-9_-. (it holds a "
                           "quote, a backslash or a line end)");
    char *text = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&text, &len);
    if (!f)
        return gd_fail(GD_ENOMEM, err, errlen, "out of memory");
    write_gait_yaml(f, model, gait);
    if (fclose(f) != 0) {
        free(text);
        return gd_fail(GD_ENOMEM, err, errlen, "out of memory");
    }
    int st = gd_config_from_text(text, len, "<gd_gait>", cfg, err, errlen);
    free(text);
    return st;
}
