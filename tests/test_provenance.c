/* Provenance files (SPEC 9.6): run.yaml read back by libyaml's parser gives the command
 * line, however it is quoted, and the other fields as written; config.yaml is the config
 * text byte for byte. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <yaml.h>

#include <cmocka.h>

#include "dsg_provenance.h"

enum { MAX_ITEMS = 64 };

/* A flat map of run.yaml: key -> scalar, or key -> sequence of scalars. */
typedef struct {
    char key[MAX_ITEMS][64];
    char value[MAX_ITEMS][256];
    int n;
    char seq[MAX_ITEMS][256]; /* the items of the sequence under seq_key */
    int n_seq;
    char seq_key[64];
} flat_yaml;

static void read_back(const char *path, flat_yaml *y)
{
    memset(y, 0, sizeof *y);
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    yaml_parser_t p;
    assert_true(yaml_parser_initialize(&p));
    yaml_parser_set_input_file(&p, f);
    int depth = 0, in_seq = 0, want_key = 1;
    char key[64] = "";
    for (;;) {
        yaml_event_t ev;
        assert_true(yaml_parser_parse(&p, &ev));
        yaml_event_type_t t = ev.type;
        if (t == YAML_MAPPING_START_EVENT) {
            depth++;
        } else if (t == YAML_SEQUENCE_START_EVENT) {
            in_seq = 1;
            snprintf(y->seq_key, sizeof y->seq_key, "%s", key);
        } else if (t == YAML_SEQUENCE_END_EVENT) {
            in_seq = 0;
            want_key = 1;
        } else if (t == YAML_SCALAR_EVENT && depth == 1) {
            const char *v = (const char *)ev.data.scalar.value;
            if (in_seq) {
                snprintf(y->seq[y->n_seq++], sizeof y->seq[0], "%s", v);
            } else if (want_key) {
                snprintf(key, sizeof key, "%s", v);
                want_key = 0;
            } else {
                snprintf(y->key[y->n], sizeof y->key[0], "%s", key);
                snprintf(y->value[y->n++], sizeof y->value[0], "%s", v);
                want_key = 1;
            }
        }
        yaml_event_delete(&ev);
        if (t == YAML_STREAM_END_EVENT)
            break;
    }
    yaml_parser_delete(&p);
    fclose(f);
}

static const char *field(const flat_yaml *y, const char *key)
{
    for (int i = 0; i < y->n; i++)
        if (strcmp(y->key[i], key) == 0)
            return y->value[i];
    return NULL;
}

static void make_dir(char *dir, size_t len)
{
    snprintf(dir, len, "/tmp/gd-prov-XXXXXX");
    assert_non_null(mkdtemp(dir));
}

static void test_run_record_round_trip(void **state)
{
    (void)state;
    char *argv[] = {"gaitdesign",
                    "run",
                    "my lib: v2.yaml",
                    "--out",
                    "\"quoted\" dir",
                    "new\nline",
                    "'single' #x",
                    "- dash",
                    "yes",
                    "123",
                    "\xc3\xbcnic\xc3\xb6" /* NOLINT(bugprone-suspicious-missing-comma) */
                    "de",
                    "tab\there"};
    const int argc = sizeof argv / sizeof argv[0];
    dsg_config cfg = {.source = "lib.yaml", .library = "lib"};
    dsg_run_record r = {.argc = argc,
                        .argv = argv,
                        .shard = 2,
                        .n_shards = 5,
                        .start = 1797281135,
                        .end = 1797281200,
                        .status = "finished",
                        .n_gaits = 12,
                        .n_failed = 1};
    char dir[64], err[512], path[128];
    make_dir(dir, sizeof dir);
    assert_int_equal(dsg_write_run_record(dir, &cfg, &r, err, sizeof err), 0);
    snprintf(path, sizeof path, "%s/run.yaml", dir);
    flat_yaml y;
    read_back(path, &y);
    assert_string_equal(y.seq_key, "command");
    assert_int_equal(y.n_seq, argc);
    for (int i = 0; i < argc; i++)
        assert_string_equal(y.seq[i], argv[i]);
    assert_string_equal(field(&y, "tool"), "gaitdesign");
    assert_string_equal(field(&y, "version"), dsg_tool_version);
    assert_string_equal(field(&y, "commit"), dsg_tool_commit);
    assert_string_equal(field(&y, "shard"), "2/5");
    assert_string_equal(field(&y, "start"), "2026-12-14T20:45:35Z");
    assert_string_equal(field(&y, "end"), "2026-12-14T20:46:40Z");
    assert_string_equal(field(&y, "gaits"), "12");
    assert_string_equal(field(&y, "failed"), "1");
    char host[256];
    assert_int_equal(gethostname(host, sizeof host), 0);
    assert_string_equal(field(&y, "host"), host);
    unlink(path);
    rmdir(dir);
}

static void test_config_copy_is_exact(void **state)
{
    (void)state;
    const char *text = "# a comment, kept\r\nlibrary:   odd  \n"
                       "gaits:\n  - { name: w, type: free, alpha: 0.4 }   # trailing\n\n";
    dsg_config cfg;
    char err[512], dir[64], path[128];
    assert_int_equal(dsg_config_load_data(text, strlen(text), "t.yaml", &cfg, err, sizeof err), 0);
    make_dir(dir, sizeof dir);
    assert_int_equal(dsg_write_config_copy(dir, &cfg, err, sizeof err), 0);
    snprintf(path, sizeof path, "%s/config.yaml", dir);
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    char back[512];
    size_t n = fread(back, 1, sizeof back, f);
    fclose(f);
    assert_int_equal(n, strlen(text));
    assert_memory_equal(back, text, n);
    dsg_config_free(&cfg);
    unlink(path);
    rmdir(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_run_record_round_trip),
        cmocka_unit_test(test_config_copy_is_exact),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
