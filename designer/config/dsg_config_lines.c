/* The line index of a config (every mapping key's path, "gaits[1].alpha", with its line and
 * scalar text, read with libyaml) and the error messages that name file, line and key. */
#include <limits.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <yaml.h>

#include "dsg_config_impl.h"

/* Copies text (at most max characters) into the arena; returns its offset, or -1. */
static int arena_add(dsg_cfg_index *ix, const char *text, size_t max)
{
    size_t n = strlen(text);
    n = n < max ? n : max;
    if (ix->used + n + 1 > ix->size) {
        size_t size = ix->size ? 2 * ix->size : 4096;
        while (size < ix->used + n + 1)
            size *= 2;
        char *a = size <= (size_t)INT_MAX ? realloc(ix->arena, size) : NULL;
        if (!a)
            return -1;
        ix->arena = a;
        ix->size = size;
    }
    int at = (int)ix->used;
    memcpy(ix->arena + at, text, n);
    ix->arena[at + n] = '\0';
    ix->used += n + 1;
    return at;
}

static void index_add(dsg_cfg_index *ix, const char *path, int line)
{
    if (ix->n == ix->cap) {
        int cap = ix->cap ? 2 * ix->cap : 64;
        dsg_cfg_key_line *v = realloc(ix->v, (size_t)cap * sizeof *v);
        if (!v)
            return;
        ix->v = v;
        ix->cap = cap;
    }
    int at = arena_add(ix, path, 159);
    if (at < 0)
        return;
    ix->v[ix->n++] = (dsg_cfg_key_line){.line = line, .path = at, .value = -1};
}

/* Records the text of the scalar at path, the entry just added. */
static void index_value(dsg_cfg_index *ix, const char *path, const char *text)
{
    if (ix->n > 0 && strcmp(dsg_cfg_index_path(ix, ix->n - 1), path) == 0)
        ix->v[ix->n - 1].value = arena_add(ix, text, 39);
}

const char *dsg_cfg_index_path(const dsg_cfg_index *ix, int i)
{
    return ix->arena + ix->v[i].path;
}

const char *dsg_cfg_index_value(const dsg_cfg_index *ix, int i)
{
    return ix->v[i].value >= 0 ? ix->arena + ix->v[i].value : "";
}

enum { IX_DEPTH = 16, IX_ANCHORS = 64 };

/* Anchored scalars (`&a 0.4`), so that an alias (`*a`) stands for its text. */
typedef struct {
    char name[64], text[40];
} ix_anchor;

static void index_hash(dsg_cfg_index *ix);

void dsg_cfg_index_build(const char *yaml, size_t len, dsg_cfg_index *ix)
{
    yaml_parser_t parser;
    if (!yaml_parser_initialize(&parser))
        return;
    yaml_parser_set_input_string(&parser, (const unsigned char *)yaml, len);
    /* Stack of containers: path prefix, is-mapping, expecting-key, next sequence index. */
    struct {
        char path[160];
        int is_map, want_key, seq_i;
    } st[IX_DEPTH];
    memset(st, 0, sizeof st);
    int depth = -1, too_deep = 0, n_anchors = 0, n_docs = 0;
    char key_path[160] = "";
    ix_anchor anchors[IX_ANCHORS];
    memset(anchors, 0, sizeof anchors);
    for (;;) {
        yaml_event_t ev;
        if (!yaml_parser_parse(&parser, &ev))
            break;
        yaml_event_type_t t = ev.type;
        int line = (int)ev.start_mark.line + 1;
        /* A second document, or nesting no config has: refused by the loader, at once. */
        n_docs += t == YAML_DOCUMENT_START_EVENT;
        if (n_docs > 1 && !ix->second_doc_line)
            ix->second_doc_line = line;
        if ((t == YAML_MAPPING_START_EVENT || t == YAML_SEQUENCE_START_EVENT) &&
            depth + 2 + too_deep > DSG_CFG_MAX_DEPTH && !ix->too_deep_line)
            ix->too_deep_line = line;
        if (ix->second_doc_line || ix->too_deep_line) {
            yaml_event_delete(&ev);
            break;
        }
        const char *alias_text = NULL;
        if (t == YAML_ALIAS_EVENT)
            for (int a = n_anchors - 1; a >= 0 && !alias_text; a--)
                if (strcmp(anchors[a].name, (const char *)ev.data.alias.anchor) == 0)
                    alias_text = anchors[a].text;
        if (t == YAML_SCALAR_EVENT && ev.data.scalar.anchor && n_anchors < IX_ANCHORS) {
            snprintf(anchors[n_anchors].name, sizeof anchors[0].name, "%s",
                     (const char *)ev.data.scalar.anchor);
            snprintf(anchors[n_anchors++].text, sizeof anchors[0].text, "%s",
                     (const char *)ev.data.scalar.value);
        }
        char here[160] = "";
        int is_value = 0;
        if (depth >= 0 && !too_deep &&
            (t == YAML_SCALAR_EVENT || t == YAML_ALIAS_EVENT || t == YAML_MAPPING_START_EVENT ||
             t == YAML_SEQUENCE_START_EVENT)) {
            if (st[depth].is_map && st[depth].want_key && t == YAML_SCALAR_EVENT) {
                snprintf(key_path, sizeof key_path, "%s%s%s", st[depth].path,
                         st[depth].path[0] ? "." : "", (const char *)ev.data.scalar.value);
                index_add(ix, key_path, line);
                st[depth].want_key = 0;
            } else if (st[depth].is_map) {
                snprintf(here, sizeof here, "%s", key_path);
                st[depth].want_key = 1;
                is_value = 1;
            } else {
                snprintf(here, sizeof here, "%s[%d]", st[depth].path, st[depth].seq_i++);
                index_add(ix, here, line);
                is_value = 1;
            }
            if (is_value && t == YAML_SCALAR_EVENT)
                index_value(ix, here, (const char *)ev.data.scalar.value);
            if (is_value && alias_text)
                index_value(ix, here, alias_text);
            /* A C string ends at a NUL: the name would be cut short without a word. */
            if (is_value && t == YAML_SCALAR_EVENT && !ix->nul_path[0] &&
                strlen((const char *)ev.data.scalar.value) != ev.data.scalar.length)
                snprintf(ix->nul_path, sizeof ix->nul_path, "%s", here);
        }
        if ((t == YAML_MAPPING_START_EVENT || t == YAML_SEQUENCE_START_EVENT) &&
            (depth + 1 >= IX_DEPTH || too_deep)) {
            too_deep++; /* nesting no config has: not indexed, but balanced */
        } else if (t == YAML_MAPPING_START_EVENT || t == YAML_SEQUENCE_START_EVENT) {
            depth++;
            snprintf(st[depth].path, sizeof st[depth].path, "%s", is_value ? here : "");
            st[depth].is_map = t == YAML_MAPPING_START_EVENT;
            st[depth].want_key = 1;
            st[depth].seq_i = 0;
        } else if ((t == YAML_MAPPING_END_EVENT || t == YAML_SEQUENCE_END_EVENT) && too_deep) {
            too_deep--;
        } else if ((t == YAML_MAPPING_END_EVENT || t == YAML_SEQUENCE_END_EVENT) && depth >= 0) {
            depth--;
        }
        yaml_event_delete(&ev);
        if (t == YAML_STREAM_END_EVENT)
            break;
    }
    yaml_parser_delete(&parser);
    index_hash(ix);
}

