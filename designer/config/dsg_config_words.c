/* libcyaml's reasons in the words of a config's author: the keys or values allowed where
 * one was wrong, with the nearest of them ("did you mean"), and what a list or a mapping
 * should look like. */
#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dsg_config_impl.h"

int dsg_cfg_edit_distance(const char *a, const char *b)
{
    enum { MAX = 64 };
    size_t na = strlen(a), nb = strlen(b);
    if (na >= MAX || nb >= MAX)
        return 99;
    int row[MAX + 1];
    for (size_t j = 0; j <= nb; j++)
        row[j] = (int)j;
    for (size_t i = 1; i <= na; i++) {
        int diag = row[0];
        row[0] = (int)i;
        for (size_t j = 1; j <= nb; j++) {
            int same = tolower((unsigned char)a[i - 1]) == tolower((unsigned char)b[j - 1]);
            int best = diag + !same;
            if (row[j] + 1 < best)
                best = row[j] + 1;
            if (row[j - 1] + 1 < best)
                best = row[j - 1] + 1;
            diag = row[j];
            row[j] = best;
        }
    }
    return row[nb];
}

/* The word of list[0..n) nearest to w within edit distance 2, NULL when none is. */
static const char *nearest(const char *w, const char *const *list, int n)
{
    const char *best = NULL;
    int best_d = 3;
    for (int i = 0; i < n; i++) {
        int d = dsg_cfg_edit_distance(w, list[i]);
        if (d < best_d) {
            best_d = d;
            best = list[i];
        }
    }
    return best;
}

enum { WORDS_MAX = 40 };

/* Appends "; did you mean `x`?" or "; WHAT: a, b, c" to out. */
static void suggest(char *out, size_t len, const char *w, const char *const *list, int n,
                    const char *what)
{
    size_t at = strlen(out);
    const char *near = nearest(w, list, n);
    if (near) {
        snprintf(out + at, len - at, "; did you mean `%s`?", near);
        return;
    }
    at += (size_t)snprintf(out + at, len - at, "; %s", what);
    for (int i = 0; i < n && at < len; i++)
        at += (size_t)snprintf(out + at, len - at, "%s%s", i ? ", " : " ", list[i]);
}

static void unknown_key(const dsg_cfg_ctx *c, const char *map_path, const char *key, char *out,
                        size_t len)
{
    snprintf(out, len, "unknown key '%s'", key);
    const cyaml_schema_value_t *v = dsg_cfg_schema_at(c->schema, map_path, NULL);
    if (!v || v->type != CYAML_MAPPING)
        return;
    const char *keys[WORDS_MAX];
    int n = 0;
    for (const cyaml_schema_field_t *f = v->mapping.fields; f->key && n < WORDS_MAX; f++)
        keys[n++] = f->key;
    suggest(out, len, key, keys, n, map_path[0] ? "the keys here are" : "the sections are");
}

static void bad_enum(const dsg_cfg_ctx *c, const char *path, const char *value, char *out,
                     size_t len)
{
    const cyaml_schema_field_t *f = NULL;
    const cyaml_schema_value_t *v = dsg_cfg_schema_at(c->schema, path, &f);
    snprintf(out, len, "'%s' is not allowed", value);
    if (!v || v->type != CYAML_ENUM)
        return;
    const char *names[WORDS_MAX];
    int n = 0;
    for (uint32_t i = 0; i < v->enumeration.count && n < WORDS_MAX; i++)
        names[n++] = v->enumeration.strings[i].str;
    snprintf(out, len, "'%s' is not one of", value);
    for (int i = 0; i < n; i++) {
        size_t at = strlen(out);
        snprintf(out + at, len - at, "%s%s", i ? ", " : " ", names[i]);
    }
    const char *near = nearest(value, names, n);
    if (near) {
        size_t at = strlen(out);
        snprintf(out + at, len - at, "; did you mean `%s`?", near);
    }
}

