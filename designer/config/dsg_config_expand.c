/* Gaits of a config: sweep expansion (SPEC 7) and each gait's
 * contact, with jogging partners matched to their walking gait value by value. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dsg_config_impl.h"

/* The value of sweepable key k in v (its slot), read and written. */
static double value_of(const dsg_cfg_values *v, int k)
{
    double x;
    memcpy(&x, (const char *)v + dsg_cfg_sweep_keys[k].slot, sizeof x);
    return x;
}

static void set_value(dsg_cfg_values *v, int k, double x)
{
    memcpy((char *)v + dsg_cfg_sweep_keys[k].slot, &x, sizeof x);
}

/* A gait before its contact: values, its config entry, and its place in the sweep. */
typedef struct {
    dsg_cfg_values v;
    int max_iter; /* -1: not given */
    int entry;
    int sweep_entry;           /* the entry whose sweep: gave the swept values */
    int at[DSG_CFG_SWEEP_MAX]; /* per key: its index in that sweep, -1: the gait's own */
    char suffix[64];
    int sweep_index; /* position in its entry's sweep product */
    int sweep_total;
    int last_key; /* fastest-varying swept key, -1 when not swept */
    double sweep_value;
    int n_swept;                       /* the swept keys, slowest-varying first */
    int swept_k[DSG_CFG_SWEEP_MAX];    /* their index in dsg_cfg_sweep_keys */
    double swept_v[DSG_CFG_SWEEP_MAX]; /* this gait's values of them */
} expanded;

typedef struct {
    expanded *v;
    int n, cap;
} expanded_list;

/* Where key k of gait e is written: its entry under sweep: or the gait's own key. */
static const char *value_path(const expanded *e, int k, char *p, size_t len)
{
    if (e->at[k] >= 0)
        snprintf(p, len, "gaits[%d].sweep.%s[%d]", e->sweep_entry, dsg_cfg_sweep_keys[k].key,
                 e->at[k]);
    else
        snprintf(p, len, "gaits[%d].%s", e->entry, dsg_cfg_sweep_keys[k].key);
    return p;
}

/* Checks one gait's values (before its contact is built). */
static int check_gait(const dsg_cfg_ctx *c, int gi, const raw_gait *g, const expanded *e)
{
    char p[128];
#define GPATH(key) (snprintf(p, sizeof p, "gaits[%d].%s", gi, key), p)
    for (int k = 0; k < dsg_cfg_n_sweep_keys; k++) {
        double v = value_of(&e->v, k);
        if (!isnan(v) && dsg_cfg_check_key(c, value_path(e, k, p, sizeof p), k, v))
            return -1;
    }
    double F_w = e->v.F_w, delta = e->v.delta, gamma = e->v.gamma;
    if (dsg_cfg_need_whole(c, GPATH("max_iter")))
        return -1;
    if (g->max_iter && (*g->max_iter < 0 || *g->max_iter > 1000000))
        return dsg_cfg_fail(c, GPATH("max_iter"), "must lie in [0, 1000000] (got %d)",
                            *g->max_iter);
    switch ((dyn_gait_type)*g->type) {
    case DYN_GAIT_WALKING:
        if (isnan(F_w))
            return dsg_cfg_fail(c, GPATH("F_w"), "a walking gait needs F_w (N)");
        if (!isnan(delta) && delta != 1.0)
            return dsg_cfg_fail(c, GPATH("delta"), "a walking gait has delta = 1 (got %g)", delta);
        if (g->match_area)
            return dsg_cfg_fail(c, GPATH("match_area"), "only a jogging gait matches an area");
        break;
    case DYN_GAIT_JOGGING:
        if (!isnan(e->v.walking_gamma))
            return dsg_cfg_fail(c,
                                value_path(e, dsg_cfg_sweep_key_find("walking_gamma"), p, sizeof p),
                                "a jogging gait's contact stiffness is gamma");
        if (isnan(delta))
            return dsg_cfg_fail(c, GPATH("delta"), "a jogging gait needs delta in (0, 1)");
        if (!isnan(F_w))
            return dsg_cfg_fail(c, GPATH("F_w"), "a jogging gait has no saturation (F = inf)");
        if (g->match_area && !isnan(gamma))
            return dsg_cfg_fail(c, GPATH("gamma"), "give either gamma or match_area, not both");
        if (!g->match_area && isnan(gamma))
            return dsg_cfg_fail(c, GPATH("gamma"),
                                "a jogging gait needs gamma (N/m) or match_area");
        break;
    case DYN_GAIT_FREE:
        if (!isnan(e->v.walking_gamma))
            return dsg_cfg_fail(c,
                                value_path(e, dsg_cfg_sweep_key_find("walking_gamma"), p, sizeof p),
                                "a free gait has no ground contact");
        if (!isnan(F_w) || !isnan(gamma) || g->match_area)
            return dsg_cfg_fail(c,
                                isnan(F_w) ? (isnan(gamma) ? GPATH("match_area") : GPATH("gamma"))
                                           : GPATH("F_w"),
                                "a free gait has no ground contact");
        break;
    }
#undef GPATH
    return 0;
}

