/* The raw schema of a config (SPEC 7) for libcyaml: the fixed sections as static tables,
 * the gait fields and the sweep: map from the sweepable-key table. */
#include <stdio.h>
#include <string.h>

#include "dsg_config_impl.h"

static const cyaml_strval_t gait_type_strings[] = {
    {"walking", DYN_GAIT_WALKING}, {"jogging", DYN_GAIT_JOGGING}, {"free", DYN_GAIT_FREE}};
static const cyaml_strval_t method_strings[] = {{"hermite-simpson", OCP_HERMITE_SIMPSON},
                                                {"trapezoidal", OCP_TRAPEZOIDAL}};
static const cyaml_strval_t objective_strings[] = {{"effort", OCP_OBJECTIVE_EFFORT},
                                                   {"electrical", OCP_OBJECTIVE_ELECTRICAL}};
static const cyaml_strval_t hessian_strings[] = {{"exact", OCP_HESSIAN_EXACT},
                                                 {"limited-memory", OCP_HESSIAN_LIMITED_MEMORY}};

#define OPT (CYAML_FLAG_OPTIONAL | CYAML_FLAG_POINTER)

static const cyaml_schema_value_t float_entry = {CYAML_VALUE_FLOAT(CYAML_FLAG_DEFAULT, double)};

static const cyaml_schema_field_t model_fields[] = {
    CYAML_FIELD_FLOAT_PTR("leg_mass", OPT, raw_model, leg_mass),
    CYAML_FIELD_FLOAT_PTR("leg_length", OPT, raw_model, leg_length),
    CYAML_FIELD_FLOAT_PTR("gravity", OPT, raw_model, gravity),
    CYAML_FIELD_FLOAT_PTR("leg_stiffness", OPT, raw_model, leg_stiffness),
    CYAML_FIELD_FLOAT_PTR("hip_stiffness", OPT, raw_model, hip_stiffness),
    CYAML_FIELD_FLOAT_PTR("damping", OPT, raw_model, damping),
    CYAML_FIELD_SEQUENCE("J", OPT, raw_model, J, &float_entry, 4, 4),
    CYAML_FIELD_SEQUENCE("K", OPT, raw_model, K, &float_entry, 4, 4),
    CYAML_FIELD_SEQUENCE("G", OPT, raw_model, G, &float_entry, 4, 4),
    CYAML_FIELD_END};

static const cyaml_schema_field_t noise_fields[] = {
    CYAML_FIELD_FLOAT_PTR("angle", OPT, raw_noise, angle),
    CYAML_FIELD_FLOAT_PTR("velocity", OPT, raw_noise, velocity), CYAML_FIELD_END};

static const cyaml_schema_field_t control_fields[] = {
    CYAML_FIELD_FLOAT_PTR("kp", OPT, raw_control, kp),
    CYAML_FIELD_FLOAT_PTR("kd", OPT, raw_control, kd),
    CYAML_FIELD_FLOAT_PTR("k_phase", OPT, raw_control, k_phase),
    CYAML_FIELD_FLOAT_PTR("k_freq", OPT, raw_control, k_freq),
    CYAML_FIELD_FLOAT_PTR("k_effort", OPT, raw_control, k_effort),
    CYAML_FIELD_FLOAT_PTR("rate", OPT, raw_control, rate),
    CYAML_FIELD_FLOAT_PTR("delay", OPT, raw_control, delay),
    CYAML_FIELD_MAPPING_PTR("noise", OPT, raw_control, noise, noise_fields),
    CYAML_FIELD_FLOAT_PTR("quantum", OPT, raw_control, quantum),
    CYAML_FIELD_INT_PTR("seed", OPT, raw_control, seed),
    CYAML_FIELD_END};

static const cyaml_strval_t actuation_strings[] = {{"legs", DYN_ACT_LEGS}, {"hip", DYN_ACT_HIP}};

