#include "dsg_config.h"

#include <cyaml/cyaml.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <yaml.h>

/* ---- Raw schema: what the YAML holds, every optional value a pointer (NULL: absent). ---- */

typedef struct {
    double *leg_mass, *leg_length, *gravity, *leg_stiffness, *hip_stiffness, *damping;
    double *J, *K, *G; /* 2x2 row-major, four numbers */
    unsigned J_count, K_count, G_count;
} raw_model;

typedef struct {
    double *walking_gamma;
} raw_contact;

typedef struct {
    double *sigma_v, *sigma_f;
} raw_stage;

typedef struct {
    int *intervals, *coarse_intervals;
    int *method;
    int *hessian;
    double *u_max, *tol, *period_min, *period_max;
    int *max_iter;
    raw_stage *smoothing;
    unsigned smoothing_count;
} raw_ocp;

typedef struct {
    double *kp, *kd, *k_phase, *k_freq;
} raw_control;

enum { SWEEP_KEYS = 5 };
static const char *const sweep_keys[SWEEP_KEYS] = {"alpha", "F_w", "delta", "gamma", "u_max"};

typedef struct {
    double *v[SWEEP_KEYS];
    unsigned n[SWEEP_KEYS];
} raw_sweep;

typedef struct {
    char *name;
    int *type;
    double *alpha, *F_w, *delta, *gamma, *u_max;
    int *max_iter;
    char *match_area;
    raw_sweep *sweep;
} raw_gait;

typedef struct {
    char *library;
    raw_model *model;
    raw_contact *contact;
    raw_ocp *ocp;
    raw_control *control;
    raw_gait *gaits;
    unsigned gaits_count;
} raw_config;

static const cyaml_strval_t gait_type_strings[] = {
    {"walking", DYN_GAIT_WALKING}, {"jogging", DYN_GAIT_JOGGING}, {"free", DYN_GAIT_FREE}};
static const cyaml_strval_t method_strings[] = {{"hermite-simpson", OCP_HERMITE_SIMPSON},
                                                {"trapezoidal", OCP_TRAPEZOIDAL}};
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

static const cyaml_schema_field_t control_fields[] = {
    CYAML_FIELD_FLOAT_PTR("kp", OPT, raw_control, kp),
    CYAML_FIELD_FLOAT_PTR("kd", OPT, raw_control, kd),
    CYAML_FIELD_FLOAT_PTR("k_phase", OPT, raw_control, k_phase),
    CYAML_FIELD_FLOAT_PTR("k_freq", OPT, raw_control, k_freq), CYAML_FIELD_END};

static const cyaml_schema_field_t contact_fields[] = {
    CYAML_FIELD_FLOAT_PTR("walking_gamma", OPT, raw_contact, walking_gamma), CYAML_FIELD_END};

static const cyaml_schema_field_t stage_fields[] = {
    CYAML_FIELD_FLOAT_PTR("sigma_v", CYAML_FLAG_POINTER, raw_stage, sigma_v),
    CYAML_FIELD_FLOAT_PTR("sigma_f", CYAML_FLAG_POINTER, raw_stage, sigma_f), CYAML_FIELD_END};
static const cyaml_schema_value_t stage_entry = {
    CYAML_VALUE_MAPPING(CYAML_FLAG_DEFAULT, raw_stage, stage_fields)};

static const cyaml_schema_field_t ocp_fields[] = {
    CYAML_FIELD_INT_PTR("intervals", OPT, raw_ocp, intervals),
    CYAML_FIELD_INT_PTR("coarse_intervals", OPT, raw_ocp, coarse_intervals),
    CYAML_FIELD_ENUM_PTR("method", OPT | CYAML_FLAG_STRICT, raw_ocp, method, method_strings,
                         CYAML_ARRAY_LEN(method_strings)),
    CYAML_FIELD_ENUM_PTR("hessian", OPT | CYAML_FLAG_STRICT, raw_ocp, hessian, hessian_strings,
                         CYAML_ARRAY_LEN(hessian_strings)),
    CYAML_FIELD_FLOAT_PTR("u_max", OPT, raw_ocp, u_max),
    CYAML_FIELD_INT_PTR("max_iter", OPT, raw_ocp, max_iter),
    CYAML_FIELD_FLOAT_PTR("tol", OPT, raw_ocp, tol),
    CYAML_FIELD_FLOAT_PTR("period_min", OPT, raw_ocp, period_min),
    CYAML_FIELD_FLOAT_PTR("period_max", OPT, raw_ocp, period_max),
    CYAML_FIELD_SEQUENCE("smoothing", OPT, raw_ocp, smoothing, &stage_entry, 1, OCP_MAX_STAGES),
    CYAML_FIELD_END};

#define SWEEP_FIELD(k, i)                                                                          \
    {                                                                                              \
        .key = (k), .data_offset = offsetof(raw_sweep, v[i]),                                      \
        .count_offset = offsetof(raw_sweep, n[i]), .count_size = sizeof(unsigned),                 \
        .value = {CYAML_VALUE_SEQUENCE(OPT, double, &float_entry, 1, CYAML_UNLIMITED)},            \
    }
static const cyaml_schema_field_t sweep_fields[] = {
    SWEEP_FIELD("alpha", 0), SWEEP_FIELD("F_w", 1),   SWEEP_FIELD("delta", 2),
    SWEEP_FIELD("gamma", 3), SWEEP_FIELD("u_max", 4), CYAML_FIELD_END};