static int same_sweep(const raw_sweep *a, const raw_sweep *b)
{
    for (int k = 0; k < dsg_cfg_n_sweep_keys; k++) {
        if (!a->v[k] != !b->v[k] || (a->v[k] && a->n[k] != b->n[k]))
            return 0;
        for (unsigned i = 0; a->v[k] && i < a->n[k]; i++)
            if (a->v[k][i] != b->v[k][i])
                return 0;
    }
    return 1;
}

/* The sweep of entry gi: its own, or that of the swept gait its area matches (SPEC 7).
 * *inherit is set when the sweep is the partner's. */
static int entry_sweep(const dsg_cfg_ctx *c, const raw_config *rc, unsigned gi,
                       const raw_sweep **sw, int *inherit, int *from)
{
    const raw_gait *g = &rc->gaits[gi];
    *sw = g->sweep;
    *inherit = 0;
    *from = (int)gi;
    if (!g->match_area)
        return 0;
    for (unsigned t = 0; t < rc->gaits_count; t++) {
        const raw_gait *w = &rc->gaits[t];
        if (t == gi || !w->sweep || !w->name || strcmp(w->name, g->match_area) != 0)
            continue;
        if (g->sweep && !same_sweep(g->sweep, w->sweep)) {
            char p[64];
            snprintf(p, sizeof p, "gaits[%u].sweep", gi);
            return dsg_cfg_fail(c, p,
                                "differs from the sweep of '%s', which it pairs with value "
                                "by value (give the same sweep, or none)",
                                g->match_area);
        }
        *sw = w->sweep;
        *inherit = 1;
        *from = (int)t;
    }
    return 0;
}

static int push(const dsg_cfg_ctx *c, expanded_list *l, const expanded *e)
{
    if (l->n == l->cap) {
        int cap = l->cap ? 2 * l->cap : 16;
        expanded *v = realloc(l->v, (size_t)cap * sizeof *v);
        if (!v)
            return dsg_cfg_fail(c, "gaits", "out of memory");
        l->v = v;
        l->cap = cap;
    }
    l->v[l->n++] = *e;
    return 0;
}

/* Entry gi expanded to the Cartesian product of its sweep, first key slowest. */
/* The entry's own name, checked, and its sweepable keys (NaN: not given) into base. */
static int entry_base(const dsg_cfg_ctx *c, const raw_gait *g, unsigned gi, expanded *base)
{
    char p[128];
    if (!dsg_cfg_name_ok(g->name)) {
        snprintf(p, sizeof p, "gaits[%u].name", gi);
        return dsg_cfg_fail(c, p, "'%s': use letters, digits, '_', '-' and '.' (not first) only",
                            g->name);
    }
    *base = (expanded){.max_iter = g->max_iter ? *g->max_iter : -1, .entry = (int)gi};
    for (int k = 0; k < dsg_cfg_n_sweep_keys; k++) {
        const double *given = g->value[k];
        if (given && !isfinite(*given)) {
            snprintf(p, sizeof p, "gaits[%u].%s", gi, dsg_cfg_sweep_keys[k].key);
            return dsg_cfg_fail(c, p, "must be a finite number");
        }
        set_value(&base->v, k, given ? *given : NAN);
    }
    return 0;
}

/* The keys sweep sw varies (NULL: none) into keys[*nk], and the size of its product in
 * *total, refused when it passes the room left under max_gaits. */
