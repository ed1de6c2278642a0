#include "dsg_reference.h"

#include <math.h>
#include <string.h>

int dsg_reference_init(dsg_reference *ref, const ocp_result *res, char *err, size_t errlen)
{
    (void)err;
    (void)errlen;
    memset(ref, 0, sizeof *ref);
    ref->gait = res;
    return 0;
}

void dsg_reference_free(dsg_reference *ref)
{
    memset(ref, 0, sizeof *ref);
}

/* From the collocation solution's own interpolant. */
void dsg_reference_at(void *ctx, double psi, double x[4], double u[2])
{
    const dsg_reference *ref = ctx;
    const ocp_result *res = ref->gait;
    double c = psi / (2.0 * M_PI), s = c - floor(c); /* = fmod(c, 1) wrapped, at less cost */
    ocp_sample(res, s * res->T_opt, x, u);
}