static const cyaml_schema_field_t gait_fields[] = {
    CYAML_FIELD_STRING_PTR("name", CYAML_FLAG_POINTER, raw_gait, name, 1, 60),
    CYAML_FIELD_ENUM_PTR("type", CYAML_FLAG_POINTER | CYAML_FLAG_STRICT, raw_gait, type,
                         gait_type_strings, CYAML_ARRAY_LEN(gait_type_strings)),
    CYAML_FIELD_FLOAT_PTR("alpha", CYAML_FLAG_POINTER, raw_gait, alpha),
    CYAML_FIELD_FLOAT_PTR("F_w", OPT, raw_gait, F_w),
    CYAML_FIELD_FLOAT_PTR("delta", OPT, raw_gait, delta),
    CYAML_FIELD_FLOAT_PTR("gamma", OPT, raw_gait, gamma),
    CYAML_FIELD_FLOAT_PTR("u_max", OPT, raw_gait, u_max),
    CYAML_FIELD_INT_PTR("max_iter", OPT, raw_gait, max_iter),
    CYAML_FIELD_STRING_PTR("match_area", OPT, raw_gait, match_area, 1, 60),
    CYAML_FIELD_MAPPING_PTR("sweep", OPT, raw_gait, sweep, sweep_fields),
    CYAML_FIELD_END};
static const cyaml_schema_value_t gait_entry = {
    CYAML_VALUE_MAPPING(CYAML_FLAG_DEFAULT, raw_gait, gait_fields)};

static const cyaml_schema_field_t top_fields[] = {
    CYAML_FIELD_STRING_PTR("library", CYAML_FLAG_POINTER, raw_config, library, 1, DSG_NAME_MAX - 1),
    CYAML_FIELD_MAPPING_PTR("model", OPT, raw_config, model, model_fields),
    CYAML_FIELD_MAPPING_PTR("contact", OPT, raw_config, contact, contact_fields),
    CYAML_FIELD_MAPPING_PTR("ocp", OPT, raw_config, ocp, ocp_fields),
    CYAML_FIELD_MAPPING_PTR("control", OPT, raw_config, control, control_fields),
    CYAML_FIELD_SEQUENCE("gaits", CYAML_FLAG_POINTER, raw_config, gaits, &gait_entry, 1,
                         CYAML_UNLIMITED),
    CYAML_FIELD_END};
static const cyaml_schema_value_t top_schema = {
    CYAML_VALUE_MAPPING(CYAML_FLAG_POINTER, raw_config, top_fields)};

/* ---- Line index: every mapping key's path ("gaits[1].alpha") and line, from libyaml. ---- */

typedef struct {
    char path[160];
    int line;
    char value[40]; /* the scalar's text, when the entry holds one (else "") */
} key_line;

typedef struct {
    key_line *v;
    int n, cap;
} line_index;

static void index_add(line_index *ix, const char *path, int line)
{
    if (ix->n == ix->cap) {
        int cap = ix->cap ? 2 * ix->cap : 64;
        key_line *v = realloc(ix->v, (size_t)cap * sizeof *v);
        if (!v)
            return;
        ix->v = v;
        ix->cap = cap;
    }
    snprintf(ix->v[ix->n].path, sizeof ix->v[ix->n].path, "%s", path);
    ix->v[ix->n].line = line;
    ix->v[ix->n].value[0] = '\0';
    ix->n++;
}

/* Records the text of the scalar at the last entry named path. */
static void index_value(line_index *ix, const char *path, const char *text)
{
    for (int i = ix->n - 1; i >= 0; i--)
        if (strcmp(ix->v[i].path, path) == 0) {
            snprintf(ix->v[i].value, sizeof ix->v[i].value, "%s", text);
            return;
        }
}

enum { IX_DEPTH = 16 };

static void index_build(const char *yaml, size_t len, line_index *ix)
{
    yaml_parser_t parser;
    if (!yaml_parser_initialize(&parser))
        return;
    yaml_parser_set_input_string(&parser, (const unsigned char *)yaml, len);
    /* Stack of containers: path prefix, is-mapping, expecting-key, next sequence index. */
    struct {
        char path[160];
        int is_map, want_key, seq_i;
    } st[IX_DEPTH];
    memset(st, 0, sizeof st);
    int depth = -1, too_deep = 0;
    char key_path[160] = "";
    for (;;) {
        yaml_event_t ev;
        if (!yaml_parser_parse(&parser, &ev))
            break;
        yaml_event_type_t t = ev.type;
        int line = (int)ev.start_mark.line + 1;
        char here[160] = "";
        int is_value = 0;
        if (depth >= 0 && !too_deep &&
            (t == YAML_SCALAR_EVENT || t == YAML_MAPPING_START_EVENT ||
             t == YAML_SEQUENCE_START_EVENT)) {
            if (st[depth].is_map && st[depth].want_key && t == YAML_SCALAR_EVENT) {
                snprintf(key_path, sizeof key_path, "%s%s%s", st[depth].path,
                         st[depth].path[0] ? "." : "", (const char *)ev.data.scalar.value);
                index_add(ix, key_path, line);
                st[depth].want_key = 0;
            } else if (st[depth].is_map) {
                snprintf(here, sizeof here, "%s", key_path);
                st[depth].want_key = 1;
                is_value = 1;
            } else {
                snprintf(here, sizeof here, "%s[%d]", st[depth].path, st[depth].seq_i++);
                index_add(ix, here, line);
                is_value = 1;
            }
            if (is_value && t == YAML_SCALAR_EVENT)
                index_value(ix, here, (const char *)ev.data.scalar.value);
        }
        if ((t == YAML_MAPPING_START_EVENT || t == YAML_SEQUENCE_START_EVENT) &&
            (depth + 1 >= IX_DEPTH || too_deep)) {
            too_deep++; /* nesting no config has: not indexed, but balanced */
        } else if (t == YAML_MAPPING_START_EVENT || t == YAML_SEQUENCE_START_EVENT) {
            depth++;
            snprintf(st[depth].path, sizeof st[depth].path, "%s", is_value ? here : "");
            st[depth].is_map = t == YAML_MAPPING_START_EVENT;
            st[depth].want_key = 1;
            st[depth].seq_i = 0;
        } else if ((t == YAML_MAPPING_END_EVENT || t == YAML_SEQUENCE_END_EVENT) && too_deep) {
            too_deep--;
        } else if ((t == YAML_MAPPING_END_EVENT || t == YAML_SEQUENCE_END_EVENT) && depth >= 0) {
            depth--;
        }
        yaml_event_delete(&ev);
        if (t == YAML_STREAM_END_EVENT)
            break;
    }
    yaml_parser_delete(&parser);
}

