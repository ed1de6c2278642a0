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

/* The walk through the parser's events: the stack of containers (path prefix, is-mapping,
 * expecting-key, next sequence index), the key last read and the anchors seen so far. */
typedef struct {
    struct {
        char path[160];
        int is_map, want_key, seq_i;
    } st[IX_DEPTH];
    int depth, too_deep, n_anchors, n_docs;
    char key_path[160];
    ix_anchor anchors[IX_ANCHORS];
} ix_walk;

static int starts_node(yaml_event_type_t t)
{
    return t == YAML_MAPPING_START_EVENT || t == YAML_SEQUENCE_START_EVENT;
}

static int ends_node(yaml_event_type_t t)
{
    return t == YAML_MAPPING_END_EVENT || t == YAML_SEQUENCE_END_EVENT;
}

/* A second document, or nesting no config has: refused by the loader, at once. Returns
 * nonzero when the walk stops here (the line is in ix). */
static int walk_refused(dsg_cfg_index *ix, ix_walk *w, yaml_event_type_t t, int line)
{
    w->n_docs += t == YAML_DOCUMENT_START_EVENT;
    if (w->n_docs > 1 && !ix->second_doc_line)
        ix->second_doc_line = line;
    if (starts_node(t) && w->depth + 2 + w->too_deep > DSG_CFG_MAX_DEPTH && !ix->too_deep_line)
        ix->too_deep_line = line;
    return ix->second_doc_line || ix->too_deep_line;
}

/* Looks up an alias's anchored text (NULL if none) and records an anchored scalar. */
static const char *walk_anchors(ix_walk *w, const yaml_event_t *ev)
{
    const char *alias_text = NULL;
    if (ev->type == YAML_ALIAS_EVENT)
        for (int a = w->n_anchors - 1; a >= 0 && !alias_text; a--)
            if (strcmp(w->anchors[a].name, (const char *)ev->data.alias.anchor) == 0)
                alias_text = w->anchors[a].text;
    if (ev->type == YAML_SCALAR_EVENT && ev->data.scalar.anchor && w->n_anchors < IX_ANCHORS) {
        snprintf(w->anchors[w->n_anchors].name, sizeof w->anchors[0].name, "%s",
                 (const char *)ev->data.scalar.anchor);
        snprintf(w->anchors[w->n_anchors++].text, sizeof w->anchors[0].text, "%s",
                 (const char *)ev->data.scalar.value);
    }
    return alias_text;
}

/* Indexes a node inside the current container: a mapping key, or a value (of a key or of
 * a sequence) whose path goes into here. Returns whether the node is a value. */
static int walk_node(dsg_cfg_index *ix, ix_walk *w, const yaml_event_t *ev, const char *alias_text,
                     int line, char here[160])
{
    yaml_event_type_t t = ev->type;
    if (w->depth < 0 || w->too_deep ||
        !(t == YAML_SCALAR_EVENT || t == YAML_ALIAS_EVENT || starts_node(t)))
        return 0;
    int is_value = 0;
    if (w->st[w->depth].is_map && w->st[w->depth].want_key && t == YAML_SCALAR_EVENT) {
        snprintf(w->key_path, sizeof w->key_path, "%s%s%s", w->st[w->depth].path,
                 w->st[w->depth].path[0] ? "." : "", (const char *)ev->data.scalar.value);
        index_add(ix, w->key_path, line);
        w->st[w->depth].want_key = 0;
    } else if (w->st[w->depth].is_map) {
        snprintf(here, 160, "%s", w->key_path);
        w->st[w->depth].want_key = 1;
        is_value = 1;
    } else {
        snprintf(here, 160, "%s[%d]", w->st[w->depth].path, w->st[w->depth].seq_i++);
        index_add(ix, here, line);
        is_value = 1;
    }
    if (is_value && t == YAML_SCALAR_EVENT)
        index_value(ix, here, (const char *)ev->data.scalar.value);
    if (is_value && alias_text)
        index_value(ix, here, alias_text);
    /* A C string ends at a NUL: the name would be cut short without a word. */
    if (is_value && t == YAML_SCALAR_EVENT && !ix->nul_path[0] &&
        strlen((const char *)ev->data.scalar.value) != ev->data.scalar.length)
        snprintf(ix->nul_path, sizeof ix->nul_path, "%s", here);
    return is_value;
}

/* Opens or closes a container; `here` is the path of a container that is a value. */
static void walk_nest(ix_walk *w, yaml_event_type_t t, int is_value, const char *here)
{
    if (starts_node(t) && (w->depth + 1 >= IX_DEPTH || w->too_deep)) {
        w->too_deep++; /* nesting no config has: not indexed, but balanced */
    } else if (starts_node(t)) {
        w->depth++;
        snprintf(w->st[w->depth].path, sizeof w->st[w->depth].path, "%s", is_value ? here : "");
        w->st[w->depth].is_map = t == YAML_MAPPING_START_EVENT;
        w->st[w->depth].want_key = 1;
        w->st[w->depth].seq_i = 0;
    } else if (ends_node(t) && w->too_deep) {
        w->too_deep--;
    } else if (ends_node(t) && w->depth >= 0) {
        w->depth--;
    }
}

void dsg_cfg_index_build(const char *yaml, size_t len, dsg_cfg_index *ix)
{
    yaml_parser_t parser;
    if (!yaml_parser_initialize(&parser))
        return;
    yaml_parser_set_input_string(&parser, (const unsigned char *)yaml, len);
    ix_walk w;
    memset(&w, 0, sizeof w);
    w.depth = -1;
    for (;;) {
        yaml_event_t ev;
        if (!yaml_parser_parse(&parser, &ev))
            break;
        yaml_event_type_t t = ev.type;
        int line = (int)ev.start_mark.line + 1;
        if (walk_refused(ix, &w, t, line)) {
            yaml_event_delete(&ev);
            break;
        }
        const char *alias_text = walk_anchors(&w, &ev);
        char here[160] = "";
        int is_value = walk_node(ix, &w, &ev, alias_text, line, here);
        walk_nest(&w, t, is_value, here);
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