static int sweep_size(const dsg_cfg_ctx *c, const raw_sweep *sw, unsigned gi, long max_gaits,
                      long room, int *keys, int *nk, long *total)
{
    /* Counted against the limit before any gait is made (never past it: no overflow). */
    *total = 1;
    *nk = 0;
    for (int k = 0; sw && k < dsg_cfg_n_sweep_keys; k++)
        if (sw->v[k]) {
            keys[(*nk)++] = k;
            *total = *total <= room ? *total * (long)sw->n[k] : *total;
        }
    if (*total > room) {
        char p[128];
        snprintf(p, sizeof p, "gaits[%u]%s", gi, sw ? ".sweep" : "");
        return dsg_cfg_fail(c, p,
                            "the library expands to more than %ld gaits here (limits: { max_gaits: "
                            "N } raises the limit)",
                            max_gaits);
    }
    return 0;
}

/* The name suffix of a swept gait: _<key><value> per swept key. */
static void sweep_suffix(expanded *e, const int *keys, int nk, const double *val_of)
{
    size_t off = 0;
    for (int kk = 0; kk < nk; kk++) {
        char val[32];
        snprintf(val, sizeof val, "%.10g", val_of[keys[kk]]);
        off += (size_t)snprintf(e->suffix + off, sizeof e->suffix - off, "_%s%s",
                                dsg_cfg_sweep_keys[keys[kk]].key, val);
        if (off >= sizeof e->suffix)
            off = sizeof e->suffix - 1;
    }
}

/* Point s of the product of the sweep's nk keys (the last one varying fastest) into e. */
static void sweep_point(const raw_sweep *sw, const int *keys, int nk, int inherit, long s,
                        expanded *e)
{
    e->sweep_index = (int)s;
    long r = s;
    double val_of[DSG_CFG_SWEEP_MAX] = {0};
    for (int kk = nk - 1; kk >= 0; kk--) {
        int k = keys[kk];
        unsigned idx = (unsigned)(r % sw->n[k]);
        r /= sw->n[k];
        val_of[k] = sw->v[k][idx];
        /* An inherited walking-only key names the pair, not the jog. */
        if (!(inherit && (dsg_cfg_sweep_keys[k].flags & DSG_CFG_PAIRED))) {
            set_value(&e->v, k, val_of[k]);
            e->at[k] = (int)idx;
        }
    }
    if (nk)
        e->sweep_value = val_of[keys[nk - 1]];
    e->n_swept = nk;
    for (int kk = 0; kk < nk; kk++) {
        e->swept_k[kk] = keys[kk];
        e->swept_v[kk] = val_of[keys[kk]];
    }
    sweep_suffix(e, keys, nk, val_of);
}

static int expand_entry(const dsg_cfg_ctx *c, const raw_config *rc, unsigned gi, long max_gaits,
                        expanded_list *out)
{
    const raw_gait *g = &rc->gaits[gi];
    expanded base;
    if (entry_base(c, g, gi, &base))
        return -1;
    const raw_sweep *sw;
    int inherit;
    if (entry_sweep(c, rc, gi, &sw, &inherit, &base.sweep_entry))
        return -1;
    for (int k = 0; k < DSG_CFG_SWEEP_MAX; k++)
        base.at[k] = -1;
    int keys[DSG_CFG_SWEEP_MAX], nk;
    long total;
    if (sweep_size(c, sw, gi, max_gaits, max_gaits - out->n, keys, &nk, &total))
        return -1;
    base.sweep_total = (int)total;
    base.last_key = nk ? keys[nk - 1] : -1;
    for (long s = 0; s < total; s++) {
        expanded e = base;
        sweep_point(sw, keys, nk, inherit, s, &e);
        if (check_gait(c, (int)gi, g, &e) || push(c, out, &e))
            return -1;
        if (c->progress && out->n % DSG_CONFIG_PROGRESS_STEP == 0) {
            fprintf(c->progress, "expanding the library: %d gaits (entry %u of %u)\n", out->n,
                    gi + 1, rc->gaits_count);
            fflush(c->progress);
        }
    }
    return 0;
}

/* The names of the gaits resolved so far are hashed (c->names, open addressing, at most
 * half full), so that expanding n gaits takes time linear in n (a search of cfg->gaits per
 * gait was quadratic: 40,000 gaits took 10 s); dsg_cfg_hash is the line index's. */