static const cyaml_schema_field_t motor_fields[] = {
    CYAML_FIELD_FLOAT_PTR("torque_constant", CYAML_FLAG_POINTER, raw_motor, torque_constant),
    CYAML_FIELD_FLOAT_PTR("resistance", CYAML_FLAG_POINTER, raw_motor, resistance),
    CYAML_FIELD_FLOAT_PTR("gear_ratio", OPT, raw_motor, gear_ratio), CYAML_FIELD_END};

static const cyaml_schema_field_t actuation_fields[] = {
    CYAML_FIELD_ENUM_PTR("type", OPT | CYAML_FLAG_STRICT, raw_actuation, type, actuation_strings,
                         CYAML_ARRAY_LEN(actuation_strings)),
    CYAML_FIELD_FLOAT_PTR("u_max", OPT, raw_actuation, u_max),
    CYAML_FIELD_MAPPING_PTR("motor", OPT, raw_actuation, motor, motor_fields), CYAML_FIELD_END};

static const cyaml_schema_field_t sim_fields[] = {
    CYAML_FIELD_STRING_PTR("integrator", OPT, raw_sim, integrator, 1, 15),
    CYAML_FIELD_FLOAT_PTR("rtol", OPT, raw_sim, rtol), CYAML_FIELD_END};

static const cyaml_schema_field_t resonance_fields[] = {
    CYAML_FIELD_FLOAT_PTR("from", OPT, raw_resonance, from),
    CYAML_FIELD_FLOAT_PTR("to", OPT, raw_resonance, to),
    CYAML_FIELD_INT_PTR("points", OPT, raw_resonance, points), CYAML_FIELD_END};
static const cyaml_schema_field_t animation_fields[] = {
    CYAML_FIELD_INT_PTR("cycles", OPT, raw_animation, cycles), CYAML_FIELD_END};
static const cyaml_schema_field_t limits_fields[] = {
    CYAML_FIELD_INT_PTR("max_gaits", OPT, raw_limits, max_gaits), CYAML_FIELD_END};
static const cyaml_schema_field_t analysis_fields[] = {
    CYAML_FIELD_MAPPING_PTR("resonance", OPT, raw_analysis, resonance, resonance_fields),
    CYAML_FIELD_BOOL_PTR("floquet", OPT, raw_analysis, floquet),
    CYAML_FIELD_BOOL_PTR("margins", OPT, raw_analysis, margins), CYAML_FIELD_END};

static const cyaml_schema_field_t contact_fields[] = {
    CYAML_FIELD_FLOAT_PTR("walking_gamma", OPT, raw_contact, walking_gamma), CYAML_FIELD_END};

static const cyaml_schema_field_t stage_fields[] = {
    CYAML_FIELD_FLOAT_PTR("sigma_v", CYAML_FLAG_POINTER, raw_stage, sigma_v),
    CYAML_FIELD_FLOAT_PTR("sigma_f", CYAML_FLAG_POINTER, raw_stage, sigma_f),
    CYAML_FIELD_FLOAT_PTR("sigma_p", OPT, raw_stage, sigma_p), CYAML_FIELD_END};
static const cyaml_schema_value_t stage_entry = {
    CYAML_VALUE_MAPPING(CYAML_FLAG_DEFAULT, raw_stage, stage_fields)};

static const cyaml_schema_field_t ocp_fields[] = {
    CYAML_FIELD_INT_PTR("intervals", OPT, raw_ocp, intervals),
    CYAML_FIELD_INT_PTR("coarse_intervals", OPT, raw_ocp, coarse_intervals),
    CYAML_FIELD_ENUM_PTR("method", OPT | CYAML_FLAG_STRICT, raw_ocp, method, method_strings,
                         CYAML_ARRAY_LEN(method_strings)),
    CYAML_FIELD_ENUM_PTR("hessian", OPT | CYAML_FLAG_STRICT, raw_ocp, hessian, hessian_strings,
                         CYAML_ARRAY_LEN(hessian_strings)),
    CYAML_FIELD_ENUM_PTR("objective", OPT | CYAML_FLAG_STRICT, raw_ocp, objective,
                         objective_strings, CYAML_ARRAY_LEN(objective_strings)),
    CYAML_FIELD_FLOAT_PTR("u_max", OPT, raw_ocp, u_max),
    CYAML_FIELD_INT_PTR("max_iter", OPT, raw_ocp, max_iter),
    CYAML_FIELD_FLOAT_PTR("tol", OPT, raw_ocp, tol),
    CYAML_FIELD_FLOAT_PTR("period_min", OPT, raw_ocp, period_min),
    CYAML_FIELD_FLOAT_PTR("period_max", OPT, raw_ocp, period_max),
    CYAML_FIELD_FLOAT_PTR("time_budget", OPT, raw_ocp, time_budget),
    CYAML_FIELD_SEQUENCE("smoothing", OPT, raw_ocp, smoothing, &stage_entry, 1, OCP_MAX_STAGES),
    CYAML_FIELD_END};

