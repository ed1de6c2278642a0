/* The user guide's config reference is the schema's: every key the loader accepts (walked
 * in the libcyaml schema itself) has a row in README.md's reference table, and every row
 * names a key of the schema. A row's key may list alternatives in braces
 * (`ocp.smoothing[].{sigma_v, sigma_f}`); a gait key whose `sweep` cell says yes stands
 * for its `gaits[].sweep.` key too. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "dsg_config_impl.h"

enum { MAX_KEYS = 256, KEY_LEN = 96 };

typedef struct {
    char key[MAX_KEYS][KEY_LEN];
    int n;
} key_set;

static void add(key_set *s, const char *k)
{
    for (int i = 0; i < s->n; i++)
        if (strcmp(s->key[i], k) == 0)
            return;
    assert_true(s->n < MAX_KEYS);
    snprintf(s->key[s->n++], KEY_LEN, "%s", k);
}

static int has(const key_set *s, const char *k)
{
    for (int i = 0; i < s->n; i++)
        if (strcmp(s->key[i], k) == 0)
            return 1;
    return 0;
}

static void visit(const char *path, const cyaml_schema_field_t *f, void *ctx)
{
    (void)f;
    add(ctx, path);
}

/* `a.{b, c}` -> a.b and a.c (one brace group at most); into s. */
static void expand(const char *text, key_set *s)
{
    const char *open = strchr(text, '{'), *close = open ? strchr(open, '}') : NULL;
    if (!open || !close) {
        add(s, text);
        return;
    }
    char alt[KEY_LEN];
    for (const char *p = open + 1; p < close;) {
        while (*p == ' ' || *p == ',')
            p++;
        size_t n = strcspn(p, ",}");
        while (n && p[n - 1] == ' ')
            n--;
        snprintf(alt, sizeof alt, "%.*s%.*s%s", (int)(open - text), text, (int)n, p, close + 1);
        add(s, alt);
        p += strcspn(p, ",}");
    }
}

/* The table's keys: first cells `...` of the rows under "## Config reference"; the rows
 * whose fifth cell (sweep) is "yes" also into swept. */
static void read_table(key_set *keys, key_set *swept)
{
    FILE *f = fopen(GD_SOURCE_DIR "/README.md", "r");
    assert_non_null(f);
    char line[1024];
    int in = 0;
    while (fgets(line, sizeof line, f)) {
        if (strncmp(line, "## ", 3) == 0)
            in = strncmp(line, "## Config reference", 19) == 0;
        if (!in || strncmp(line, "| `", 3) != 0)
            continue;
        char key[KEY_LEN];
        snprintf(key, sizeof key, "%.*s", (int)strcspn(line + 3, "`"), line + 3);
        expand(key, keys);
        /* cells: key | type | unit | default | range | sweep | ... */
        const char *c = line;
        for (int bar = 0; bar < 5 && c; bar++)
            c = strchr(c + 1, '|');
        if (c && strncmp(c + 1, " yes ", 5) == 0) {
            key_set one = {.n = 0};
            expand(key, &one);
            for (int i = 0; i < one.n; i++)
                add(swept, one.key[i]);
        }
    }
    fclose(f);
}

static void test_reference_table_is_the_schema(void **state)
{
    (void)state;
    dsg_cfg_schema schema;
    dsg_cfg_schema_init(&schema);
    static key_set in_schema, in_table, swept;
    dsg_cfg_schema_walk(&schema, visit, &in_schema);
    read_table(&in_table, &swept);
    printf("schema: %d keys; README table: %d keys, %d of them sweepable\n", in_schema.n,
           in_table.n, swept.n);
    int missing = 0, extra = 0;
    const char *sweep_prefix = "gaits[].sweep.";
    for (int i = 0; i < in_schema.n; i++) {
        const char *k = in_schema.key[i];
        char as_gait[KEY_LEN];
        int covered = has(&in_table, k);
        if (!covered && strncmp(k, sweep_prefix, strlen(sweep_prefix)) == 0) {
            snprintf(as_gait, sizeof as_gait, "gaits[].%s", k + strlen(sweep_prefix));
            covered = has(&swept, as_gait);
        }
        if (!covered) {
            printf("in the schema, not in README.md's table: %s\n", k);
            missing++;
        }
    }
    for (int i = 0; i < in_table.n; i++)
        if (!has(&in_schema, in_table.key[i])) {
            printf("in README.md's table, not in the schema: %s\n", in_table.key[i]);
            extra++;
        }
    for (int i = 0; i < swept.n; i++) {
        char as_sweep[KEY_LEN];
        snprintf(as_sweep, sizeof as_sweep, "%s%s", sweep_prefix, swept.key[i] + 8);
        if (!has(&in_schema, as_sweep)) {
            printf("README.md says it sweeps, the schema has no %s\n", as_sweep);
            extra++;
        }
    }
    assert_true(in_schema.n > 40);
    assert_int_equal(missing, 0);
    assert_int_equal(extra, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_reference_table_is_the_schema)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