void dsg_cfg_index_free(dsg_cfg_index *ix)
{
    free(ix->v);
    free(ix->arena);
    free(ix->bucket);
    free(ix->next);
    *ix = (dsg_cfg_index){0};
}

int dsg_cfg_index_last_line(const dsg_cfg_index *ix, const char *path)
{
    for (int i = ix->n - 1; i >= 0; i--)
        if (strcmp(dsg_cfg_index_path(ix, i), path) == 0)
            return ix->v[i].line;
    return 0;
}

size_t dsg_cfg_hash(const char *s)
{
    uint64_t h = 14695981039346656037ull;
    for (; *s; s++)
        h = (h ^ (unsigned char)*s) * 1099511628211ull;
    return (size_t)h;
}

/* Hashes the paths once the index is whole: a lookup per expanded gait was a scan of
 * every key (quadratic in the gaits of a sweep). Without memory the scans remain. */
static void index_hash(dsg_cfg_index *ix)
{
    size_t nb = 16;
    while (nb < 2 * (size_t)ix->n)
        nb *= 2;
    ix->bucket = malloc(nb * sizeof *ix->bucket);
    ix->next = malloc((size_t)(ix->n ? ix->n : 1) * sizeof *ix->next);
    if (!ix->bucket || !ix->next) {
        free(ix->bucket);
        free(ix->next);
        ix->bucket = ix->next = NULL;
        return;
    }
    ix->n_buckets = nb;
    for (size_t b = 0; b < nb; b++)
        ix->bucket[b] = -1;
    /* Last to first at each bucket's head: each chain in file order. */
    for (int i = ix->n - 1; i >= 0; i--) {
        size_t b = dsg_cfg_hash(dsg_cfg_index_path(ix, i)) & (nb - 1);
        ix->next[i] = ix->bucket[b];
        ix->bucket[b] = i;
    }
}

/* The first entry of path (file order), or -1. */
static int index_find(const dsg_cfg_index *ix, const char *path)
{
    if (!ix->bucket) {
        for (int i = 0; i < ix->n; i++)
            if (strcmp(dsg_cfg_index_path(ix, i), path) == 0)
                return i;
        return -1;
    }
    for (int i = ix->bucket[dsg_cfg_hash(path) & (ix->n_buckets - 1)]; i >= 0; i = ix->next[i])
        if (strcmp(dsg_cfg_index_path(ix, i), path) == 0)
            return i;
    return -1;
}

int dsg_cfg_index_line(const dsg_cfg_index *ix, const char *path)
{
    int i = index_find(ix, path);
    return i >= 0 ? ix->v[i].line : 0;
}

const char *dsg_cfg_index_text(const dsg_cfg_index *ix, const char *path)
{
    int i = index_find(ix, path);
    return i >= 0 ? dsg_cfg_index_value(ix, i) : NULL;
}

int dsg_cfg_path_line(const dsg_cfg_ctx *c, const char *path)
{
    char p[160];
    snprintf(p, sizeof p, "%s", path);
    int line = 0;
    while (!(line = dsg_cfg_index_line(c->ix, p))) {
        char *cut = strrchr(p, '.');
        char *br = strrchr(p, '[');
        if (br && (!cut || br > cut))
            cut = br;
        if (!cut)
            break;
        *cut = '\0';
    }
    return line ? line : 1; /* a key the file lacks altogether: the document starts at line 1 */
}

int dsg_cfg_fail(const dsg_cfg_ctx *c, const char *path, const char *fmt, ...)
{
    int line = dsg_cfg_path_line(c, path);
    char reason[400];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(reason, sizeof reason, fmt, ap);
    va_end(ap);
    snprintf(c->err, c->errlen, "%s:%d: key '%s': %s", c->source, line, path, reason);
    return -1;
}
