/* The config loader's parts, private to it (dsg_config.h is the public face):
 *   dsg_config_schema.c  the raw schema: what the YAML may hold, read by libcyaml;
 *   dsg_config_lines.c   the line index (key path -> line, scalar text) and dsg_cfg_fail;
 *   dsg_config_words.c   libcyaml's log and errors in our words ("did you mean");
 *   dsg_config_keys.c    the sweepable-key table and the checks of one value;
 *   dsg_config_check.c   validation and resolution of the library-wide sections;
 *   dsg_config_expand.c  sweep expansion and gait contacts;
 *   dsg_config_design.c  the design: keys of a gait and of the library.
 *
 * Adding a library-wide config key: a field in its raw_* struct and one schema entry
 * (dsg_config_schema.c), its check and its place in dsg_config (dsg_config_check.c), and
 * its name in dsg_cfg_numeric_keys when it is a number.
 * Adding a sweepable gait key: one entry in dsg_cfg_sweep_keys (dsg_config_keys.c) and
 * its slot in dsg_cfg_values; the gait field, the sweep: field, the number check, the range
 * check, the expansion and the names all follow from that entry. */
#ifndef DSG_CONFIG_IMPL_H
#define DSG_CONFIG_IMPL_H

#include <cyaml/cyaml.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stddef.h>

#include "dsg_config.h"

/* ---- Sweepable gait keys ---- */

enum { DSG_CFG_SWEEP_MAX = 16 };

/* Mappings and sequences nested deeper than this are refused at once (a config has 5). */
enum { DSG_CFG_MAX_DEPTH = 32 };

/* The numbers of one gait a sweep may vary; NaN: not given. */
typedef struct {
    double alpha; /* rad */
    double F_w;   /* N */
    double delta; /* contact-duty fraction */
    double gamma; /* N/m */
    double u_max; /* N m */
    /* The robot (SPEC 9.6); given on a gait, it has its own model. */
    double leg_mass;      /* kg */
    double leg_length;    /* m */
    double leg_stiffness; /* N m/rad */
    double hip_stiffness; /* N m/rad */
    double damping;       /* 1/s */
    double walking_gamma; /* N/m */
    double design_period; /* s, the demanded period of the gait's design: */
} dsg_cfg_values;

enum {
    DSG_CFG_REQUIRED = 1,  /* every gait gives it */
    DSG_CFG_PAIRED = 2,    /* a walking-gait key: inherited by a jogging partner, it names the
                              pair and leaves the jog's own value alone */
    DSG_CFG_ROBOT = 4,     /* a model key: the gait gets its own model */
    DSG_CFG_SWEEP_ONLY = 8 /* only under sweep: (a gait writes it in its own block) */
};

typedef struct {
    const char *key; /* as written on a gait and under its sweep: */
    size_t slot;     /* offsetof(dsg_cfg_values, ...): where the value goes */
    double lo, hi;   /* the valid range */
    int lo_open, hi_open;
    const char *range; /* the range as messages write it, NULL: from lo and hi */
    unsigned flags;    /* DSG_CFG_* */
} dsg_cfg_sweep_key;

extern const dsg_cfg_sweep_key dsg_cfg_sweep_keys[];
extern const int dsg_cfg_n_sweep_keys;

/* Index of key in dsg_cfg_sweep_keys, -1 when it is not sweepable. */
int dsg_cfg_sweep_key_find(const char *key);

/* ---- Raw schema: what the YAML holds, every optional value a pointer (NULL: absent) ---- */

typedef struct {
    double *leg_mass, *leg_length, *gravity, *leg_stiffness, *hip_stiffness, *damping;
    double *J, *K, *G; /* 2x2 row-major, four numbers */
    unsigned J_count, K_count, G_count;
} raw_model;

typedef struct {
    double *walking_gamma;
} raw_contact;

typedef struct {
    double *sigma_v, *sigma_f, *sigma_p;
} raw_stage;

typedef struct {
    int *intervals, *coarse_intervals;
    int *method;
    int *hessian;
    int *objective;
    double *u_max, *tol, *period_min, *period_max;
    int *max_iter;
    double *time_budget;
    raw_stage *smoothing;
    unsigned smoothing_count;
} raw_ocp;

