/* The public API (include/gaitdesign.h), through the shared library alone: a run in memory
 * writes no file and returns what a run into a directory writes; a bad config's code and
 * message are the command line's; a gait built in code is the gait of a config; misuse,
 * a stop mid-run and two runs in two threads. GD_TEST_FILTER=NAME runs one test (the
 * valgrind run takes the stop). */
#include <math.h>
#include <pthread.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmocka.h>

#include "gaitdesign.h"

/* Two walking gaits, every stage on, small enough for a unit test. */
static const char small_yaml[] = "library: api\n"
                                 "ocp: { intervals: 30 }\n"
                                 "analysis: { resonance: { points: 5 }, margins: false }\n"
                                 "animation: { cycles: 0 }\n"
                                 "gaits:\n"
                                 "  - { name: w1, type: walking, alpha: 0.4, F_w: 100 }\n"
                                 "  - { name: w2, type: walking, alpha: 0.4, F_w: 150 }\n";

static gd_config *small_config(void)
{
    gd_config *cfg = NULL;
    char err[512];
    int st =
        gd_config_from_text(small_yaml, sizeof small_yaml - 1, "<small>", &cfg, err, sizeof err);
    if (st)
        fail_msg("%s", err);
    return cfg;
}

static gd_run_options one_job(void)
{
    gd_run_options o;
    gd_run_options_init(&o);
    o.jobs = 1;
    return o;
}

static int is_timing(const char *column)
{
    size_t n = strlen(column);
    return n > 3 && strcmp(column + n - 3, "_ms") == 0;
}

static void test_memory_run_writes_no_file(void **state)
{
    (void)state;
    char dir[] = "/tmp/gd-test-api-XXXXXX", cwd[4096];
    assert_non_null(mkdtemp(dir));
    assert_non_null(getcwd(cwd, sizeof cwd));
    assert_int_equal(chdir(dir), 0);
    gd_config *cfg = small_config();
    gd_run_options o = one_job();
    gd_results *res;
    char err[512];
    assert_int_equal(gd_run(cfg, &o, &res, err, sizeof err), GD_OK);
    assert_int_equal(chdir(cwd), 0);
    assert_int_equal(rmdir(dir), 0); /* fails when the run left anything in it */
    assert_int_equal(gd_results_n_gaits(res), 2);
    gd_table t;
    assert_int_equal(gd_results_table(res, 0, "cycle", &t, err, sizeof err), GD_OK);
    assert_true(t.n_rows > 100);
    gd_results_free(res);
    gd_config_free(cfg);
}

/* Every cell of two tables equal, as text. */
static void assert_tables_equal(const gd_table *a, const gd_table *b)
{
    assert_int_equal(a->n_rows, b->n_rows);
    assert_int_equal(a->n_cols, b->n_cols);
    for (int j = 0; j < a->n_cols; j++)
        assert_string_equal(a->columns[j], b->columns[j]);
    for (size_t k = 0; k < (size_t)a->n_rows * a->n_cols; k++)
        assert_string_equal(a->cells[k], b->cells[k]);
}

/* A run in memory and a run into a directory: the same cells (timings aside) and the same
 * tables, the directory's read back from the files it published. */
static void test_memory_equals_directory(void **state)
{
    (void)state;
    char dir[] = "/tmp/gd-test-api-XXXXXX", out[64], err[512];
    assert_non_null(mkdtemp(dir));
    snprintf(out, sizeof out, "%s/o", dir);
    gd_config *cfg = small_config();
    gd_run_options o = one_job();
    gd_results *mem, *files;
    assert_int_equal(gd_run(cfg, &o, &mem, err, sizeof err), GD_OK);
    o.out = out;
    assert_int_equal(gd_run(cfg, &o, &files, err, sizeof err), GD_OK);
    for (int i = 0; i < 2; i++) {
        for (int j = 0; j < gd_results_n_columns(mem); j++)
            if (!is_timing(gd_results_column_name(mem, j)))
                assert_string_equal(gd_results_text(mem, i, j), gd_results_text(files, i, j));
        const char *name;
        int n = 0;
        for (int k = 0; (name = gd_results_table_name(mem, i, k)); k++, n++) {
            gd_table a, b;
            assert_int_equal(gd_results_table(mem, i, name, &a, err, sizeof err), GD_OK);
            assert_int_equal(gd_results_table(files, i, name, &b, err, sizeof err), GD_OK);
            assert_tables_equal(&a, &b);
        }
        assert_int_equal(n, 5); /* cycle, track, track_cycles, resonance, floquet */
    }
    gd_results_free(mem);
    gd_results_free(files);
    gd_config_free(cfg);
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    assert_int_equal(system(cmd), 0);
}

/* Two worker processes send each gait's files back after its row: the same cells and
 * tables as one job. */