/* "Expecting SEQUENCE, got event: SCALAR": what the place wants, in words. */
static void wrong_shape(const dsg_cfg_ctx *c, const char *path, const char *reason, char *out,
                        size_t len)
{
    const char *got = strstr(reason, "got event: ");
    got = got ? got + strlen("got event: ") : "";
    const char *was = strncmp(got, "SCALAR", 6) == 0     ? "a single value"
                      : strncmp(got, "MAPPING", 7) == 0  ? "a mapping"
                      : strncmp(got, "SEQUENCE", 8) == 0 ? "a list"
                                                         : "something else";
    const char *key = strrchr(path, '.');
    key = key ? key + 1 : path;
    const char *text = c->ix ? dsg_cfg_index_text(c->ix, path) : NULL;
    if (strstr(reason, "Expecting SEQUENCE") && strstr(path, ".sweep.") && text && text[0])
        snprintf(out, len, "expected a list of values, got %s: write `%s: [%s]` or `%s: [a, b, c]`",
                 was, key, text, key);
    else if (strstr(reason, "Expecting SEQUENCE") && strstr(path, ".sweep."))
        snprintf(out, len, "expected a list of values, got %s: write `%s: [a, b, c]`", was, key);
    else if (strstr(reason, "Expecting SEQUENCE"))
        snprintf(out, len, "expected a list (`[a, b]` or `- a` lines), got %s", was);
    else if (strstr(reason, "Expecting MAPPING"))
        snprintf(out, len, "expected a mapping of keys (`{ key: value }`), got %s", was);
    else
        snprintf(out, len, "expected a single value, got %s", was);
}

void dsg_cfg_in_words(const dsg_cfg_ctx *c, const char *map_path, const char *key,
                      const char *reason, char *out, size_t len)
{
    const char *colon = strrchr(reason, ':');
    const char *what = colon ? colon + 2 - (colon[1] != ' ') : "";
    char value[96];
    snprintf(value, sizeof value, "%s", what);
    size_t vl = strlen(value);
    if (vl >= 2 && value[0] == '\'' && value[vl - 1] == '\'') {
        memmove(value, value + 1, strlen(value));
        value[strlen(value) - 1] = '\0';
    }
    unsigned a = 0, b = 0;
    if (strstr(reason, "Unexpected key") && c->schema)
        unknown_key(c, map_path, key, out, len);
    else if (strstr(reason, "Invalid ENUM value") && c->schema)
        bad_enum(c, map_path, value, out, len);
    else if (strstr(reason, "Expecting "))
        wrong_shape(c, map_path, reason, out, len);
    else if (strstr(reason, "Invalid FLOAT value"))
        snprintf(out, len, "'%s' is not a number", value);
    else if (strstr(reason, "Invalid INT value") || strstr(reason, "Invalid UINT value"))
        snprintf(out, len, "'%s' is not a whole number", value);
    else if (strstr(reason, "Missing required"))
        snprintf(out, len, "missing: this place needs `%s`", key);
    else if (sscanf(reason, "STRING length > %u", &b) == 1)
        snprintf(out, len, "is too long: at most %u characters", b);
    else if (sscanf(reason, "STRING length < %u", &b) == 1)
        snprintf(out, len, "is too short: at least %u character%s", b, b == 1 ? "" : "s");
    else if (strncmp(reason, "libyaml: ", 9) == 0)
        snprintf(out, len, "the YAML does not parse here: %s (a bracket or quote left open?)",
                 reason + 9);
    else if (sscanf(reason, "Insufficient entries (%u of %u min)", &a, &b) == 2)
        snprintf(out, len, "has %u entries; it needs at least %u", a, b);
    else if (sscanf(reason, "Excessive entries (%u max)", &b) == 1)
        snprintf(out, len, "has too many entries; at most %u", b);
    else
        snprintf(out, len, "%s", reason);
}

