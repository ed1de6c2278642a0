/* Loading a config: the line index, libcyaml with the raw schema, the number texts, the
 * library-wide sections, then the gaits (see dsg_config_impl.h for the parts). */
#include "dsg_config.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "dsg_config_impl.h"

/* Keeps the config's source name and a copy of its text (NUL-terminated) in cfg. */
static int keep_text(const char *yaml, size_t len, const char *source, dsg_config *cfg, char *err,
                     size_t errlen)
{
    snprintf(cfg->source, sizeof cfg->source, "%s", source);
    cfg->text = malloc(len + 1);
    if (!cfg->text) {
        snprintf(err, errlen, "%s: out of memory", source);
        return -1;
    }
    memcpy(cfg->text, yaml, len);
    cfg->text[len] = '\0';
    cfg->text_len = len;
    return 0;
}

/* The checks and sections of a document libcyaml has read, in the order their messages
 * take precedence: the first failure is the one reported. */
static int build_sections(const dsg_cfg_ctx *c, const raw_config *rc, dsg_config *cfg)
{
    int status = 0;
    if (c->ix->nul_path[0])
        status = dsg_cfg_fail(c, c->ix->nul_path, "contains a NUL character (\\u0000)");
    if (!status)
        status = dsg_cfg_check_number_texts(c);
    if (!status) {
        snprintf(cfg->library, sizeof cfg->library, "%s", rc->library);
        if (!dsg_cfg_name_ok(cfg->library))
            status = dsg_cfg_fail(c, "library",
                                  "'%s': use letters, digits, '_', '-' and '.' (not first) only",
                                  rc->library);
    }
    if (!status)
        status = dsg_cfg_build_model(c, rc->model, cfg);
    if (!status)
        status = dsg_cfg_build_contact(c, rc->contact, cfg);
    if (!status)
        status = dsg_cfg_build_ocp(c, rc->ocp, &cfg->ocp);
    if (!status)
        status = dsg_cfg_build_control(c, rc->control, &cfg->control);
    if (!status)
        status = dsg_cfg_build_actuation(c, rc->actuation, cfg);
    if (!status)
        status = dsg_cfg_build_resonance(c, rc->analysis, &cfg->resonance);
    if (!status)
        status = dsg_cfg_build_floquet(c, rc->analysis, &cfg->floquet);
    if (!status)
        status = dsg_cfg_build_margins(c, rc->analysis, &cfg->margins);
    if (!status)
        status = dsg_cfg_build_sim(c, rc->sim, cfg);
    if (!status)
        status = dsg_cfg_build_animation(c, rc->animation, &cfg->animation_cycles);
    if (!status)
        status = dsg_cfg_expand_gaits(c, rc, cfg);
    if (!status)
        status = dsg_cfg_shared_design(c, rc->design, cfg);
    return status;
}

static int load(const char *yaml, size_t len, const char *source, FILE *progress, dsg_config *cfg,
                char *err, size_t errlen)
{
    memset(cfg, 0, sizeof *cfg);
    if (keep_text(yaml, len, source, cfg, err, errlen))
        return -1;
    dsg_cfg_index ix = {0};
    dsg_cfg_index_build(yaml, len, &ix);
    dsg_cfg_ctx c = {
        .source = source, .ix = &ix, .err = err, .errlen = errlen, .progress = progress};
    dsg_cfg_schema schema;
    dsg_cfg_schema_init(&schema);
    c.schema = &schema;
    dsg_cfg_cyaml_log logbuf = {0};
    cyaml_config_t ycfg = {.log_fn = dsg_cfg_capture_log,
                           .log_ctx = &logbuf,
                           .mem_fn = cyaml_mem,
                           .log_level = CYAML_LOG_ERROR,
                           .flags = CYAML_CFG_DEFAULT};
    raw_config *rc = NULL;
    if (dsg_cfg_check_document(&c)) {
        dsg_cfg_index_free(&ix);
        dsg_config_free(cfg);
        return -1;
    }
    cyaml_err_t e =
        cyaml_load_data((const uint8_t *)yaml, len, &ycfg, &schema.top, (cyaml_data_t **)&rc, NULL);
    int status = 0;
    if (e != CYAML_OK) {
        dsg_cfg_cyaml_message(&c, &logbuf, e);
        status = -1;
    } else if (!rc) {
        /* An empty document (or only comments) loads as nothing at all. */
        dsg_cfg_fail(&c, "library", "the config is empty: it needs library: and gaits:");
        status = -1;
    } else {
        status = build_sections(&c, rc, cfg);
    }
    if (rc)
        cyaml_free(&ycfg, &schema.top, rc, 0);
    dsg_cfg_index_free(&ix);
    if (status)
        dsg_config_free(cfg);
    return status;
}

int dsg_config_load_data(const char *yaml, size_t len, const char *source, dsg_config *cfg,
                         char *err, size_t errlen)
{
    return load(yaml, len, source, NULL, cfg, err, errlen);
}

int dsg_config_load_file(const char *path, dsg_config *cfg, char *err, size_t errlen)
{
    return dsg_config_load_file_progress(path, NULL, cfg, err, errlen);
}

int dsg_config_load_file_progress(const char *path, FILE *progress, dsg_config *cfg, char *err,
                                  size_t errlen)
{
    memset(cfg, 0, sizeof *cfg);
    struct stat sb;
    if (stat(path, &sb) != 0) {
        snprintf(err, errlen, "%s: cannot read the config: %s", path, strerror(errno));
        return -1;
    }
    if (S_ISDIR(sb.st_mode)) {
        snprintf(err, errlen, "%s: cannot read the config: it is a directory", path);
        return -1;
    }
    FILE *f = fopen(path, "rb");
    if (!f) {
        snprintf(err, errlen, "%s: cannot read the config: %s", path, strerror(errno));
        return -1;
    }
    /* A config is a few kilobytes: anything past 16 MiB (say /dev/zero) is not one. */
    enum { MAX_CONFIG = 16 << 20 };
    size_t cap = 4096, len = 0;
    char *buf = malloc(cap);
    int too_big = 0, bad = 0;
    while (buf) {
        size_t got = fread(buf + len, 1, cap - len, f);
        len += got;
        if (len < cap) {
            bad = ferror(f);
            break;
        }
        if (cap >= MAX_CONFIG) {
            too_big = 1;
            break;
        }
        cap *= 2;
        char *nb = realloc(buf, cap);
        if (!nb)
            free(buf);
        buf = nb;
    }
    int read_errno = errno;
    fclose(f);
    if (!buf || too_big || bad) {
        if (!buf)
            snprintf(err, errlen, "%s: out of memory reading the config", path);
        else if (too_big)
            snprintf(err, errlen, "%s: cannot read the config: larger than 16 MiB", path);
        else
            snprintf(err, errlen, "%s: cannot read the config: %s", path, strerror(read_errno));
        free(buf);
        return -1;
    }
    int st = load(buf, len, path, progress, cfg, err, errlen);
    free(buf);
    return st;
}

void dsg_config_free(dsg_config *cfg)
{
    free(cfg->gaits);
    cfg->gaits = NULL;
    cfg->n_gaits = 0;
    free(cfg->text);
    cfg->text = NULL;
    cfg->text_len = 0;
}