static void test_memory_jobs_two_equals_one(void **state)
{
    (void)state;
    gd_config *cfg = small_config();
    gd_run_options o = one_job();
    gd_results *one, *two;
    char err[512];
    assert_int_equal(gd_run(cfg, &o, &one, err, sizeof err), GD_OK);
    o.jobs = 2;
    assert_int_equal(gd_run(cfg, &o, &two, err, sizeof err), GD_OK);
    for (int i = 0; i < 2; i++) {
        for (int j = 0; j < gd_results_n_columns(one); j++)
            if (!is_timing(gd_results_column_name(one, j)))
                assert_string_equal(gd_results_text(one, i, j), gd_results_text(two, i, j));
        const char *name;
        int k = 0;
        for (; (name = gd_results_table_name(one, i, k)); k++) {
            gd_table a, b;
            assert_int_equal(gd_results_table(one, i, name, &a, err, sizeof err), GD_OK);
            assert_int_equal(gd_results_table(two, i, name, &b, err, sizeof err), GD_OK);
            assert_tables_equal(&a, &b);
        }
        assert_null(gd_results_table_name(two, i, k));
        assert_non_null(gd_results_controller(two, i));
        assert_string_equal(gd_results_controller(one, i), gd_results_controller(two, i));
    }
    gd_results_free(one);
    gd_results_free(two);
    gd_config_free(cfg);
}

/* The summary's columns are summary.csv's header, in order. */
static void test_columns_are_the_summary_header(void **state)
{
    (void)state;
    char dir[] = "/tmp/gd-test-api-XXXXXX", out[64], path[96], err[512];
    assert_non_null(mkdtemp(dir));
    snprintf(out, sizeof out, "%s/o", dir);
    gd_config *cfg = small_config();
    gd_run_options o = one_job();
    o.out = out;
    gd_results *res;
    assert_int_equal(gd_analyze(cfg, &o, &res, err, sizeof err), GD_OK);
    snprintf(path, sizeof path, "%s/analysis.csv", out);
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    char line[8192];
    assert_non_null(fgets(line, sizeof line, f));
    fclose(f);
    line[strcspn(line, "\n")] = '\0';
    char joined[8192] = "";
    for (int j = 0; j < gd_results_n_columns(res); j++)
        snprintf(joined + strlen(joined), sizeof joined - strlen(joined), "%s%s", j ? "," : "",
                 gd_results_column_name(res, j));
    assert_string_equal(joined, line);
    int w = gd_results_column_index(res, "omega_lin");
    assert_true(w >= 0);
    assert_string_equal(gd_results_column_unit(res, w), "rad/s");
    assert_true(gd_results_column_is_number(res, w));
    assert_false(gd_results_column_is_number(res, gd_results_column_index(res, "gait")));
    gd_results_free(res);
    gd_config_free(cfg);
    snprintf(line, sizeof line, "rm -rf %s", dir);
    assert_int_equal(system(line), 0);
}

