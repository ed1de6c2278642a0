/* The design: blocks of a config (SPEC 9.1): a gait's own (demanded period or frequency and
 * the robot parameters it frees) and the library's (free model keys shared by gaits), read
 * and validated with file, line and key in every message. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "dsg_config_impl.h"
#include "dyn_freq.h"

#define OPT (CYAML_FLAG_OPTIONAL | CYAML_FLAG_POINTER)

static const cyaml_schema_value_t bound_entry = {CYAML_VALUE_FLOAT(CYAML_FLAG_DEFAULT, double)};

/* One bounds list per free key, in ocp_key order (the names are ocp_key_name's). */
#define FREE_KEY(name, k)                                                                          \
    {                                                                                              \
        .key = (name), .data_offset = offsetof(raw_design_free, v) + (k) * sizeof(double *),       \
        .count_offset = offsetof(raw_design_free, n) + (k) * sizeof(unsigned),                     \
        .count_size = sizeof(unsigned),                                                            \
        .value = {CYAML_VALUE_SEQUENCE(OPT, double, &bound_entry, 0, CYAML_UNLIMITED)},            \
    }

static const cyaml_schema_field_t free_fields[] = {FREE_KEY("leg_stiffness", OCP_KEY_LEG_STIFFNESS),
                                                   FREE_KEY("hip_stiffness", OCP_KEY_HIP_STIFFNESS),
                                                   FREE_KEY("F_w", OCP_KEY_F_W),
                                                   FREE_KEY("gamma", OCP_KEY_GAMMA),
                                                   FREE_KEY("delta", OCP_KEY_DELTA),
                                                   CYAML_FIELD_END};

const cyaml_schema_field_t dsg_cfg_design_fields[] = {
    CYAML_FIELD_FLOAT_PTR("period", OPT, raw_design, period),
    CYAML_FIELD_FLOAT_PTR("omega", OPT, raw_design, omega),
    CYAML_FIELD_MAPPING_PTR("free", CYAML_FLAG_POINTER, raw_design, free, free_fields),
    CYAML_FIELD_END};

static const cyaml_schema_field_t design_gait_fields[] = {
    CYAML_FIELD_STRING_PTR("gait", CYAML_FLAG_POINTER, raw_design_gait, gait, 1, DSG_NAME_MAX - 1),
    CYAML_FIELD_FLOAT_PTR("period", OPT, raw_design_gait, period),
    CYAML_FIELD_FLOAT_PTR("omega", OPT, raw_design_gait, omega),
    CYAML_FIELD_FLOAT_PTR("weight", OPT, raw_design_gait, weight), CYAML_FIELD_END};
static const cyaml_schema_value_t design_gait_entry = {
    CYAML_VALUE_MAPPING(CYAML_FLAG_DEFAULT, raw_design_gait, design_gait_fields)};

const cyaml_schema_field_t dsg_cfg_shared_design_fields[] = {
    CYAML_FIELD_MAPPING_PTR("free", CYAML_FLAG_POINTER, raw_shared_design, free, free_fields),
    CYAML_FIELD_SEQUENCE("gaits", CYAML_FLAG_POINTER, raw_shared_design, gaits, &design_gait_entry,
                         1, DSG_SHARED_MAX),
    CYAML_FIELD_END};

/* The period bracket of gait g: ocp.period_min/max, else 0.5 to 2 times the period of its
 * robot's linear gait mode (the optimiser's default bracket, around omega_ql, is about it). */
static void bracket(const dsg_config *cfg, const dsg_gait *g, double *lo, double *hi)
{
    dyn_modes lin;
    char why[80];
    double T = NAN;
    if (!dyn_modes_solve(&g->model, 0.0, &lin, why, sizeof why))
        T = 2.0 * M_PI / lin.omega[lin.gait];
    *lo = isnan(cfg->ocp.period_min) ? 0.5 * T : cfg->ocp.period_min;
    *hi = isnan(cfg->ocp.period_max) ? 2.0 * T : cfg->ocp.period_max;
}