typedef struct {
    double *angle, *velocity;
} raw_noise;

typedef struct {
    double *kp, *kd, *k_phase, *k_freq, *k_effort;
    double *rate, *delay, *quantum;
    raw_noise *noise;
    int *seed;
} raw_control;

typedef struct {
    double *torque_constant, *resistance, *gear_ratio;
} raw_motor;

typedef struct {
    int *type;
    double *u_max;
    raw_motor *motor;
} raw_actuation;

typedef struct {
    double *from, *to;
    int *points;
} raw_resonance;

typedef struct {
    raw_resonance *resonance;
    bool *floquet;
    bool *margins;
} raw_analysis;

typedef struct {
    int *cycles;
} raw_animation;

/* limits: the largest library a config may expand to. */
typedef struct {
    int *max_gaits;
} raw_limits;

/* The gaits a library may expand to without limits: { max_gaits: N }, and the most N may
 * be. */
enum { DSG_CFG_MAX_GAITS = 10000, DSG_CFG_MAX_GAITS_LIMIT = 10000000 };

typedef struct {
    char *integrator;
    double *rtol;
} raw_sim;

/* Lists of values per sweepable key, in the order of dsg_cfg_sweep_keys. */
typedef struct {
    double *v[DSG_CFG_SWEEP_MAX];
    unsigned n[DSG_CFG_SWEEP_MAX];
} raw_sweep;

/* design: of a gait and of the library (SPEC 9.1), read by dsg_config_design.c. */
typedef struct {
    double *v[OCP_N_KEYS]; /* bounds [min, max] per free key, in ocp_key order */
    unsigned n[OCP_N_KEYS];
} raw_design_free;

typedef struct {
    double *period, *omega;
    raw_design_free *free;
} raw_design;

typedef struct {
    char *gait;
    double *period, *omega, *weight;
} raw_design_gait;

typedef struct {
    raw_design_free *free;
    raw_design_gait *gaits;
    unsigned gaits_count;
} raw_shared_design;

extern const cyaml_schema_field_t dsg_cfg_design_fields[];
extern const cyaml_schema_field_t dsg_cfg_shared_design_fields[];

typedef struct {
    char *name;
    int *type;
    double *value[DSG_CFG_SWEEP_MAX]; /* the gait's own sweepable keys */
    int *max_iter;
    int *actuation; /* the gait's own actuation type (dyn_actuation_type) */
    char *match_area;
    raw_sweep *sweep;
    raw_design *design;
} raw_gait;

typedef struct {
    char *library;
    raw_model *model;
    raw_contact *contact;
    raw_ocp *ocp;
    raw_control *control;
    raw_actuation *actuation;
    raw_analysis *analysis;
    raw_animation *animation;
    raw_sim *sim;
    raw_gait *gaits;
    unsigned gaits_count;
    raw_shared_design *design;
    raw_limits *limits;
} raw_config;

/* The schema, built at load time from the fixed fields and the sweepable-key table. */
typedef struct {
    cyaml_schema_field_t sweep_fields[DSG_CFG_SWEEP_MAX + 1];
    cyaml_schema_field_t gait_fields[DSG_CFG_SWEEP_MAX + 8];
    cyaml_schema_value_t gait_entry;
    cyaml_schema_field_t top_fields[16];
    cyaml_schema_value_t top;
} dsg_cfg_schema;

/* Fills s; s->top is the schema of a whole config. */
void dsg_cfg_schema_init(dsg_cfg_schema *s);

/* The schema of the value at path ("gaits[3].sweep", "model.leg_mass"; any index stands for
 * every entry), with *field (when field is not NULL) the field of its last key; NULL when
 * the schema has no such place. */
const cyaml_schema_value_t *dsg_cfg_schema_at(const dsg_cfg_schema *s, const char *path,
                                              const cyaml_schema_field_t **field);

/* Calls fn for every key the schema allows, depth first in the schema's order, with its
 * path: "model.leg_mass", "gaits[].sweep.F_w" ("[]": every entry of a list). */