static int find_gait(const dsg_cfg_ctx *c, const dsg_config *cfg, const char *name)
{
    const dsg_cfg_names *t = c->names;
    if (!t || !t->slot)
        return -1;
    for (size_t i = dsg_cfg_hash(name) & (t->cap - 1); t->slot[i] >= 0; i = (i + 1) & (t->cap - 1))
        if (strcmp(cfg->gaits[t->slot[i]].name, name) == 0)
            return t->slot[i];
    return -1;
}

static void add_gait_name(const dsg_cfg_ctx *c, const dsg_config *cfg, int gi)
{
    dsg_cfg_names *t = c->names;
    if (!t || !t->slot)
        return;
    size_t i = dsg_cfg_hash(cfg->gaits[gi].name) & (t->cap - 1);
    while (t->slot[i] >= 0)
        i = (i + 1) & (t->cap - 1);
    t->slot[i] = gi;
}

/* The contact of a jogging gait that matches the area of the gait named by its entry. */
static int matched_contact(const dsg_cfg_ctx *c, const raw_gait *g, const expanded *e,
                           const dsg_config *cfg, dsg_gait *out, char *why, size_t whylen)
{
    /* A jogging partner of a swept gait pairs with it value by value. */
    char target[DSG_NAME_MAX], p[128];
    snprintf(target, sizeof target, "%s%s", g->match_area, e->suffix);
    int t = find_gait(c, cfg, target);
    if (t < 0)
        t = find_gait(c, cfg, g->match_area);
    snprintf(p, sizeof p, "gaits[%d].match_area", e->entry);
    if (strcmp(g->match_area, g->name) == 0)
        return dsg_cfg_fail(c, p, "'%s' is this gait itself: match a walking gait", g->match_area);
    if (t < 0) {
        /* Not among the resolved gaits: absent, or itself a gait that matches (a chain or
         * cycle of match_area), as the config's own entries tell. */
        for (int k = 0;; k++) {
            char np[64], mp[64];
            snprintf(np, sizeof np, "gaits[%d].name", k);
            snprintf(mp, sizeof mp, "gaits[%d].match_area", k);
            const char *name = dsg_cfg_index_text(c->ix, np);
            if (!name)
                break;
            if (strcmp(name, g->match_area) == 0 && dsg_cfg_index_text(c->ix, mp))
                return dsg_cfg_fail(c, p,
                                    "'%s' matches another gait's area itself: match a walking "
                                    "gait (a gait whose contact is given)",
                                    g->match_area);
        }
        return dsg_cfg_fail(c, p, "no gait named '%s' to match", g->match_area);
    }
    if (cfg->gaits[t].match[0] || cfg->gaits[t].contact.type == DYN_GAIT_JOGGING)
        return dsg_cfg_fail(c, p,
                            "'%s' is a jogging gait%s: match a walking gait (a gait whose "
                            "contact is given)",
                            g->match_area, cfg->gaits[t].match[0] ? " that matches another" : "");
    if (cfg->gaits[t].contact.type == DYN_GAIT_FREE)
        return dsg_cfg_fail(c, p, "'%s' is a free gait: it has no contact area", g->match_area);
    snprintf(out->match, sizeof out->match, "%s", cfg->gaits[t].name);
    if (dyn_contact_jogging_matched(e->v.alpha, e->v.delta,
                                    dyn_contact_area(&cfg->gaits[t].contact), out->model.leg_length,
                                    &out->contact, why, whylen))
        return dsg_cfg_fail(c, p, "%s", why);
    return 0;
}

/* The gait's robot: the library's, or its physical parameters with the gait's own values. */
static int gait_model(const dsg_cfg_ctx *c, const expanded *e, const dsg_config *cfg, dsg_gait *out)
{
    out->model = cfg->model;
    out->leg_mass = isnan(e->v.leg_mass) ? cfg->physical.leg_mass : e->v.leg_mass;
    out->gravity = cfg->physical.gravity;
    out->walking_gamma = isnan(e->v.walking_gamma) ? cfg->walking_gamma : e->v.walking_gamma;
    int first = -1;
    for (int k = 0; k < dsg_cfg_n_sweep_keys && first < 0; k++)
        if ((dsg_cfg_sweep_keys[k].flags & DSG_CFG_ROBOT) && !isnan(value_of(&e->v, k)))
            first = k;
    if (first < 0)
        return 0;
    char p[128], why[200];
    value_path(e, first, p, sizeof p);
    if (cfg->model_matrices)
        return dsg_cfg_fail(c, p,
                            "a gait's own robot needs the library's model as physical "
                            "parameters (model: gives J, K and G)");
    dyn_physical ph = cfg->physical;
    const dsg_cfg_values *v = &e->v;
    ph.leg_mass = isnan(v->leg_mass) ? ph.leg_mass : v->leg_mass;
    ph.leg_length = isnan(v->leg_length) ? ph.leg_length : v->leg_length;
    ph.leg_stiffness = isnan(v->leg_stiffness) ? ph.leg_stiffness : v->leg_stiffness;
    ph.hip_stiffness = isnan(v->hip_stiffness) ? ph.hip_stiffness : v->hip_stiffness;
    ph.damping = isnan(v->damping) ? ph.damping : v->damping;
    if (dyn_model_from_physical(&ph, &out->model, why, sizeof why))
        return dsg_cfg_fail(c, p, "%s", why);
    return 0;
}