/* The demanded period from exactly one of period (s) and omega (rad/s), inside the bracket. */
static int demanded_period(const dsg_cfg_ctx *c, const char *at, const char *swept_path,
                           const double *period, const double *omega, const dsg_config *cfg,
                           const dsg_gait *g, double *T)
{
    char p[192];
    if (period && omega) {
        snprintf(p, sizeof p, "%s.omega", at);
        return dsg_cfg_fail(c, p, "give the demanded period or omega, not both");
    }
    if (!period && !omega)
        return dsg_cfg_fail(c, at, "a design needs the demanded period (s) or omega (rad/s)");
    const double *v = period ? period : omega;
    if (swept_path)
        snprintf(p, sizeof p, "%s", swept_path);
    else
        snprintf(p, sizeof p, "%s.%s", at, period ? "period" : "omega");
    if (!isfinite(*v) || !(*v > 0.0))
        return dsg_cfg_fail(c, p, "must be positive and finite (got %g)", *v);
    *T = period ? *v : 2.0 * M_PI / *v;
    double lo, hi;
    bracket(cfg, g, &lo, &hi);
    if (!(*T >= lo && *T <= hi))
        return dsg_cfg_fail(c, p, "period %g s lies outside the period bracket [%g, %g] s", *T, lo,
                            hi);
    return 0;
}

/* Whether key k is a parameter of a gait of type t (model keys always). */
static int key_of_type(ocp_key k, dyn_gait_type t)
{
    switch (k) {
    case OCP_KEY_LEG_STIFFNESS:
    case OCP_KEY_HIP_STIFFNESS:
        return 1;
    case OCP_KEY_F_W:
        return t == DYN_GAIT_WALKING;
    case OCP_KEY_GAMMA:
        return t != DYN_GAIT_FREE;
    case OCP_KEY_DELTA:
        return t == DYN_GAIT_JOGGING;
    default:
        return 0;
    }
}

/* The free: map at path `at` into free/n_free: bounds [min, max] with min < max, within the
 * key's physical range; only keys for which ok(k) holds. */
static int read_free(const dsg_cfg_ctx *c, const char *at, const raw_design_free *rf,
                     int model_only, dyn_gait_type type, int matrices, ocp_free *free, int *n_free)
{
    char p[192];
    *n_free = 0;
    for (int k = 0; k < OCP_N_KEYS; k++) {
        const char *name = ocp_key_name((ocp_key)k);
        snprintf(p, sizeof p, "%s.%s", at, name);
        /* An empty list [] reads as absent: the line index still has the key. */
        if (!rf->v[k] && !dsg_cfg_index_line(c->ix, p))
            continue;
        int model_key = k == OCP_KEY_LEG_STIFFNESS || k == OCP_KEY_HIP_STIFFNESS;
        if (model_only && !model_key)
            return dsg_cfg_fail(c, p,
                                "a shared design frees model keys only (leg_stiffness, "
                                "hip_stiffness); a gait's contact is its own design's");
        if (!model_only && !key_of_type((ocp_key)k, type))
            return dsg_cfg_fail(c, p, "is not a parameter of a %s gait", dyn_gait_type_name(type));
        if (model_key && matrices)
            return dsg_cfg_fail(c, p,
                                "freeing a stiffness needs the model as physical "
                                "parameters (model: gives J, K and G)");
        if (!rf->v[k] || rf->n[k] != 2)
            return dsg_cfg_fail(c, p, "bounds must be [min, max] (got %u numbers)", rf->n[k]);
        double lo = rf->v[k][0], hi = rf->v[k][1];
        if (!isfinite(lo) || !isfinite(hi))
            return dsg_cfg_fail(c, p, "bounds must be finite");
        if (!(lo < hi))
            return dsg_cfg_fail(c, p, "bounds [%g, %g] are %s: min must lie below max", lo, hi,
                                lo == hi ? "empty" : "inverted");
        /* Stiffnesses >= 0 (K + G stays positive definite), contact values > 0, delta <= 1. */
        int bad = model_key ? lo < 0.0 : !(lo > 0.0);
        if (bad || (k == OCP_KEY_DELTA && hi > 1.0) || hi > 1e12)
            return dsg_cfg_fail(c, p, "bounds [%g, %g] leave the range of %s (%s)", lo, hi, name,
                                model_key            ? "[0, 1e12]"
                                : k == OCP_KEY_DELTA ? "(0, 1]"
                                                     : "(0, 1e12]");
        free[(*n_free)++] = (ocp_free){.key = (ocp_key)k, .lo = lo, .hi = hi};
    }
    if (*n_free == 0)
        return dsg_cfg_fail(c, at, "a design frees at least one parameter");
    return 0;
}

