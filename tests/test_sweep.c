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

static int solve_sweep(const dsg_config *cfg, int warm, double *T, double *effort)
{
    double ms = 0.0;
    int total = dsg_optimise_chains(cfg, N_SWEEP, warm, T, effort, &ms);
    assert_true(total > 0);
    return total;
}

static void test_warm_sweep(void **state)
{
    (void)state;
    const char *y = "library: sw\n"
                    "gaits:\n"
                    "  - { name: walk, type: walking, alpha: 0.4, F_w: 100,\n"
                    "      sweep: { F_w: [60, 75, 90, 105, 120, 135, 150, 165] } }\n";
    dsg_config cfg;
    char err[512];
    assert_int_equal(dsg_config_load_data(y, strlen(y), "sw.yaml", &cfg, err, sizeof err), 0);
    assert_int_equal(cfg.n_gaits, N_SWEEP);
    int from[N_SWEEP];
    dsg_warm_chains(&cfg, 5, 1, from);
    /* Chains of 5 restart at the sixth gait: the chain does not depend on --jobs. */
    assert_int_equal(from[0], -1);
    assert_int_equal(from[1], 0);
    assert_int_equal(from[5], -1);
    assert_int_equal(from[6], 5);
    double Tc[N_SWEEP] = {0}, Ec[N_SWEEP] = {0}, Tw[N_SWEEP] = {0}, Ew[N_SWEEP] = {0};
    int cold = solve_sweep(&cfg, 0, Tc, Ec), warm = solve_sweep(&cfg, 1, Tw, Ew);
    double dT = 0.0, dE = 0.0;
    for (int i = 0; i < N_SWEEP; i++) {
        dT = fmax(dT, fabs(Tw[i] - Tc[i]) / Tc[i]);
        dE = fmax(dE, fabs(Ew[i] - Ec[i]) / Ec[i]);
    }
    printf("sweep of %d: %d iterations cold, %d warm; optima agree to %.1e (T), %.1e (effort)\n",
           N_SWEEP, cold, warm, dT, dE);
    /* Same optimum within the solver's tolerance (tol 1e-8 on the scaled KKT error). */
    assert_true(dT < 1e-6 && dE < 1e-6);
    assert_true(warm < cold);
    dsg_config_free(&cfg);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_warm_sweep)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