static int resolve_contact(const dsg_cfg_ctx *c, const raw_gait *g, const expanded *e,
                           const dsg_config *cfg, dsg_gait *out);

/* The gait of an expanded entry with its contact; matched gaits need their partner in cfg. */
static int resolve_gait(const dsg_cfg_ctx *c, const raw_gait *g, const expanded *e,
                        const dsg_config *cfg, dsg_gait *out)
{
    /* SPEC 10.1: the gait's u_max over the library's; without either the optimiser keeps
     * its box of ocp_options_default (far above any torque a built-in gait needs). */
    dyn_actuation act = cfg->actuation;
    if (!isnan(e->v.u_max))
        act.u_max = e->v.u_max;
    if (g->actuation)
        act.type = (dyn_actuation_type)*g->actuation;
    *out = (dsg_gait){.u_max = isfinite(act.u_max) ? act.u_max : cfg->ocp.u_max,
                      .actuation = act,
                      .max_iter = e->max_iter >= 0 ? e->max_iter : cfg->ocp.max_iter,
                      .entry = e->entry,
                      .sweep_index = e->sweep_index,
                      .sweep_total = e->sweep_total};
    snprintf(out->name, sizeof out->name, "%s%s", g->name, e->suffix);
    snprintf(out->base, sizeof out->base, "%s", g->name);
    char p[128];
    snprintf(p, sizeof p, "gaits[%d].name", e->entry);
    out->name_line = dsg_cfg_path_line(c, p);
    if (e->last_key >= 0) {
        snprintf(out->sweep_key, sizeof out->sweep_key, "%s", dsg_cfg_sweep_keys[e->last_key].key);
        out->sweep_value = e->sweep_value;
    }
    out->n_swept = e->n_swept;
    for (int kk = 0; kk < e->n_swept; kk++) {
        snprintf(out->swept_key[kk], sizeof out->swept_key[kk], "%s",
                 dsg_cfg_sweep_keys[e->swept_k[kk]].key);
        out->swept_value[kk] = e->swept_v[kk];
    }
    if (gait_model(c, e, cfg, out))
        return -1;
    /* The stiffnesses a design starts from (SPEC 9.1). */
    double ks = isnan(e->v.leg_stiffness) ? cfg->physical.leg_stiffness : e->v.leg_stiffness;
    double kc = isnan(e->v.hip_stiffness) ? cfg->physical.hip_stiffness : e->v.hip_stiffness;
    out->design.leg_stiffness = ks;
    out->design.hip_stiffness = kc;
    if (g->design || !isnan(e->v.design_period)) {
        int k = dsg_cfg_sweep_key_find("design_period");
        if (resolve_contact(c, g, e, cfg, out) ||
            dsg_cfg_gait_design(c, g->design, e->entry, e->v.design_period,
                                value_path(e, k, p, sizeof p), cfg, ks, kc, out))
            return -1;
        return 0;
    }
    return resolve_contact(c, g, e, cfg, out);
}

