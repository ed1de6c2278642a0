/* The keys of a config and the checks of one value: the sweepable-key table, finite numbers,
 * ranges, whole numbers and gait names. A leaf of the loader: the checks of sections
 * (dsg_config_check.c) and the sweep expansion (dsg_config_expand.c) both use it. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "dsg_config_impl.h"

#define SLOT(field) offsetof(dsg_cfg_values, field)

/* The keys a gait may give and its sweep: may vary, in the order names list them. */
const dsg_cfg_sweep_key dsg_cfg_sweep_keys[] = {
    {"alpha", SLOT(alpha), 1e-6, M_PI / 2, 0, 1, "[1e-6, pi/2)", DSG_CFG_REQUIRED},
    {"F_w", SLOT(F_w), 0.0, 1e9, 1, 0, NULL, DSG_CFG_PAIRED},
    {"delta", SLOT(delta), 0.0, 1.0, 1, 0, NULL, 0},
    {"gamma", SLOT(gamma), 0.0, 1e12, 1, 0, NULL, DSG_CFG_PAIRED},
    {"u_max", SLOT(u_max), 0.0, 1e9, 1, 0, NULL, 0},
    {"leg_mass", SLOT(leg_mass), 0.0, 1e6, 1, 0, NULL, DSG_CFG_ROBOT},
    {"leg_length", SLOT(leg_length), 0.0, 1e3, 1, 0, NULL, DSG_CFG_ROBOT},
    {"leg_stiffness", SLOT(leg_stiffness), 0.0, 1e9, 0, 0, NULL, DSG_CFG_ROBOT},
    {"hip_stiffness", SLOT(hip_stiffness), 0.0, 1e9, 0, 0, NULL, DSG_CFG_ROBOT},
    {"damping", SLOT(damping), 0.0, 1e6, 0, 0, NULL, DSG_CFG_ROBOT},
    {"walking_gamma", SLOT(walking_gamma), 0.0, 1e12, 1, 0, NULL, DSG_CFG_PAIRED},
    {"design_period", SLOT(design_period), 0.0, 1e6, 1, 0, NULL,
     DSG_CFG_PAIRED | DSG_CFG_SWEEP_ONLY},
};
const int dsg_cfg_n_sweep_keys = sizeof dsg_cfg_sweep_keys / sizeof dsg_cfg_sweep_keys[0];
_Static_assert(sizeof dsg_cfg_sweep_keys / sizeof dsg_cfg_sweep_keys[0] <= DSG_CFG_SWEEP_MAX,
               "raise DSG_CFG_SWEEP_MAX");
_Static_assert((int)DSG_SWEPT_MAX >= (int)DSG_CFG_SWEEP_MAX, "raise DSG_SWEPT_MAX");

const char *dsg_config_key_unit(const char *key)
{
    static const struct {
        const char *key, *unit;
    } units[] = {{"alpha", "rad"},
                 {"F_w", "N"},
                 {"gamma", "N/m"},
                 {"u_max", "N m"},
                 {"leg_mass", "kg"},
                 {"leg_length", "m"},
                 {"leg_stiffness", "N m/rad"},
                 {"hip_stiffness", "N m/rad"},
                 {"damping", "1/s"},
                 {"walking_gamma", "N/m"},
                 {"design_period", "s"}};
    for (size_t i = 0; i < sizeof units / sizeof units[0]; i++)
        if (strcmp(units[i].key, key) == 0)
            return units[i].unit;
    return "";
}

int dsg_cfg_sweep_key_find(const char *key)
{
    for (int k = 0; k < dsg_cfg_n_sweep_keys; k++)
        if (strcmp(dsg_cfg_sweep_keys[k].key, key) == 0)
            return k;
    return -1;
}

int dsg_cfg_check_key(const dsg_cfg_ctx *c, const char *path, int k, double v)
{
    const dsg_cfg_sweep_key *e = &dsg_cfg_sweep_keys[k];
    if (isfinite(v) && (e->lo_open ? v > e->lo : v >= e->lo) &&
        (e->hi_open ? v < e->hi : v <= e->hi))
        return 0;
    char range[64];
    if (e->range)
        snprintf(range, sizeof range, "%s", e->range);
    else
        snprintf(range, sizeof range, "%s%g, %g%s", e->lo_open ? "(" : "[", e->lo, e->hi,
                 e->hi_open ? ")" : "]");
    return dsg_cfg_fail(c, path, "must lie in %s (got %g)", range, v);
}

int dsg_cfg_need_finite(const dsg_cfg_ctx *c, const char *path, const double *v, double *out)
{
    if (!v)
        return 0;
    if (!isfinite(*v))
        return dsg_cfg_fail(c, path, "must be a finite number");
    *out = *v;
    return 0;
}

int dsg_cfg_need_range(const dsg_cfg_ctx *c, const char *path, double v, double lo, int lo_open,
                       double hi)
{
    if (isfinite(v) && (lo_open ? v > lo : v >= lo) && v <= hi)
        return 0;
    return dsg_cfg_fail(c, path, "must lie in %s%g, %g] (got %g)", lo_open ? "(" : "[", lo, hi, v);
}

int dsg_cfg_need_whole(const dsg_cfg_ctx *c, const char *path)
{
    const char *t = dsg_cfg_index_text(c->ix, path);
    if (!t || !*t)
        return 0;
    const char *d = t + (*t == '+' || *t == '-');
    if (*d && strspn(d, "0123456789") == strlen(d) && strlen(d) <= 9)
        return 0;
    return dsg_cfg_fail(c, path, "must be a whole number below 1e9 (got '%s')", t);
}

int dsg_cfg_name_ok(const char *s)
{
    /* A leading '.' would make hidden files, "." and ".." leave the directory. */
    if (*s == '.')
        return 0;
    for (; *s; s++)
        if (!((*s >= 'a' && *s <= 'z') || (*s >= 'A' && *s <= 'Z') || (*s >= '0' && *s <= '9') ||
              *s == '_' || *s == '-' || *s == '.'))
            return 0;
    return 1;
}