static int index_line(const line_index *ix, const char *path)
{
    for (int i = 0; i < ix->n; i++)
        if (strcmp(ix->v[i].path, path) == 0)
            return ix->v[i].line;
    return 0;
}

/* ---- Errors ---- */

typedef struct {
    const char *source;
    const line_index *ix;
    char *err;
    size_t errlen;
} ctx_t;

/* "FILE:LINE: key PATH: reason", the line of PATH, or of its nearest listed parent. */
static int fail(const ctx_t *c, const char *path, const char *fmt, ...)
{
    char p[160];
    snprintf(p, sizeof p, "%s", path);
    int line = 0;
    while (!(line = index_line(c->ix, p))) {
        char *cut = strrchr(p, '.');
        char *br = strrchr(p, '[');
        if (br && (!cut || br > cut))
            cut = br;
        if (!cut)
            break;
        *cut = '\0';
    }
    if (line == 0)
        line = 1; /* a key the file lacks altogether: the document starts at line 1 */
    char reason[400];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(reason, sizeof reason, fmt, ap);
    va_end(ap);
    snprintf(c->err, c->errlen, "%s:%d: key '%s': %s", c->source, line, path, reason);
    return -1;
}

/* cyaml reports through its log: the first error line, then a backtrace, innermost first. */
typedef struct {
    char first[256];
    char trace[8][96];
    int trace_line[8];
    int n_trace;
} cyaml_log_buf;

static void capture_log(cyaml_log_t level, void *ctx, const char *fmt, va_list args)
{
    cyaml_log_buf *b = ctx;
    if (level < CYAML_LOG_ERROR)
        return;
    char msg[256];
    vsnprintf(msg, sizeof msg, fmt, args);
    msg[strcspn(msg, "\n")] = '\0';
    const char *in = strstr(msg, "in mapping field '");
    const char *ln = strstr(msg, "(line: ");
    if (in && b->n_trace < 8) {
        const char *k = in + strlen("in mapping field '");
        size_t n = strcspn(k, "'");
        snprintf(b->trace[b->n_trace], sizeof b->trace[0], "%.*s", (int)n, k);
        b->trace_line[b->n_trace++] = ln ? atoi(ln + 7) : 0;
    } else if (strstr(msg, "in sequence entry '") && b->n_trace < 8) {
        const char *k = strstr(msg, "in sequence entry '") + strlen("in sequence entry '");
        /* cyaml counts sequence entries from 1; paths here count from 0. */
        snprintf(b->trace[b->n_trace], sizeof b->trace[0], "[%d]", atoi(k) - 1);
        b->trace_line[b->n_trace++] = ln ? atoi(ln + 7) : 0;
    } else if (!b->first[0] && strncmp(msg, "  in", 4) != 0) {
        snprintf(b->first, sizeof b->first, "%s", strncmp(msg, "Load: ", 6) ? msg : msg + 6);
    }
}

static void cyaml_message(const ctx_t *c, const cyaml_log_buf *b, cyaml_err_t e)
{
    char path[160] = "";
    /* A missing field is found at the end of its mapping, after the last field read. */
    int innermost = 0;
    if (strstr(b->first, "Missing required") && b->n_trace > 0 && b->trace[0][0] != '[')
        innermost = 1;
    for (int i = b->n_trace - 1; i >= innermost; i--) {
        size_t n = strlen(path);
        snprintf(path + n, sizeof path - n, "%s%s", (b->trace[i][0] != '[' && n) ? "." : "",
                 b->trace[i]);
    }
    const char *reason = b->first[0] ? b->first : cyaml_strerror(e);
    /* An unexpected or missing key names itself: append it to the path. */
    const char *colon = strrchr(reason, ':');
    char key[96] = "";
    if (colon && (strstr(reason, "Unexpected key") || strstr(reason, "Missing required")))
        snprintf(key, sizeof key, "%s", colon + 2);
    char full[256];
    snprintf(full, sizeof full, "%s%s%s", path, (path[0] && key[0]) ? "." : "", key);
    int line = b->n_trace > innermost ? b->trace_line[innermost] : 0;
    if (key[0] && strstr(reason, "Unexpected key")) {
        int l2 = index_line(c->ix, full);
        if (l2)
            line = l2;
    }
    if (line == 0)
        line = 1; /* the top-level mapping starts the document */
    snprintf(c->err, c->errlen, "%s:%d: key '%s': %s", c->source, line,
             full[0] ? full : "(document)", reason);
}

/* ---- Validation and resolution ---- */

static int need_finite(const ctx_t *c, const char *path, const double *v, double *out)
{
    if (!v)
        return 0;
    if (!isfinite(*v))
        return fail(c, path, "must be a finite number");
    *out = *v;
    return 0;
}