/* The contact of an expanded gait. */
static int resolve_contact(const dsg_cfg_ctx *c, const raw_gait *g, const expanded *e,
                           const dsg_config *cfg, dsg_gait *out)
{
    char p[128], why[200];
    double l = out->model.leg_length;
    int st = 0;
    snprintf(p, sizeof p, "gaits[%d]", e->entry);
    switch ((dyn_gait_type)*g->type) {
    case DYN_GAIT_WALKING:
        st = dyn_contact_walking(e->v.alpha, e->v.F_w,
                                 isnan(e->v.gamma) ? out->walking_gamma : e->v.gamma, l,
                                 &out->contact, why, sizeof why);
        break;
    case DYN_GAIT_FREE:
        /* A free gait has no contact: a contact key would be silently ignored. */
        for (int k = 0; k < dsg_cfg_n_sweep_keys; k++) {
            const char *key = dsg_cfg_sweep_keys[k].key;
            if (!isnan(value_of(&e->v, k)) &&
                (!strcmp(key, "delta") || !strcmp(key, "F_w") || !strcmp(key, "gamma")))
                return dsg_cfg_fail(c, value_path(e, k, p, sizeof p),
                                    "a free gait has no contact: %s does not apply", key);
        }
        if (g->match_area) {
            snprintf(p, sizeof p, "gaits[%d].match_area", e->entry);
            return dsg_cfg_fail(c, p, "a free gait has no contact area to match");
        }
        st = dyn_contact_free(e->v.alpha, l, &out->contact, why, sizeof why);
        break;
    case DYN_GAIT_JOGGING:
        /* delta = 1 is a contact over the whole swing: walking's (SPEC 2), not jogging. */
        if (e->v.delta >= 1.0)
            return dsg_cfg_fail(c, value_path(e, dsg_cfg_sweep_key_find("delta"), p, sizeof p),
                                "jogging needs delta < 1 (got %g; delta = 1 is walking)",
                                e->v.delta);
        if (g->match_area)
            return matched_contact(c, g, e, cfg, out, why, sizeof why);
        st = dyn_contact_jogging(e->v.alpha, e->v.delta, e->v.gamma, l, &out->contact, why,
                                 sizeof why);
        break;
    }
    return st ? dsg_cfg_fail(c, p, "%s", why) : 0;
}

int dsg_cfg_expand_gaits(const dsg_cfg_ctx *c, const raw_config *rc, dsg_config *cfg)
{
    expanded_list ex = {0};
    int status = 0;
    long max_gaits = DSG_CFG_MAX_GAITS;
    if (rc->limits && rc->limits->max_gaits) {
        max_gaits = *rc->limits->max_gaits;
        if (max_gaits < 1 || max_gaits > DSG_CFG_MAX_GAITS_LIMIT)
            status = dsg_cfg_fail(c, "limits.max_gaits", "must lie in [1, %d] (got %ld)",
                                  DSG_CFG_MAX_GAITS_LIMIT, max_gaits);
    }
    for (unsigned gi = 0; gi < rc->gaits_count && !status; gi++)
        status = expand_entry(c, rc, gi, max_gaits, &ex);
    /* Every gait in its place in the config's order, contacts resolved walking (and
     * unmatched) gaits first, then the gaits matching their area; a place not yet filled
     * has the name "", which no gait has. */
    dsg_cfg_names names = {0};
    dsg_cfg_ctx cn = *c;
    cn.names = &names;
    c = &cn;
    if (!status && ex.n > 0) {
        cfg->gaits = calloc((size_t)ex.n, sizeof *cfg->gaits);
        for (names.cap = 16; names.cap < 2 * (size_t)ex.n;)
            names.cap *= 2;
        names.slot = malloc(names.cap * sizeof *names.slot);
        if (!cfg->gaits || !names.slot)
            status = dsg_cfg_fail(c, "gaits", "out of memory");
        else
            cfg->n_gaits = ex.n;
        for (size_t k = 0; names.slot && k < names.cap; k++)
            names.slot[k] = -1;
    }
    for (int pass = 0; pass < 2 && !status; pass++) {
        for (int i = 0; i < ex.n && !status; i++) {
            const raw_gait *g = &rc->gaits[ex.v[i].entry];
            if ((g->match_area != NULL) != pass)
                continue;
            dsg_gait out;
            status = resolve_gait(c, g, &ex.v[i], cfg, &out);
            if (!status && find_gait(c, cfg, out.name) >= 0) {
                char p[128];
                snprintf(p, sizeof p, "gaits[%d].name", ex.v[i].entry);
                status = dsg_cfg_fail(c, p, "gait name '%s' is used twice", out.name);
            }
            if (!status) {
                cfg->gaits[i] = out;
                add_gait_name(c, cfg, i);
            }
        }
    }
    free(ex.v);
    free(names.slot);
    return status;
}