typedef void (*dsg_cfg_schema_visit)(const char *path, const cyaml_schema_field_t *f, void *ctx);
void dsg_cfg_schema_walk(const dsg_cfg_schema *s, dsg_cfg_schema_visit fn, void *ctx);

/* The Levenshtein distance of a and b (at most 99: longer words count as far apart). */
int dsg_cfg_edit_distance(const char *a, const char *b);

/* ---- Line index and errors ---- */

/* One indexed key; its texts live in the index's arena (a library of thousands of swept
 * values keeps a few dozen bytes per value). */
typedef struct {
    int line;
    int path;  /* offset of "gaits[1].alpha" in the arena */
    int value; /* offset of the scalar's text (at most 39 characters), -1: none */
} dsg_cfg_key_line;

typedef struct {
    dsg_cfg_key_line *v;
    int n, cap;
    char nul_path[160];  /* the first scalar with a NUL character in it ("" if none) */
    int *bucket, *next;  /* paths hashed: a bucket's entries in file order (NULL: none) */
    size_t n_buckets;    /* a power of 2 */
    int second_doc_line; /* line of a second YAML document (0: none) */
    int too_deep_line;   /* line where the nesting passes DSG_CFG_MAX_DEPTH (0: never) */
    char *arena;
    size_t used, size;
} dsg_cfg_index;

/* The path and the scalar text ("" when none) of entry i. */
const char *dsg_cfg_index_path(const dsg_cfg_index *ix, int i);
const char *dsg_cfg_index_value(const dsg_cfg_index *ix, int i);

/* Indexes every mapping key and sequence entry of the document with its line. */
void dsg_cfg_index_build(const char *yaml, size_t len, dsg_cfg_index *ix);
void dsg_cfg_index_free(dsg_cfg_index *ix);

/* Line of path, 0 when absent; the scalar text written at path, NULL when absent. */
int dsg_cfg_index_line(const dsg_cfg_index *ix, const char *path);
/* Line of the last entry named path (a key given twice), 0 when absent. */
int dsg_cfg_index_last_line(const dsg_cfg_index *ix, const char *path);
const char *dsg_cfg_index_text(const dsg_cfg_index *ix, const char *path);

/* The names of the gaits expanded so far, hashed (dsg_config_expand.c). */
typedef struct {
    int *slot;  /* gait index, -1: empty */
    size_t cap; /* a power of 2, at least twice the gaits */
} dsg_cfg_names;

typedef struct {
    const char *source;
    const dsg_cfg_index *ix;
    char *err;
    size_t errlen;
    dsg_cfg_names *names;         /* while the gaits are expanded */
    FILE *progress;               /* how far a large expansion has come (NULL: not said) */
    const dsg_cfg_schema *schema; /* for messages that name the allowed keys and values */
} dsg_cfg_ctx;

/* "FILE:LINE: key 'PATH': reason" at the line of PATH, or of its nearest listed parent.
 * Returns -1. */
/* FNV-1a of a string: the hash of the line index's paths and of the gaits' names. */
size_t dsg_cfg_hash(const char *s);

/* The line of path in the file: its own, else its nearest parent's, else 1. */
int dsg_cfg_path_line(const dsg_cfg_ctx *c, const char *path);