/* The command line's stderr line for a config file, and its exit status. */
static int cli_error(const char *path, char *line, size_t len)
{
    char cmd[1024];
    snprintf(cmd, sizeof cmd, "%s analyze %s --out /nonexistent/never 2>&1 >/dev/null",
             GD_GAITDESIGN, path);
    FILE *p = popen(cmd, "r");
    if (!p)
        return -1;
    if (!fgets(line, (int)len, p))
        line[0] = '\0';
    line[strcspn(line, "\n")] = '\0';
    int st = pclose(p);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static void test_bad_config_is_the_cli_message(void **state)
{
    (void)state;
    char path[] = "/tmp/gd-test-api-XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    static const char bad[] = "library: bad\ngaits:\n  - { name: w, type: walking, alpha: 7, "
                              "F_w: 100 }\n";
    assert_int_equal(write(fd, bad, sizeof bad - 1), (ssize_t)(sizeof bad - 1));
    close(fd);
    gd_config *cfg = (gd_config *)&cfg;
    char err[1024], line[1200], want[1200];
    assert_int_equal(gd_config_from_file(path, &cfg, err, sizeof err), GD_EINPUT);
    assert_null(cfg);
    assert_non_null(strstr(err, ":3: key 'gaits[0].alpha'"));
    assert_int_equal(cli_error(path, line, sizeof line), 2);
    snprintf(want, sizeof want, "gaitdesign: %s", err);
    assert_string_equal(line, want);
    unlink(path);
}

/* A gait built in code is the gait of the config a user writes for it. */
static void test_gait_from_code_is_the_config_gait(void **state)
{
    (void)state;
    static const char yaml[] = "library: y\n"
                               "gaits:\n"
                               "  - { name: w, type: walking, alpha: 0.4, F_w: 100 }\n"
                               "analysis: { resonance: { points: 0 }, floquet: false, margins: "
                               "false }\n";
    gd_model m = gd_model_nominal();
    gd_gait g = gd_gait_walking("w", 0.4, 100.0);
    gd_config *a, *b;
    char err[512];
    assert_int_equal(gd_config_from_gait(&m, &g, &a, err, sizeof err), GD_OK);
    assert_int_equal(gd_config_from_text(yaml, sizeof yaml - 1, NULL, &b, err, sizeof err), GD_OK);
    gd_run_options o = one_job();
    gd_results *ra, *rb;
    assert_int_equal(gd_analyze(a, &o, &ra, err, sizeof err), GD_OK);
    assert_int_equal(gd_analyze(b, &o, &rb, err, sizeof err), GD_OK);
    for (int j = 0; j < gd_results_n_columns(ra); j++)
        assert_string_equal(gd_results_text(ra, 0, j), gd_results_text(rb, 0, j));
    gd_results_free(ra);
    gd_results_free(rb);
    gd_config_free(a);
    gd_config_free(b);
}

static void test_bad_gait_from_code_names_its_key(void **state)
{
    (void)state;
    gd_model m = gd_model_nominal();
    gd_gait g = gd_gait_walking("w", 3.0, 100.0);
    gd_config *c;
    char err[512];
    assert_int_equal(gd_config_from_gait(&m, &g, &c, err, sizeof err), GD_EINPUT);
    assert_non_null(strstr(err, "gaits[0].alpha"));
    m.leg_mass = -1.0;
    g.alpha = 0.4;
    assert_int_equal(gd_config_from_gait(&m, &g, &c, err, sizeof err), GD_EINPUT);
    assert_non_null(strstr(err, "model.leg_mass"));
}

static void test_null_handles_are_misuse(void **state)
{
    (void)state;
    char err[256];
    gd_results *res = (gd_results *)&res;
    assert_int_equal(gd_run(NULL, NULL, &res, err, sizeof err), GD_EMISUSE);
    assert_null(res);
    assert_int_equal(gd_config_from_file(NULL, NULL, NULL, 0), GD_EMISUSE);
    assert_int_equal(gd_results_n_gaits(NULL), 0);
    assert_null(gd_results_text(NULL, 0, 0));
    assert_true(isnan(gd_results_number(NULL, 0, 0)));
    assert_int_equal(gd_results_table(NULL, 0, "cycle", NULL, err, sizeof err), GD_EMISUSE);
    gd_results_free(NULL);
    gd_config_free(NULL);
}

/* The stop flag set when the first gait has finished: the run ends stopped, with no
 * results and nothing held (the valgrind run checks the last). */
typedef struct {
    volatile sig_atomic_t *stop;
    int calls;
} stopper;

static void stop_after_first(void *ctx, int gait, int n_done, int n_total, const char *status,
                             double wall_ms)
{
    (void)gait, (void)n_done, (void)n_total, (void)status, (void)wall_ms;
    stopper *s = ctx;
    s->calls++;
    *s->stop = 1;
}

static void test_stop_mid_run_returns_stopped(void **state)
{
    (void)state;
    gd_config *cfg = small_config();
    volatile sig_atomic_t stop = 0;
    stopper s = {.stop = &stop};
    gd_run_options o = one_job();
    o.stop = &stop;
    o.progress = stop_after_first;
    o.progress_ctx = &s;
    gd_results *res = (gd_results *)&res;
    char err[512];
    assert_int_equal(gd_run(cfg, &o, &res, err, sizeof err), GD_ESTOPPED);
    assert_null(res);
    assert_int_equal(s.calls, 1);
    gd_config_free(cfg);
}

/* Two runs of one config in two threads give what one run gives. */
typedef struct {
    const gd_config *cfg;
    gd_results *res;
    int st;
} thread_run;

static void *run_thread(void *arg)
{
    thread_run *t = arg;
    gd_run_options o = one_job();
    char err[512];
    t->st = gd_run(t->cfg, &o, &t->res, err, sizeof err);
    return NULL;
}

static void test_two_threads_give_one_run(void **state)
{
    (void)state;
    gd_config *cfg = small_config();
    thread_run one = {.cfg = cfg}, t[2] = {{.cfg = cfg}, {.cfg = cfg}};
    run_thread(&one);
    pthread_t th[2];
    for (int k = 0; k < 2; k++)
        assert_int_equal(pthread_create(&th[k], NULL, run_thread, &t[k]), 0);
    for (int k = 0; k < 2; k++)
        pthread_join(th[k], NULL);
    for (int k = 0; k < 2; k++) {
        assert_int_equal(t[k].st, GD_OK);
        for (int i = 0; i < 2; i++)
            for (int j = 0; j < gd_results_n_columns(one.res); j++)
                if (!is_timing(gd_results_column_name(one.res, j)))
                    assert_string_equal(gd_results_text(one.res, i, j),
                                        gd_results_text(t[k].res, i, j));
        gd_results_free(t[k].res);
    }
    gd_results_free(one.res);
    gd_config_free(cfg);
}

int main(void)
{
    const char *only = getenv("GD_TEST_FILTER");
    if (only)
        cmocka_set_test_filter(only);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_memory_run_writes_no_file),
        cmocka_unit_test(test_memory_equals_directory),
        cmocka_unit_test(test_memory_jobs_two_equals_one),
        cmocka_unit_test(test_columns_are_the_summary_header),
        cmocka_unit_test(test_bad_config_is_the_cli_message),
        cmocka_unit_test(test_gait_from_code_is_the_config_gait),
        cmocka_unit_test(test_bad_gait_from_code_names_its_key),
        cmocka_unit_test(test_null_handles_are_misuse),
        cmocka_unit_test(test_stop_mid_run_returns_stopped),
        cmocka_unit_test(test_two_threads_give_one_run),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