/* A value within [lo, hi] (lo excluded when lo_open): huge numbers are errors too. */
static int need_range(const ctx_t *c, const char *path, double v, double lo, int lo_open, double hi)
{
    if (isfinite(v) && (lo_open ? v > lo : v >= lo) && v <= hi)
        return 0;
    return fail(c, path, "must lie in %s%g, %g] (got %g)", lo_open ? "(" : "[", lo, hi, v);
}

/* An integer key written as a whole number (cyaml would read "1e308" as 1). */
static int need_whole(const ctx_t *c, const char *path)
{
    const char *t = NULL;
    for (int i = 0; i < c->ix->n && !t; i++)
        if (strcmp(c->ix->v[i].path, path) == 0)
            t = c->ix->v[i].value;
    if (!t || !*t)
        return 0;
    const char *d = t + (*t == '+' || *t == '-');
    if (*d && strspn(d, "0123456789") == strlen(d) && strlen(d) <= 9)
        return 0;
    return fail(c, path, "must be a whole number below 1e9 (got '%s')", t);
}

/* Every number as written parses whole: cyaml reads "1e3x" as 1000 and "1e308" for an
 * integer as 1, so the text of each numeric key is checked here. */
static int check_number_texts(const ctx_t *c)
{
    static const char *const numeric[] = {
        "leg_mass", "leg_length", "gravity", "leg_stiffness", "hip_stiffness", "damping",
        "J",        "K",          "G",       "walking_gamma", "intervals",     "coarse_intervals",
        "u_max",    "max_iter",   "tol",     "period_min",    "period_max",    "sigma_v",
        "sigma_f",  "kp",         "kd",      "k_phase",       "k_freq",        "alpha",
        "F_w",      "delta",      "gamma"};
    for (int i = 0; i < c->ix->n; i++) {
        const key_line *e = &c->ix->v[i];
        if (!e->value[0])
            continue;
        char leaf[160];
        snprintf(leaf, sizeof leaf, "%s", e->path);
        char *br = strrchr(leaf, '[');
        if (br && br[strlen(br) - 1] == ']')
            *br = '\0';
        const char *name = strrchr(leaf, '.') ? strrchr(leaf, '.') + 1 : leaf;
        int is_num = 0;
        for (size_t k = 0; k < sizeof numeric / sizeof numeric[0]; k++)
            is_num |= strcmp(name, numeric[k]) == 0;
        if (!is_num)
            continue;
        char *end = NULL;
        errno = 0;
        double v = strtod(e->value, &end);
        (void)v;
        if (end == e->value || *end != '\0' || errno == ERANGE)
            return fail(c, e->path, "'%s' is not a number that fits a double", e->value);
    }
    return 0;
}

static int build_model(const ctx_t *c, const raw_model *rm, dsg_config *cfg)
{
    dyn_physical p = dyn_physical_nominal();
    if (rm) {
        if (need_finite(c, "model.leg_mass", rm->leg_mass, &p.leg_mass) ||
            need_finite(c, "model.leg_length", rm->leg_length, &p.leg_length) ||
            need_finite(c, "model.gravity", rm->gravity, &p.gravity) ||
            need_finite(c, "model.leg_stiffness", rm->leg_stiffness, &p.leg_stiffness) ||
            need_finite(c, "model.hip_stiffness", rm->hip_stiffness, &p.hip_stiffness) ||
            need_finite(c, "model.damping", rm->damping, &p.damping))
            return -1;
    }
    /* Mass and length positive, the rest non-negative, within bounds far beyond any robot
     * so that the model stays finite. */
    if (need_range(c, "model.leg_mass", p.leg_mass, 0.0, 1, 1e6) ||
        need_range(c, "model.leg_length", p.leg_length, 0.0, 1, 1e3) ||
        need_range(c, "model.gravity", p.gravity, 0.0, 0, 1e3) ||
        need_range(c, "model.leg_stiffness", p.leg_stiffness, 0.0, 0, 1e9) ||
        need_range(c, "model.hip_stiffness", p.hip_stiffness, 0.0, 0, 1e9) ||
        need_range(c, "model.damping", p.damping, 0.0, 0, 1e6))
        return -1;
    for (int i = 0; rm && i < 4; i++) {
        const double *m[3] = {rm->J, rm->K, rm->G};
        const char *name[3] = {"model.J", "model.K", "model.G"};
        for (int k = 0; k < 3; k++)
            if (m[k] && need_range(c, name[k], m[k][i], -1e9, 0, 1e9))
                return -1;
    }
    char why[200];
    int given = rm && (rm->J || rm->K || rm->G);
    if (!given) {
        if (dyn_model_from_physical(&p, &cfg->model, why, sizeof why))
            return fail(c, "model", "%s", why);
        return 0;
    }
    if (!(rm->J && rm->K && rm->G))
        return fail(c, rm->J ? (rm->K ? "model.G" : "model.K") : "model.J",
                    "J, K and G must be given together (2x2, four numbers row by row)");
    double J[2][2], K[2][2], G[2][2];
    for (int i = 0; i < 4; i++) {
        J[i / 2][i % 2] = rm->J[i];
        K[i / 2][i % 2] = rm->K[i];
        G[i / 2][i % 2] = rm->G[i];
    }
    if (dyn_model_from_matrices(J, K, G, p.damping, p.leg_length, &cfg->model, why, sizeof why))
        return fail(c, strstr(why, "J must") ? "model.J" : "model.K", "%s", why);
    return 0;
}