void dsg_cfg_schema_init(dsg_cfg_schema *s)
{
    int n = dsg_cfg_n_sweep_keys;
    for (int i = 0; i < n; i++)
        s->sweep_fields[i] = (cyaml_schema_field_t){
            .key = dsg_cfg_sweep_keys[i].key,
            .data_offset = offsetof(raw_sweep, v) + (size_t)i * sizeof(double *),
            .count_offset = offsetof(raw_sweep, n) + (size_t)i * sizeof(unsigned),
            .count_size = sizeof(unsigned),
            .value = {CYAML_VALUE_SEQUENCE(OPT, double, &float_entry, 1, CYAML_UNLIMITED)}};
    s->sweep_fields[n] = (cyaml_schema_field_t)CYAML_FIELD_END;

    cyaml_schema_field_t *f = s->gait_fields;
    *f++ = (cyaml_schema_field_t)CYAML_FIELD_STRING_PTR("name", CYAML_FLAG_POINTER, raw_gait, name,
                                                        1, 60);
    *f++ = (cyaml_schema_field_t)CYAML_FIELD_ENUM_PTR(
        "type", CYAML_FLAG_POINTER | CYAML_FLAG_STRICT, raw_gait, type, gait_type_strings,
        CYAML_ARRAY_LEN(gait_type_strings));
    for (int i = 0; i < n; i++) {
        if (dsg_cfg_sweep_keys[i].flags & DSG_CFG_SWEEP_ONLY)
            continue;
        unsigned flags =
            (dsg_cfg_sweep_keys[i].flags & DSG_CFG_REQUIRED) ? CYAML_FLAG_POINTER : OPT;
        *f++ = (cyaml_schema_field_t){.key = dsg_cfg_sweep_keys[i].key,
                                      .data_offset =
                                          offsetof(raw_gait, value) + (size_t)i * sizeof(double *),
                                      .value = {CYAML_VALUE_FLOAT(flags, double)}};
    }
    *f++ = (cyaml_schema_field_t)CYAML_FIELD_INT_PTR("max_iter", OPT, raw_gait, max_iter);
    *f++ = (cyaml_schema_field_t)CYAML_FIELD_ENUM_PTR("actuation", OPT | CYAML_FLAG_STRICT,
                                                      raw_gait, actuation, actuation_strings,
                                                      CYAML_ARRAY_LEN(actuation_strings));
    *f++ = (cyaml_schema_field_t)CYAML_FIELD_STRING_PTR("match_area", OPT, raw_gait, match_area, 1,
                                                        60);
    *f++ = (cyaml_schema_field_t)CYAML_FIELD_MAPPING_PTR("sweep", OPT, raw_gait, sweep,
                                                         s->sweep_fields);
    *f++ = (cyaml_schema_field_t)CYAML_FIELD_MAPPING_PTR("design", OPT, raw_gait, design,
                                                         dsg_cfg_design_fields);
    *f = (cyaml_schema_field_t)CYAML_FIELD_END;
    s->gait_entry =
        (cyaml_schema_value_t){CYAML_VALUE_MAPPING(CYAML_FLAG_DEFAULT, raw_gait, s->gait_fields)};

    const cyaml_schema_field_t top[] = {
        CYAML_FIELD_STRING_PTR("library", CYAML_FLAG_POINTER, raw_config, library, 1,
                               DSG_NAME_MAX - 1),
        CYAML_FIELD_MAPPING_PTR("model", OPT, raw_config, model, model_fields),
        CYAML_FIELD_MAPPING_PTR("contact", OPT, raw_config, contact, contact_fields),
        CYAML_FIELD_MAPPING_PTR("ocp", OPT, raw_config, ocp, ocp_fields),
        CYAML_FIELD_MAPPING_PTR("control", OPT, raw_config, control, control_fields),
        CYAML_FIELD_MAPPING_PTR("actuation", OPT, raw_config, actuation, actuation_fields),
        CYAML_FIELD_MAPPING_PTR("analysis", OPT, raw_config, analysis, analysis_fields),
        CYAML_FIELD_MAPPING_PTR("sim", OPT, raw_config, sim, sim_fields),
        CYAML_FIELD_MAPPING_PTR("animation", OPT, raw_config, animation, animation_fields),
        CYAML_FIELD_SEQUENCE("gaits", CYAML_FLAG_POINTER, raw_config, gaits, &s->gait_entry, 1,
                             CYAML_UNLIMITED),
        CYAML_FIELD_MAPPING_PTR("design", OPT, raw_config, design, dsg_cfg_shared_design_fields),
        CYAML_FIELD_MAPPING_PTR("limits", OPT, raw_config, limits, limits_fields),
        CYAML_FIELD_END};
    for (size_t i = 0; i < sizeof top / sizeof top[0]; i++)
        s->top_fields[i] = top[i];
    s->top =
        (cyaml_schema_value_t){CYAML_VALUE_MAPPING(CYAML_FLAG_POINTER, raw_config, s->top_fields)};
}

