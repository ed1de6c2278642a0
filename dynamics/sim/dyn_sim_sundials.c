#include "dyn_sim_sundials.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sunmatrix/sunmatrix_dense.h>

int dyn_sun_check(int flag, const char *what, char *err, size_t errlen)
{
    if (flag >= 0)
        return 0;
    snprintf(err, errlen, "%s failed with flag %d", what, flag);
    return -1;
}

void dyn_sun_error(int code, const char *module, const char *function, char *msg, void *ud)
{
    (void)code;
    (void)module;
    dyn_sun_common *c = ud;
    snprintf(c->message, sizeof c->message, "%s: %s", function, msg);
}

int dyn_sun_rhs(realtype t, N_Vector y, N_Vector ydot, void *ud)
{
    const dyn_sun_common *c = ud;
    c->sys.rhs(c->sys.ctx, t, NV_DATA_S(y), NV_DATA_S(ydot));
    return 0;
}

int dyn_sun_roots(realtype t, N_Vector y, realtype *g, void *ud)
{
    const dyn_sun_common *c = ud;
    c->sys.roots(c->sys.ctx, t, NV_DATA_S(y), g);
    return 0;
}

int dyn_sun_common_init(dyn_sun_common *c, const dyn_sim_system *sys, const double *x0,
                        int (*prepare)(N_Vector y, char *err, size_t errlen), const char *solver,
                        char *err, size_t errlen)
{
    c->sys = *sys;
    if (dyn_sun_check(SUNContext_Create(NULL, &c->sunctx), "SUNContext_Create", err, errlen))
        return -1;
    c->y = N_VNew_Serial(sys->n, c->sunctx);
    if (c->y && prepare && prepare(c->y, err, errlen))
        return -1;
    c->tmp = c->y ? N_VClone(c->y) : NULL;
    if (!c->y || !c->tmp) {
        snprintf(err, errlen, "cannot allocate the %s solver", solver);
        return -1;
    }
    dyn_sun_set(c, c->y, x0);
    return 0;
}

void dyn_sun_common_free(dyn_sun_common *c)
{
    if (c->tmp)
        N_VDestroy(c->tmp);
    if (c->y)
        N_VDestroy(c->y);
    if (c->sunctx)
        SUNContext_Free(&c->sunctx);
}

void dyn_sun_totals(const dyn_sun_common *c, long steps, long fails, long rhs, long jac,
                    long *t_steps, long *t_fails, long *t_rhs, long *t_jac)
{
    *t_steps = c->steps + steps;
    *t_fails = c->fails + fails;
    *t_rhs = c->rhs + rhs;
    *t_jac = c->jac + jac;
}

void dyn_sun_dense_set(SUNMatrix A, int n, const double *J)
{
    for (int i = 0; i < n; i++)
        for (int k = 0; k < n; k++)
            SM_ELEMENT_D(A, i, k) = J[i * n + k];
}

/* N_VLinearSum_Serial: a x + b y, but c (x + y) for a = b and c (x - y) for a = -b unless a
 * or b is +-1 (its special cases with a unit coefficient round as a x + b y). */
static void serial_linear_sum(realtype a, N_Vector x, realtype b, N_Vector y, N_Vector z)
{
    const realtype *xd = NV_DATA_S(x), *yd = NV_DATA_S(y);
    realtype *zd = NV_DATA_S(z);
    sunindextype n = NV_LENGTH_S(z);
    int unit = a == 1.0 || a == -1.0 || b == 1.0 || b == -1.0;
    if (!unit && a == b) {
        for (sunindextype j = 0; j < n; j++)
            zd[j] = a * (xd[j] + yd[j]);
    } else if (!unit && a == -b) {
        for (sunindextype j = 0; j < n; j++)
            zd[j] = a * (xd[j] - yd[j]);
    } else {
        for (sunindextype j = 0; j < n; j++)
            zd[j] = a * xd[j] + b * yd[j];
    }
}

/* N_VScale_Serial (its copy and negation are c x for c = 1 and -1). */
static void serial_scale(realtype c, N_Vector x, N_Vector z)
{
    const realtype *xd = NV_DATA_S(x);
    realtype *zd = NV_DATA_S(z);
    for (sunindextype j = 0; j < NV_LENGTH_S(z); j++)
        zd[j] = c * xd[j];
}

static realtype serial_wrms_norm(N_Vector x, N_Vector w)
{
    realtype s = 0.0;
    for (sunindextype j = 0; j < NV_LENGTH_S(x); j++) {
        realtype p = NV_DATA_S(x)[j] * NV_DATA_S(w)[j];
        s += p * p;
    }
    return sqrt(s / (realtype)NV_LENGTH_S(x));
}

/* z = c0 X0 + c1 X1 + ..., each element summed in the fallback's order (X0 may be z, the
 * others are not). */
static int serial_linear_combination(int nvec, realtype *c, N_Vector *X, N_Vector z)
{
    realtype *zd = NV_DATA_S(z);
    sunindextype n = NV_LENGTH_S(z);
    const realtype *x0 = NV_DATA_S(X[0]);
    for (sunindextype j = 0; j < n; j++)
        zd[j] = c[0] * x0[j];
    for (int i = 1; i < nvec; i++) {
        const realtype *xi = NV_DATA_S(X[i]);
        realtype ci = c[i];
        for (sunindextype j = 0; j < n; j++)
            zd[j] += ci * xi[j];
    }
    return 0;
}

void dyn_sun_serial_ops(N_Vector v, int lincomb)
{
    v->ops->nvlinearsum = serial_linear_sum;
    v->ops->nvscale = serial_scale;
    v->ops->nvwrmsnorm = serial_wrms_norm;
    if (lincomb)
        v->ops->nvlinearcombination = serial_linear_combination;
}
