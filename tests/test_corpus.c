/* The fuzzer's seed corpus (valid and broken configs) and every input it has crashed on
 * (tests/fuzz/regressions): each loads, or fails with a message naming its file and line,
 * without a crash (and, in the sanitizer build, without a memory error or a leak). */
#include <dirent.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "dsg_config.h"

static int load_dir(const char *sub, int *n_ok, int *n_bad)
{
    char dir[1024];
    snprintf(dir, sizeof dir, "%s/%s", GD_FUZZ_DIR, sub);
    DIR *d = opendir(dir);
    if (!d)
        return -1;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (e->d_name[0] == '.')
            continue;
        char path[2048];
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        dsg_config cfg;
        char err[1024] = "";
        if (dsg_config_load_file(path, &cfg, err, sizeof err) == 0) {
            assert_true(cfg.n_gaits >= 1);
            dsg_config_free(&cfg);
            (*n_ok)++;
        } else {
            printf("  %s: %s\n", e->d_name, err);
            /* The message starts with the file's name. */
            assert_int_equal(strncmp(err, path, strlen(path)), 0);
            (*n_bad)++;
        }
    }
    closedir(d);
    return 0;
}

static void test_corpus_loads_or_fails_cleanly(void **state)
{
    (void)state;
    int ok = 0, bad = 0;
    assert_int_equal(load_dir("corpus", &ok, &bad), 0);
    assert_int_equal(load_dir("regressions", &ok, &bad), 0);
    printf("corpus: %d valid, %d rejected\n", ok, bad);
    /* The seeds hold both kinds. */
    assert_true(ok >= 3 && bad >= 5);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_corpus_loads_or_fails_cleanly)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