/* Controller gains: NaN keeps the controller's default. */
static int build_control(const ctx_t *c, const raw_control *rc, dsg_control *o)
{
    *o = (dsg_control){.kp = NAN, .kd = NAN, .k_phase = NAN, .k_freq = NAN};
    if (!rc)
        return 0;
    const struct {
        const char *key;
        const double *v;
        double *out;
    } f[] = {{"control.kp", rc->kp, &o->kp},
             {"control.kd", rc->kd, &o->kd},
             {"control.k_phase", rc->k_phase, &o->k_phase},
             {"control.k_freq", rc->k_freq, &o->k_freq}};
    for (size_t k = 0; k < sizeof f / sizeof f[0]; k++) {
        if (!f[k].v)
            continue;
        if (!(*f[k].v >= 0.0) || !isfinite(*f[k].v) || *f[k].v > 1e6)
            return fail(c, f[k].key, "must be a gain in [0, 1e6] (got %g)", *f[k].v);
        *f[k].out = *f[k].v;
    }
    if (!isnan(o->k_freq) && o->k_freq > 0.0 && !isnan(o->k_phase) && o->k_phase == 0.0)
        return fail(c, "control.k_phase",
                    "must be positive when k_freq is (the oscillator "
                    "would not lock)");
    return 0;
}

static int build_ocp(const ctx_t *c, const raw_ocp *ro, ocp_options *o)
{
    *o = ocp_options_default();
    if (!ro)
        return 0;
    if (need_whole(c, "ocp.intervals") || need_whole(c, "ocp.max_iter") ||
        need_whole(c, "ocp.coarse_intervals"))
        return -1;
    if (ro->intervals) {
        if (*ro->intervals < 2 || *ro->intervals > 100000)
            return fail(c, "ocp.intervals", "must lie in [2, 100000] (got %d)", *ro->intervals);
        o->intervals = *ro->intervals;
    }
    if (ro->coarse_intervals) {
        if (*ro->coarse_intervals < 0 || *ro->coarse_intervals == 1 ||
            *ro->coarse_intervals > 100000)
            return fail(c, "ocp.coarse_intervals", "must be 0 (off) or lie in [2, 100000] (got %d)",
                        *ro->coarse_intervals);
        o->coarse_intervals = *ro->coarse_intervals;
    }
    if (ro->method)
        o->method = (ocp_method)*ro->method;
    if (ro->hessian)
        o->hessian = (ocp_hessian)*ro->hessian;
    if (need_finite(c, "ocp.u_max", ro->u_max, &o->u_max) ||
        need_finite(c, "ocp.tol", ro->tol, &o->tol) ||
        need_finite(c, "ocp.period_min", ro->period_min, &o->period_min) ||
        need_finite(c, "ocp.period_max", ro->period_max, &o->period_max))
        return -1;
    if (need_range(c, "ocp.u_max", o->u_max, 0.0, 1, 1e9) ||
        need_range(c, "ocp.tol", o->tol, 0.0, 1, 1.0) ||
        (ro->period_min && need_range(c, "ocp.period_min", o->period_min, 0.0, 1, 1e6)) ||
        (ro->period_max && need_range(c, "ocp.period_max", o->period_max, 0.0, 1, 1e6)))
        return -1;
    if (ro->period_max && ro->period_min && !(o->period_max > o->period_min))
        return fail(c, "ocp.period_max", "must be above period_min (got %g)", o->period_max);
    if (ro->max_iter) {
        if (*ro->max_iter < 0)
            return fail(c, "ocp.max_iter", "must be non-negative (got %d)", *ro->max_iter);
        o->max_iter = *ro->max_iter;
    }
    if (ro->smoothing) {
        o->n_stages = (int)ro->smoothing_count;
        for (unsigned k = 0; k < ro->smoothing_count; k++) {
            char p[64];
            double sv = *ro->smoothing[k].sigma_v, sf = *ro->smoothing[k].sigma_f;
            snprintf(p, sizeof p, "ocp.smoothing[%u].sigma_v", k);
            if (need_range(c, p, sv, 0.0, 1, 1e3))
                return -1;
            snprintf(p, sizeof p, "ocp.smoothing[%u].sigma_f", k);
            if (need_range(c, p, sf, 0.0, 1, 1e6))
                return -1;
            o->schedule[k] = (dyn_smoothing){.sigma_v = sv, .sigma_f = sf};
        }
    }
    return 0;
}

/* The numeric fields a gait carries, as a sweep sees them. */
typedef struct {
    double v[SWEEP_KEYS]; /* alpha, F_w, delta, gamma, u_max; NaN: absent */
    int max_iter;         /* -1: absent */
} gait_values;

static int name_ok(const char *s)
{
    for (; *s; s++)
        if (!((*s >= 'a' && *s <= 'z') || (*s >= 'A' && *s <= 'Z') || (*s >= '0' && *s <= '9') ||
              *s == '_' || *s == '-' || *s == '.'))
            return 0;
    return 1;
}

static void format_value(double v, char *buf, size_t len)
{
    snprintf(buf, len, "%.10g", v);
}

static int same_sweep(const raw_sweep *a, const raw_sweep *b)
{
    for (int k = 0; k < SWEEP_KEYS; k++) {
        if (!a->v[k] != !b->v[k] || (a->v[k] && a->n[k] != b->n[k]))
            return 0;
        for (unsigned i = 0; a->v[k] && i < a->n[k]; i++)
            if (a->v[k][i] != b->v[k][i])
                return 0;
    }
    return 1;
}