/* The value schema under one field or sequence step of path ("gaits[0].sweep"). */
static const cyaml_schema_value_t *step(const cyaml_schema_value_t *v, const char *key, size_t n,
                                        const cyaml_schema_field_t **field)
{
    if (!v || v->type != CYAML_MAPPING)
        return NULL;
    for (const cyaml_schema_field_t *f = v->mapping.fields; f->key; f++)
        if (strlen(f->key) == n && strncmp(f->key, key, n) == 0) {
            *field = f;
            return &f->value;
        }
    return NULL;
}

const cyaml_schema_value_t *dsg_cfg_schema_at(const dsg_cfg_schema *s, const char *path,
                                              const cyaml_schema_field_t **field)
{
    const cyaml_schema_value_t *v = &s->top;
    const cyaml_schema_field_t *f = NULL;
    const char *p = path;
    while (v && *p) {
        if (*p == '[') {
            /* A sequence entry: the entry's schema, whatever its index. */
            if (v->type != CYAML_SEQUENCE && v->type != CYAML_SEQUENCE_FIXED)
                return NULL;
            v = v->sequence.entry;
            p += strcspn(p, "]");
            p += *p == ']';
            continue;
        }
        p += *p == '.';
        size_t n = strcspn(p, ".[");
        v = step(v, p, n, &f);
        p += n;
    }
    if (field)
        *field = f;
    return v;
}

static void walk(const cyaml_schema_value_t *v, char *path, size_t len, dsg_cfg_schema_visit fn,
                 void *ctx)
{
    size_t at = strlen(path);
    if (v->type == CYAML_SEQUENCE || v->type == CYAML_SEQUENCE_FIXED) {
        if (v->sequence.entry->type == CYAML_MAPPING) {
            snprintf(path + at, len - at, "[]");
            walk(v->sequence.entry, path, len, fn, ctx);
            path[at] = '\0';
        }
        return;
    }
    if (v->type != CYAML_MAPPING)
        return;
    for (const cyaml_schema_field_t *f = v->mapping.fields; f->key; f++) {
        snprintf(path + at, len - at, "%s%s", at ? "." : "", f->key);
        fn(path, f, ctx);
        walk(&f->value, path, len, fn, ctx);
        path[at] = '\0';
    }
}

void dsg_cfg_schema_walk(const dsg_cfg_schema *s, dsg_cfg_schema_visit fn, void *ctx)
{
    char path[160] = "";
    walk(&s->top, path, sizeof path, fn, ctx);
}