int dsg_cfg_fail(const dsg_cfg_ctx *c, const char *path, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* libcyaml's log, captured: the first error line, then a backtrace, innermost first. */
typedef struct {
    char first[256];
    char trace[8][96];
    int trace_line[8];
    int n_trace;
} dsg_cfg_cyaml_log;

void dsg_cfg_capture_log(cyaml_log_t level, void *ctx, const char *fmt, va_list args);

/* libcyaml's reason for the value at path (key: the unknown or missing key in the mapping
 * at path, else "") in our words: the allowed keys or values, the nearest of them, the
 * shape expected (dsg_config_words.c). */
void dsg_cfg_in_words(const dsg_cfg_ctx *c, const char *path, const char *key, const char *reason,
                      char *out, size_t len);

/* Turns a failed cyaml load into "FILE:LINE: key 'PATH': reason" in c->err. */
void dsg_cfg_cyaml_message(const dsg_cfg_ctx *c, const dsg_cfg_cyaml_log *b, cyaml_err_t e);

/* ---- Validation ---- */

/* v (when given) finite, copied to out. */
int dsg_cfg_need_finite(const dsg_cfg_ctx *c, const char *path, const double *v, double *out);

/* v within [lo, hi] (lo excluded when lo_open): huge numbers are errors too. */
int dsg_cfg_need_range(const dsg_cfg_ctx *c, const char *path, double v, double lo, int lo_open,
                       double hi);

/* v within the range of sweepable key k (the table's), else an error at path. */
int dsg_cfg_check_key(const dsg_cfg_ctx *c, const char *path, int k, double v);

/* An integer key written as a whole number (cyaml would read "1e308" as 1). */
int dsg_cfg_need_whole(const dsg_cfg_ctx *c, const char *path);

/* Letters, digits, '_', '-' and '.' only. */
int dsg_cfg_name_ok(const char *s);

/* Every number as written parses whole (cyaml reads "1e3x" as 1000). */
int dsg_cfg_check_number_texts(const dsg_cfg_ctx *c);

/* Before the schema reads anything: one YAML document, nested at most DSG_CFG_MAX_DEPTH
 * deep, integers in decimal digits (no leading zero), no hexadecimal number. Else -1
 * with a message naming the file, the line and the key. */
int dsg_cfg_check_document(const dsg_cfg_ctx *c);

/* The library-wide sections into cfg: model, contact, ocp, control. */
int dsg_cfg_build_model(const dsg_cfg_ctx *c, const raw_model *rm, dsg_config *cfg);
int dsg_cfg_build_contact(const dsg_cfg_ctx *c, const raw_contact *rc, dsg_config *cfg);
int dsg_cfg_build_ocp(const dsg_cfg_ctx *c, const raw_ocp *ro, ocp_options *o);
int dsg_cfg_build_control(const dsg_cfg_ctx *c, const raw_control *rc, dsg_control *o);
/* actuation: (SPEC 10.1) into cfg->actuation: legs, unbounded, no motor when absent. */
int dsg_cfg_build_actuation(const dsg_cfg_ctx *c, const raw_actuation *ra, dsg_config *cfg);
/* animation.cycles (SPEC 9.5): cycles of the optimal gait per animation, 0: none. */
int dsg_cfg_build_animation(const dsg_cfg_ctx *c, const raw_animation *ra, int *cycles);

/* The resonance band of analysis: (SPEC 9.2), its defaults when absent. */
int dsg_cfg_build_resonance(const dsg_cfg_ctx *c, const raw_analysis *ra, dsg_resonance_band *b);
/* Whether the Floquet multipliers are computed (analysis.floquet, default true). */
int dsg_cfg_build_floquet(const dsg_cfg_ctx *c, const raw_analysis *ra, int *on);

/* analysis.margins (default on): the loop-rate and delay margins of SPEC 10.3. */
int dsg_cfg_build_margins(const dsg_cfg_ctx *c, const raw_analysis *ra, int *on);
/* The simulations' integrator and tolerance (sim:, SPEC 9.4) into cfg. */
int dsg_cfg_build_sim(const dsg_cfg_ctx *c, const raw_sim *rs, dsg_config *cfg);

/* ---- Expansion ---- */

/* ---- Design (dsg_config_design.c) ---- */

/* The design: block of gait entry `entry` into out->design (after its model and contact);
 * swept_period (NaN: not swept) replaces design.period, and base_ks, base_kc are the gait's
 * stiffnesses. */
int dsg_cfg_gait_design(const dsg_cfg_ctx *c, const raw_design *rd, int entry, double swept_period,
                        const char *swept_path, const dsg_config *cfg, double base_ks,
                        double base_kc, dsg_gait *out);

/* The library's design: block into cfg->shared_design (after the gaits). */
int dsg_cfg_shared_design(const dsg_cfg_ctx *c, const raw_shared_design *rd, dsg_config *cfg);

/* The gaits of rc, swept and with their contacts, appended to cfg in the config's order. */
int dsg_cfg_expand_gaits(const dsg_cfg_ctx *c, const raw_config *rc, dsg_config *cfg);

#endif