int dsg_cfg_gait_design(const dsg_cfg_ctx *c, const raw_design *rd, int entry, double swept_period,
                        const char *swept_path, const dsg_config *cfg, double base_ks,
                        double base_kc, dsg_gait *out)
{
    char at[96], p[128];
    snprintf(at, sizeof at, "gaits[%d].design", entry);
    if (!rd)
        return dsg_cfg_fail(c, swept_path,
                            "sweeps the demanded period of a design: block the "
                            "gait does not have");
    dsg_design *d = &out->design;
    *d = (dsg_design){.active = 1, .leg_stiffness = base_ks, .hip_stiffness = base_kc};
    if (!isnan(swept_period)) {
        if (rd->omega)
            return dsg_cfg_fail(c, swept_path, "sweeps the period of a design given by omega");
        if (demanded_period(c, at, swept_path, &swept_period, NULL, cfg, out, &d->period))
            return -1;
    } else if (demanded_period(c, at, NULL, rd->period, rd->omega, cfg, out, &d->period)) {
        return -1;
    }
    snprintf(p, sizeof p, "%s.free", at);
    return read_free(c, p, rd->free, 0, out->contact.type, cfg->model_matrices, d->free,
                     &d->n_free);
}

int dsg_cfg_shared_design(const dsg_cfg_ctx *c, const raw_shared_design *rd, dsg_config *cfg)
{
    dsg_shared_design *s = &cfg->shared_design;
    memset(s, 0, sizeof *s);
    if (!rd)
        return 0;
    if (read_free(c, "design.free", rd->free, 1, DYN_GAIT_WALKING, cfg->model_matrices, s->free,
                  &s->n_free))
        return -1;
    for (unsigned i = 0; i < rd->gaits_count; i++) {
        const raw_design_gait *rg = &rd->gaits[i];
        char at[64], p[96];
        snprintf(at, sizeof at, "design.gaits[%u]", i);
        snprintf(p, sizeof p, "%s.gait", at);
        int gi = -1;
        for (int k = 0; k < cfg->n_gaits && gi < 0; k++)
            if (strcmp(cfg->gaits[k].name, rg->gait) == 0)
                gi = k;
        if (gi < 0)
            return dsg_cfg_fail(c, p, "no gait named '%s' in the library", rg->gait);
        for (int k = 0; k < s->n_gaits; k++)
            if (s->gait[k] == gi)
                return dsg_cfg_fail(c, p, "'%s' is listed twice", rg->gait);
        dsg_gait *g = &cfg->gaits[gi];
        if (g->design.active)
            return dsg_cfg_fail(c, p, "'%s' has its own design: block; a gait takes one design",
                                rg->gait);
        double T = NAN;
        if (demanded_period(c, at, NULL, rg->period, rg->omega, cfg, g, &T))
            return -1;
        double w = 1.0;
        if (rg->weight) {
            snprintf(p, sizeof p, "%s.weight", at);
            if (!isfinite(*rg->weight) || !(*rg->weight > 0.0) || *rg->weight > 1e9)
                return dsg_cfg_fail(c, p, "must lie in (0, 1e9] (got %g)", *rg->weight);
            w = *rg->weight;
        }
        s->gait[s->n_gaits] = gi;
        s->period[s->n_gaits] = T;
        s->weight[s->n_gaits] = w;
        s->n_gaits++;
    }
    /* The gaits carry the design (the shared values come from the library's solve). */
    for (int k = 0; k < s->n_gaits; k++) {
        dsg_design *d = &cfg->gaits[s->gait[k]].design;
        *d = (dsg_design){.active = 1,
                          .shared = 1,
                          .period = s->period[k],
                          .n_free = s->n_free,
                          .leg_stiffness = d->leg_stiffness,
                          .hip_stiffness = d->hip_stiffness,
                          .effort_config = NAN};
        memcpy(d->free, s->free, sizeof d->free);
        for (int j = 0; j < OCP_N_KEYS; j++)
            d->value[j] = NAN;
    }
    return 0;
}