/* Checks one gait's fields (before its contact is built). */
static int check_gait(const ctx_t *c, int gi, const raw_gait *g, const gait_values *gv)
{
    char p[128];
#define GPATH(key) (snprintf(p, sizeof p, "gaits[%d].%s", gi, key), p)
    double alpha = gv->v[0], F_w = gv->v[1], delta = gv->v[2], gamma = gv->v[3];
    if (!(alpha > 0.0 && alpha < M_PI / 2))
        return fail(c, GPATH("alpha"), "must lie in (0, pi/2) (got %g)", alpha);
    if (!isnan(delta) && !(delta > 0.0 && delta <= 1.0))
        return fail(c, GPATH("delta"), "must lie in (0, 1] (got %g)", delta);
    if (!isnan(gv->v[4]) && need_range(c, GPATH("u_max"), gv->v[4], 0.0, 1, 1e9))
        return -1;
    if (need_whole(c, GPATH("max_iter")))
        return -1;
    if (g->max_iter && (*g->max_iter < 0 || *g->max_iter > 1000000))
        return fail(c, GPATH("max_iter"), "must lie in [0, 1000000] (got %d)", *g->max_iter);
    switch ((dyn_gait_type)*g->type) {
    case DYN_GAIT_WALKING:
        if (isnan(F_w))
            return fail(c, GPATH("F_w"), "a walking gait needs F_w (N)");
        if (need_range(c, GPATH("F_w"), F_w, 0.0, 1, 1e9))
            return -1;
        if (!isnan(delta) && delta != 1.0)
            return fail(c, GPATH("delta"), "a walking gait has delta = 1 (got %g)", delta);
        if (g->match_area)
            return fail(c, GPATH("match_area"), "only a jogging gait matches an area");
        break;
    case DYN_GAIT_JOGGING:
        if (isnan(delta))
            return fail(c, GPATH("delta"), "a jogging gait needs delta in (0, 1)");
        if (!isnan(F_w))
            return fail(c, GPATH("F_w"), "a jogging gait has no saturation (F = inf)");
        if (g->match_area && !isnan(gamma))
            return fail(c, GPATH("gamma"), "give either gamma or match_area, not both");
        if (!g->match_area && isnan(gamma))
            return fail(c, GPATH("gamma"), "a jogging gait needs gamma (N/m) or match_area");
        break;
    case DYN_GAIT_FREE:
        if (!isnan(F_w) || !isnan(gamma) || g->match_area)
            return fail(c,
                        isnan(F_w) ? (isnan(gamma) ? GPATH("match_area") : GPATH("gamma"))
                                   : GPATH("F_w"),
                        "a free gait has no ground contact");
        break;
    }
    if (!isnan(gamma) && need_range(c, GPATH("gamma"), gamma, 0.0, 1, 1e12))
        return -1;
#undef GPATH
    return 0;
}

static int add_gait(dsg_config *cfg, int *cap, const dsg_gait *g)
{
    if (cfg->n_gaits == *cap) {
        int nc = *cap ? 2 * *cap : 16;
        dsg_gait *v = realloc(cfg->gaits, (size_t)nc * sizeof *v);
        if (!v)
            return -1;
        cfg->gaits = v;
        *cap = nc;
    }
    cfg->gaits[cfg->n_gaits++] = *g;
    return 0;
}

static int find_gait(const dsg_config *cfg, const char *name)
{
    for (int i = 0; i < cfg->n_gaits; i++)
        if (strcmp(cfg->gaits[i].name, name) == 0)
            return i;
    return -1;
}

/* Expanded gait before contact: values, its config entry, and the sweep suffix. */
typedef struct {
    gait_values gv;
    int entry;
    char suffix[64];
    int sweep_index; /* position in its entry's sweep product */
    int sweep_total;
    int last_key; /* fastest-varying swept key, -1 when not swept */
    double sweep_value;
} expanded;

