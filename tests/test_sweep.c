/* Warm starts along a sweep: each gait started from its solved neighbour (primal and dual)
 * reaches the same optimum as from the natural-oscillation guess, in fewer iterations. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "dsg_config.h"
#include "dsg_freq.h"
#include "dsg_optimise.h"
#include "dsg_run.h"

enum { N_SWEEP = 8 };

static const char sweep_yaml[] = "library: sw\n"
                                 "gaits:\n"
                                 "  - { name: walk, type: walking, alpha: 0.4, F_w: 100,\n"
                                 "      sweep: { F_w: [60, 75, 90, 105, 120, 135, 150, 165] } }\n";

/* The sweep solved once cold and once warm for a group of tests: per gait its period and
 * effort, and each pass's iterations. */
typedef struct {
    dsg_config cfg;
    double Tc[N_SWEEP], Ec[N_SWEEP], Tw[N_SWEEP], Ew[N_SWEEP];
    int cold, warm;
} sweep;

static int sweep_setup(void **state)
{
    sweep *S = calloc(1, sizeof *S);
    char err[512];
    if (!S ||
        dsg_config_load_data(sweep_yaml, strlen(sweep_yaml), "sw.yaml", &S->cfg, err, sizeof err) ||
        S->cfg.n_gaits != N_SWEEP)
        return -1;
    double ms = 0.0;
    S->cold = dsg_optimise_chains(&S->cfg, N_SWEEP, 0, S->Tc, S->Ec, &ms);
    S->warm = dsg_optimise_chains(&S->cfg, N_SWEEP, 1, S->Tw, S->Ew, &ms);
    if (S->cold <= 0 || S->warm <= 0)
        return -1;
    *state = S;
    return 0;
}

static int sweep_teardown(void **state)
{
    sweep *S = *state;
    dsg_config_free(&S->cfg);
    free(S);
    return 0;
}

/* Chains of 5 restart at the sixth gait: the chain does not depend on --jobs. */
static void test_warm_chains_restart_after_their_length(void **state)
{
    const sweep *S = *state;
    int from[N_SWEEP];
    dsg_warm_chains(&S->cfg, 5, 1, from);
    assert_int_equal(from[0], -1);
    assert_int_equal(from[1], 0);
    assert_int_equal(from[5], -1);
    assert_int_equal(from[6], 5);
}

/* Same optimum within the solver's tolerance (tol 1e-8 on the scaled KKT error). */
static void test_warm_sweep_reaches_the_cold_optima(void **state)
{
    const sweep *S = *state;
    double dT = 0.0, dE = 0.0;
    for (int i = 0; i < N_SWEEP; i++) {
        dT = fmax(dT, fabs(S->Tw[i] - S->Tc[i]) / S->Tc[i]);
        dE = fmax(dE, fabs(S->Ew[i] - S->Ec[i]) / S->Ec[i]);
    }
    printf("sweep of %d: optima agree to %.1e (T), %.1e (effort)\n", N_SWEEP, dT, dE);
    assert_true(dT < 1e-6 && dE < 1e-6);
}

static void test_warm_sweep_takes_fewer_iterations(void **state)
{
    const sweep *S = *state;
    printf("sweep of %d: %d iterations cold, %d warm\n", N_SWEEP, S->cold, S->warm);
    assert_true(S->warm < S->cold);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_warm_chains_restart_after_their_length),
        cmocka_unit_test(test_warm_sweep_reaches_the_cold_optima),
        cmocka_unit_test(test_warm_sweep_takes_fewer_iterations),
    };
    return cmocka_run_group_tests_name("sweep of F_w", tests, sweep_setup, sweep_teardown);
}