/* libcyaml's log, caught, and its error as ours (file, line, key, the reason in words). */
void dsg_cfg_capture_log(cyaml_log_t level, void *ctx, const char *fmt, va_list args)
{
    dsg_cfg_cyaml_log *b = ctx;
    if (level < CYAML_LOG_ERROR)
        return;
    char msg[256];
    vsnprintf(msg, sizeof msg, fmt, args);
    msg[strcspn(msg, "\n")] = '\0';
    const char *in = strstr(msg, "in mapping field '");
    const char *ln = strstr(msg, "(line: ");
    if (in && b->n_trace < 8) {
        const char *k = in + strlen("in mapping field '");
        size_t n = strcspn(k, "'");
        snprintf(b->trace[b->n_trace], sizeof b->trace[0], "%.*s", (int)n, k);
        b->trace_line[b->n_trace++] = ln ? atoi(ln + 7) : 0;
    } else if (strstr(msg, "in sequence entry '") && b->n_trace < 8) {
        const char *k = strstr(msg, "in sequence entry '") + strlen("in sequence entry '");
        /* cyaml counts sequence entries from 1; paths here count from 0. */
        snprintf(b->trace[b->n_trace], sizeof b->trace[0], "[%d]", atoi(k) - 1);
        b->trace_line[b->n_trace++] = ln ? atoi(ln + 7) : 0;
    } else if (!b->first[0] && strncmp(msg, "  in", 4) != 0) {
        snprintf(b->first, sizeof b->first, "%s", strncmp(msg, "Load: ", 6) ? msg : msg + 6);
    }
}

void dsg_cfg_cyaml_message(const dsg_cfg_ctx *c, const dsg_cfg_cyaml_log *b, cyaml_err_t e)
{
    char path[160] = "";
    /* A missing field is found at the end of its mapping, after the last field read. */
    int innermost = 0;
    if (strstr(b->first, "Missing required") && b->n_trace > 0 && b->trace[0][0] != '[')
        innermost = 1;
    for (int i = b->n_trace - 1; i >= innermost; i--) {
        size_t n = strlen(path);
        snprintf(path + n, sizeof path - n, "%s%s", (b->trace[i][0] != '[' && n) ? "." : "",
                 b->trace[i]);
    }
    const char *reason = b->first[0] ? b->first : cyaml_strerror(e);
    /* A list of the wrong length is the list's fault, not its last entry's. */
    size_t pl = strlen(path);
    if ((strstr(reason, "entries") || strstr(reason, "Sequence")) && pl && path[pl - 1] == ']')
        *strrchr(path, '[') = '\0';
    /* An unexpected or missing key names itself: append it to the path. */
    const char *colon = strrchr(reason, ':');
    char key[96] = "";
    if (colon && (strstr(reason, "Unexpected key") || strstr(reason, "Missing required")))
        snprintf(key, sizeof key, "%s", colon + 2);
    char full[256];
    snprintf(full, sizeof full, "%s%s%s", path, (path[0] && key[0]) ? "." : "", key);
    int line = b->n_trace > innermost ? b->trace_line[innermost] : 0;
    if (key[0] && strstr(reason, "Unexpected key")) {
        int l2 = dsg_cfg_index_line(c->ix, full);
        if (l2)
            line = l2;
    }
    char dup[160];
    if (strstr(reason, "already seen")) {
        /* cyaml stops on the event before the repeated key: name the repeat's line. */
        int first = dsg_cfg_index_line(c->ix, full), last = dsg_cfg_index_last_line(c->ix, full);
        line = last ? last : line;
        snprintf(dup, sizeof dup, "given twice (first on line %d)", first);
        reason = dup;
    }
    char words[400];
    if (!strstr(reason, "given twice")) {
        dsg_cfg_in_words(c, path, key, reason, words, sizeof words);
        reason = words;
    }
    if (line == 0)
        line = 1; /* the top-level mapping starts the document */
    snprintf(c->err, c->errlen, "%s:%d: key '%s': %s", c->source, line,
             full[0] ? full : "(document)", reason);
}