static int expand_gaits(const ctx_t *c, const raw_config *rc, dsg_config *cfg)
{
    int cap = 0;
    /* Pass 1: expand every entry; pass 2 builds contacts (walking first, then matches). */
    int n_exp = 0, exp_cap = 0;
    expanded *ex = NULL;
    int rc_status = 0;
    for (unsigned gi = 0; gi < rc->gaits_count && !rc_status; gi++) {
        const raw_gait *g = &rc->gaits[gi];
        char p[128];
        if (!name_ok(g->name)) {
            snprintf(p, sizeof p, "gaits[%u].name", gi);
            rc_status = fail(c, p, "'%s': use letters, digits, '_', '-' and '.' only", g->name);
            break;
        }
        gait_values base = {.v = {*g->alpha, NAN, NAN, NAN, NAN}, .max_iter = -1};
        const double *fields[SWEEP_KEYS] = {g->alpha, g->F_w, g->delta, g->gamma, g->u_max};
        for (int k = 0; k < SWEEP_KEYS; k++) {
            if (fields[k] && !isfinite(*fields[k])) {
                snprintf(p, sizeof p, "gaits[%u].%s", gi, sweep_keys[k]);
                rc_status = fail(c, p, "must be a finite number");
            }
            if (fields[k])
                base.v[k] = *fields[k];
        }
        if (rc_status)
            break;
        if (g->max_iter)
            base.max_iter = *g->max_iter;
        /* A jogging partner of a swept gait carries the same sweep (SPEC 7). */
        const raw_sweep *sw = g->sweep;
        int inherit = 0;
        if (g->match_area) {
            for (unsigned t = 0; t < rc->gaits_count; t++) {
                if (t == gi || !rc->gaits[t].sweep || !rc->gaits[t].name ||
                    strcmp(rc->gaits[t].name, g->match_area) != 0)
                    continue;
                if (g->sweep && !same_sweep(g->sweep, rc->gaits[t].sweep)) {
                    snprintf(p, sizeof p, "gaits[%u].sweep", gi);
                    rc_status = fail(c, p,
                                     "differs from the sweep of '%s', which it pairs with value "
                                     "by value (give the same sweep, or none)",
                                     g->match_area);
                    break;
                }
                sw = rc->gaits[t].sweep;
                inherit = 1;
            }
            if (rc_status)
                break;
        }
        /* Sweep: Cartesian product over the keys present, first key slowest. */
        int keys[SWEEP_KEYS], nk = 0;
        long total = 1;
        if (sw)
            for (int k = 0; k < SWEEP_KEYS; k++)
                if (sw->v[k]) {
                    keys[nk++] = k;
                    total *= sw->n[k];
                }
        if (total > 10000) {
            snprintf(p, sizeof p, "gaits[%u].sweep", gi);
            rc_status = fail(c, p, "expands to %ld gaits (at most 10000)", total);
            break;
        }
        for (long s = 0; s < total && !rc_status; s++) {
            expanded e = {.gv = base,
                          .entry = (int)gi,
                          .sweep_index = (int)s,
                          .sweep_total = (int)total,
                          .last_key = nk ? keys[nk - 1] : -1};
            long r = s;
            double val_of[SWEEP_KEYS];
            for (int kk = nk - 1; kk >= 0; kk--) {
                int k = keys[kk];
                unsigned idx = (unsigned)(r % sw->n[k]);
                r /= sw->n[k];
                val_of[k] = sw->v[k][idx];
                /* An inherited walking-only key (F_w, gamma) names the pair, not the jog. */
                if (!(inherit && (k == 1 || k == 3)))
                    e.gv.v[k] = val_of[k];
            }
            if (nk)
                e.sweep_value = val_of[keys[nk - 1]];
            size_t off = 0;
            for (int kk = 0; kk < nk; kk++) {
                char val[32];
                format_value(val_of[keys[kk]], val, sizeof val);
                off += (size_t)snprintf(e.suffix + off, sizeof e.suffix - off, "_%s%s",
                                        sweep_keys[keys[kk]], val);
                if (off >= sizeof e.suffix)
                    off = sizeof e.suffix - 1;
            }
            if (check_gait(c, (int)gi, g, &e.gv)) {
                rc_status = -1;
                break;
            }
            if (n_exp == exp_cap) {
                exp_cap = exp_cap ? 2 * exp_cap : 16;
                expanded *nv = realloc(ex, (size_t)exp_cap * sizeof *nv);
                if (!nv) {
                    rc_status = fail(c, "gaits", "out of memory");
                    break;
                }
                ex = nv;
            }
            ex[n_exp++] = e;
        }
    }
    for (int pass = 0; pass < 2 && !rc_status; pass++) {
        for (int i = 0; i < n_exp && !rc_status; i++) {
            const raw_gait *g = &rc->gaits[ex[i].entry];
            int matched = g->match_area != NULL;
            if (matched != pass)
                continue;
            char p[128], why[200];
            dsg_gait out = {.u_max = isnan(ex[i].gv.v[4]) ? cfg->ocp.u_max : ex[i].gv.v[4],
                            .max_iter =
                                ex[i].gv.max_iter >= 0 ? ex[i].gv.max_iter : cfg->ocp.max_iter};
            snprintf(out.name, sizeof out.name, "%s%s", g->name, ex[i].suffix);
            out.entry = ex[i].entry;
            snprintf(out.base, sizeof out.base, "%s", g->name);
            out.sweep_index = ex[i].sweep_index;
            out.sweep_total = ex[i].sweep_total;
            if (ex[i].last_key >= 0) {
                snprintf(out.sweep_key, sizeof out.sweep_key, "%s", sweep_keys[ex[i].last_key]);
                out.sweep_value = ex[i].sweep_value;
            }
            const gait_values *v = &ex[i].gv;
            double l = cfg->model.leg_length;
            int st = 0;
            snprintf(p, sizeof p, "gaits[%d]", ex[i].entry);
            switch ((dyn_gait_type)*g->type) {
            case DYN_GAIT_WALKING:
                st = dyn_contact_walking(v->v[0], v->v[1],
                                         isnan(v->v[3]) ? cfg->walking_gamma : v->v[3], l,
                                         &out.contact, why, sizeof why);
                break;
            case DYN_GAIT_FREE:
                st = dyn_contact_free(v->v[0], l, &out.contact, why, sizeof why);
                break;
            case DYN_GAIT_JOGGING:
                if (!matched) {
                    st = dyn_contact_jogging(v->v[0], v->v[2], v->v[3], l, &out.contact, why,
                                             sizeof why);
                    break;
                }
                /* A jogging partner of a swept gait pairs with it value by value. */
                char target[DSG_NAME_MAX];
                snprintf(target, sizeof target, "%s%s", g->match_area, ex[i].suffix);
                int t = find_gait(cfg, target);
                if (t < 0)
                    t = find_gait(cfg, g->match_area);
                snprintf(p, sizeof p, "gaits[%d].match_area", ex[i].entry);
                if (t < 0 || cfg->gaits[t].match[0]) {
                    rc_status =
                        fail(c, p, "no walking or jogging gait named '%s' to match", g->match_area);
                    break;
                }
                if (cfg->gaits[t].contact.type == DYN_GAIT_FREE) {
                    rc_status =
                        fail(c, p, "'%s' is a free gait: it has no contact area", g->match_area);
                    break;
                }
                snprintf(out.match, sizeof out.match, "%s", cfg->gaits[t].name);
                st = dyn_contact_jogging_matched(v->v[0], v->v[2],
                                                 dyn_contact_area(&cfg->gaits[t].contact), l,
                                                 &out.contact, why, sizeof why);
                break;
            }
            if (rc_status)
                break;
            if (st) {
                rc_status = fail(c, p, "%s", why);
                break;
            }
            if (find_gait(cfg, out.name) >= 0) {
                snprintf(p, sizeof p, "gaits[%d].name", ex[i].entry);
                rc_status = fail(c, p, "gait name '%s' is used twice", out.name);
                break;
            }
            if (add_gait(cfg, &cap, &out))
                rc_status = fail(c, "gaits", "out of memory");
        }
    }
    /* Keep the config's order: walking-first resolution reordered matched gaits. */
    if (!rc_status) {
        dsg_gait *ordered = malloc((size_t)cfg->n_gaits * sizeof *ordered);
        if (!ordered) {
            rc_status = fail(c, "gaits", "out of memory");
        } else {
            int k = 0;
            for (int i = 0; i < n_exp; i++) {
                const raw_gait *g = &rc->gaits[ex[i].entry];
                char name[DSG_NAME_MAX];
                snprintf(name, sizeof name, "%s%s", g->name, ex[i].suffix);
                ordered[k++] = cfg->gaits[find_gait(cfg, name)];
            }
            free(cfg->gaits);
            cfg->gaits = ordered;
        }
    }
    free(ex);
    return rc_status;
}

