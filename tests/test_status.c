/* The status table (dsg_status.h): every code has its entry, every text parses back to its
 * code, and the texts other modules write (the solver's, the simulator's) land on theirs. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include <IpStdCInterface.h>
#include <cmocka.h>

#include "dsg_status.h"
#include "ocp_nlp_impl.h"

static void test_table_has_every_code_in_order(void **state)
{
    (void)state;
    for (int c = 0; c < DSG_N_STATUS; c++) {
        assert_int_equal(dsg_status_table[c].code, c);
        assert_non_null(dsg_status_table[c].text);
        assert_ptr_equal(dsg_status_text((dsg_status)c), dsg_status_table[c].text);
    }
}

static void test_texts_are_distinct(void **state)
{
    (void)state;
    for (int a = 0; a < DSG_N_STATUS; a++)
        for (int b = a + 1; b < DSG_N_STATUS; b++)
            assert_string_not_equal(dsg_status_text((dsg_status)a), dsg_status_text((dsg_status)b));
}

static void test_each_text_parses_back_to_its_code(void **state)
{
    (void)state;
    for (int c = 0; c < DSG_N_STATUS; c++) {
        char buf[128];
        assert_int_equal(dsg_status_write(buf, sizeof buf, (dsg_status)c, NULL), c);
        assert_string_equal(buf, dsg_status_text((dsg_status)c));
        if (dsg_status_parse(buf) != (dsg_status)c)
            printf("%s: parsed as %d, not %d\n", buf, (int)dsg_status_parse(buf), c);
        assert_int_equal(dsg_status_parse(buf), c);
    }
}

/* A prefix kind with its details (a file's name, the solver's text) stays its kind. */
static void test_prefix_text_with_details_parses_to_its_code(void **state)
{
    (void)state;
    for (int c = 0; c < DSG_N_STATUS; c++) {
        if (!dsg_status_table[c].prefix)
            continue;
        char buf[128];
        dsg_status_write(buf, sizeof buf, (dsg_status)c, "x/y.csv: No space left on device");
        assert_int_equal(dsg_status_parse(buf), c);
    }
}

/* The solver's texts (ocp_store_results, ocp_halted) and their codes. */
static void test_solver_texts_land_on_their_codes(void **state)
{
    (void)state;
    char buf[96];
    snprintf(buf, sizeof buf, "ipopt:%s", ocp_ipopt_status_name(Maximum_Iterations_Exceeded));
    assert_int_equal(dsg_status_parse(buf), DSG_STATUS_IPOPT_MAX_ITER);
    snprintf(buf, sizeof buf, "ipopt:%s", ocp_ipopt_status_name(Infeasible_Problem_Detected));
    assert_int_equal(dsg_status_parse(buf), DSG_STATUS_IPOPT);
    volatile sig_atomic_t stop = 1;
    ocp_options o = ocp_options_default();
    o.stop = &stop;
    assert_int_equal(dsg_status_parse(ocp_halted(&o)), DSG_STATUS_OCP_STOPPED);
    stop = 0;
    o.deadline_ms = ocp_clock_ms() - 1.0;
    assert_int_equal(dsg_status_parse(ocp_halted(&o)), DSG_STATUS_OCP_TIME_BUDGET);
    assert_true(dsg_status_halted(DSG_STATUS_OCP_STOPPED));
    assert_true(dsg_status_halted(DSG_STATUS_OCP_TIME_BUDGET));
    assert_false(dsg_status_halted(DSG_STATUS_IPOPT_MAX_ITER));
}

/* dsg_status_of_sim agrees with the text the simulator gives each of its statuses. */
static void test_sim_codes_agree_with_sim_texts(void **state)
{
    (void)state;
    const dyn_sim_status all[] = {DYN_SIM_OK, DYN_SIM_SLIDING, DYN_SIM_SOLVER_ERROR, DYN_SIM_LIMIT,
                                  DYN_SIM_STOPPED};
    for (size_t k = 0; k < sizeof all / sizeof all[0]; k++)
        assert_int_equal(dsg_status_of_sim(all[k]), dsg_status_parse(dyn_sim_status_text(all[k])));
}

static void test_unknown_text_is_other(void **state)
{
    (void)state;
    assert_int_equal(dsg_status_parse("finished"), DSG_STATUS_OTHER);
    assert_int_equal(dsg_status_parse("oklahoma"), DSG_STATUS_OTHER);
    assert_int_equal(dsg_status_parse(""), DSG_STATUS_OTHER);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_table_has_every_code_in_order),
        cmocka_unit_test(test_texts_are_distinct),
        cmocka_unit_test(test_each_text_parses_back_to_its_code),
        cmocka_unit_test(test_prefix_text_with_details_parses_to_its_code),
        cmocka_unit_test(test_solver_texts_land_on_their_codes),
        cmocka_unit_test(test_sim_codes_agree_with_sim_texts),
        cmocka_unit_test(test_unknown_text_is_other),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