static int load(const char *yaml, size_t len, const char *source, dsg_config *cfg, char *err,
                size_t errlen)
{
    memset(cfg, 0, sizeof *cfg);
    snprintf(cfg->source, sizeof cfg->source, "%s", source);
    line_index ix = {0};
    index_build(yaml, len, &ix);
    ctx_t c = {.source = source, .ix = &ix, .err = err, .errlen = errlen};
    cyaml_log_buf logbuf = {0};
    cyaml_config_t ycfg = {.log_fn = capture_log,
                           .log_ctx = &logbuf,
                           .mem_fn = cyaml_mem,
                           .log_level = CYAML_LOG_ERROR,
                           .flags = CYAML_CFG_DEFAULT};
    raw_config *rc = NULL;
    cyaml_err_t e =
        cyaml_load_data((const uint8_t *)yaml, len, &ycfg, &top_schema, (cyaml_data_t **)&rc, NULL);
    int status = 0;
    if (e != CYAML_OK) {
        cyaml_message(&c, &logbuf, e);
        status = -1;
    } else if (!rc) {
        /* An empty document (or only comments) loads as nothing at all. */
        fail(&c, "library", "the config is empty: it needs library: and gaits:");
        free(ix.v);
        return -1;
    }
    if (!status)
        status = check_number_texts(&c);
    if (!status) {
        snprintf(cfg->library, sizeof cfg->library, "%s", rc->library);
        if (!name_ok(cfg->library))
            status = fail(&c, "library", "'%s': use letters, digits, '_', '-' and '.' only",
                          rc->library);
    }
    if (!status)
        status = build_model(&c, rc->model, cfg);
    cfg->walking_gamma = 20000.0;
    if (!status && rc->contact && rc->contact->walking_gamma) {
        cfg->walking_gamma = *rc->contact->walking_gamma;
        status = need_range(&c, "contact.walking_gamma", cfg->walking_gamma, 0.0, 1, 1e12);
    }
    if (!status)
        status = build_ocp(&c, rc->ocp, &cfg->ocp);
    if (!status)
        status = build_control(&c, rc->control, &cfg->control);
    if (!status)
        status = expand_gaits(&c, rc, cfg);
    if (rc)
        cyaml_free(&ycfg, &top_schema, rc, 0);
    free(ix.v);
    if (status)
        dsg_config_free(cfg);
    return status;
}

int dsg_config_load_data(const char *yaml, size_t len, const char *source, dsg_config *cfg,
                         char *err, size_t errlen)
{
    return load(yaml, len, source, cfg, err, errlen);
}

int dsg_config_load_file(const char *path, dsg_config *cfg, char *err, size_t errlen)
{
    memset(cfg, 0, sizeof *cfg);
    struct stat sb;
    if (stat(path, &sb) != 0) {
        snprintf(err, errlen, "%s: cannot read the config: %s", path, strerror(errno));
        return -1;
    }
    if (S_ISDIR(sb.st_mode)) {
        snprintf(err, errlen, "%s: cannot read the config: it is a directory", path);
        return -1;
    }
    FILE *f = fopen(path, "rb");
    if (!f) {
        snprintf(err, errlen, "%s: cannot read the config: %s", path, strerror(errno));
        return -1;
    }
    /* A config is a few kilobytes: anything past 16 MiB (say /dev/zero) is not one. */
    enum { MAX_CONFIG = 16 << 20 };
    size_t cap = 4096, len = 0;
    char *buf = malloc(cap);
    int too_big = 0, bad = 0;
    while (buf) {
        size_t got = fread(buf + len, 1, cap - len, f);
        len += got;
        if (len < cap) {
            bad = ferror(f);
            break;
        }
        if (cap >= MAX_CONFIG) {
            too_big = 1;
            break;
        }
        cap *= 2;
        char *nb = realloc(buf, cap);
        if (!nb)
            free(buf);
        buf = nb;
    }
    int read_errno = errno;
    fclose(f);
    if (!buf || too_big || bad) {
        if (!buf)
            snprintf(err, errlen, "%s: out of memory reading the config", path);
        else if (too_big)
            snprintf(err, errlen, "%s: cannot read the config: larger than 16 MiB", path);
        else
            snprintf(err, errlen, "%s: cannot read the config: %s", path, strerror(read_errno));
        free(buf);
        return -1;
    }
    int st = load(buf, len, path, cfg, err, errlen);
    free(buf);
    return st;
}

void dsg_config_free(dsg_config *cfg)
{
    free(cfg->gaits);
    cfg->gaits = NULL;
    cfg->n_gaits = 0;
}
