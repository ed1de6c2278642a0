/* Validation of a config's numbers and of its library-wide sections (model, contact, ocp,
 * control), each error naming file, line and key. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dsg_config_impl.h"

/* The numeric keys besides the sweepable ones (dsg_cfg_sweep_keys). */
static const char *const numeric_keys[] = {
    "leg_mass",    "leg_length", "gravity", "leg_stiffness", "hip_stiffness",   "damping",
    "J",           "K",          "G",       "walking_gamma", "intervals",       "coarse_intervals",
    "u_max",       "max_iter",   "tol",     "period_min",    "period_max",      "sigma_v",
    "sigma_f",     "kp",         "kd",      "k_phase",       "k_freq",          "k_effort",
    "time_budget", "period",     "omega",   "weight",        "torque_constant", "resistance",
    "gear_ratio",  "sigma_p",    "rate",    "delay",         "angle",           "velocity",
    "quantum",     "seed"};

static int is_numeric_key(const char *name)
{
    for (size_t k = 0; k < sizeof numeric_keys / sizeof numeric_keys[0]; k++)
        if (strcmp(name, numeric_keys[k]) == 0)
            return 1;
    for (int k = 0; k < dsg_cfg_n_sweep_keys; k++)
        if (strcmp(name, dsg_cfg_sweep_keys[k].key) == 0)
            return 1;
    return 0;
}

/* cyaml reads "1e3x" as 1000 and "1e308" for an integer as 1, so the text of each numeric
 * key is checked here. */
int dsg_cfg_check_number_texts(const dsg_cfg_ctx *c)
{
    for (int i = 0; i < c->ix->n; i++) {
        const char *path = dsg_cfg_index_path(c->ix, i), *value = dsg_cfg_index_value(c->ix, i);
        if (!value[0])
            continue;
        char leaf[160];
        snprintf(leaf, sizeof leaf, "%s", path);
        char *br = strrchr(leaf, '[');
        if (br && br[strlen(br) - 1] == ']')
            *br = '\0';
        const char *name = strrchr(leaf, '.') ? strrchr(leaf, '.') + 1 : leaf;
        if (!is_numeric_key(name))
            continue;
        char *end = NULL;
        errno = 0;
        double v = strtod(value, &end);
        (void)v;
        if (end == value || *end != '\0' || errno == ERANGE)
            return dsg_cfg_fail(c, path, "'%s' is not a number that fits a double", value);
    }
    return 0;
}

/* The keys the schema reads as integers: decimal digits only (a sign allowed), never octal
 * or hexadecimal; a leading zero is refused rather than guessed at ("010" is neither 8
 * nor silently 10). */
static const char *const integer_keys[] = {"intervals", "coarse_intervals", "max_iter",
                                           "points",    "cycles",           "max_gaits"};

static const char *leaf_name(const char *path, char *leaf, size_t len)
{
    snprintf(leaf, len, "%s", path);
    char *br = strrchr(leaf, '[');
    if (br && br[strlen(br) - 1] == ']')
        *br = '\0';
    return strrchr(leaf, '.') ? strrchr(leaf, '.') + 1 : leaf;
}

/* The text of one number: "" when it is one of its kind, else why not. */
static const char *number_text_problem(const char *name, const char *value)
{
    const char *d = value + (value[0] == '-' || value[0] == '+');
    int integer = 0;
    for (size_t k = 0; k < sizeof integer_keys / sizeof integer_keys[0]; k++)
        integer |= strcmp(name, integer_keys[k]) == 0;
    if ((integer || is_numeric_key(name)) && d[0] == '0' && (d[1] == 'x' || d[1] == 'X'))
        return "a hexadecimal number: write it in decimal";
    if (integer) {
        size_t n = strspn(d, "0123456789");
        if (n == 0 || d[n] != '\0')
            return "not a whole number in decimal digits";
        if (d[0] == '0' && n > 1)
            return "a whole number with a leading zero: write it without (it is not octal)";
    }
    return "";
}

int dsg_cfg_check_document(const dsg_cfg_ctx *c)
{
    if (c->ix->too_deep_line) {
        snprintf(c->err, c->errlen,
                 "%s:%d: key '(document)': nested more than %d levels deep: not a config",
                 c->source, c->ix->too_deep_line, DSG_CFG_MAX_DEPTH);
        return -1;
    }
    if (c->ix->second_doc_line) {
        snprintf(c->err, c->errlen,
                 "%s:%d: key '(document)': a second YAML document: a config is one document",
                 c->source, c->ix->second_doc_line);
        return -1;
    }
    for (int i = 0; i < c->ix->n; i++) {
        const char *path = dsg_cfg_index_path(c->ix, i), *value = dsg_cfg_index_value(c->ix, i);
        char leaf[160];
        const char *name = leaf_name(path, leaf, sizeof leaf), *why;
        if (value[0] && *(why = number_text_problem(name, value)))
            return dsg_cfg_fail(c, path, "'%s' is %s", value, why);
    }
    return 0;
}

int dsg_cfg_build_model(const dsg_cfg_ctx *c, const raw_model *rm, dsg_config *cfg)
{
    dyn_physical p = dyn_physical_nominal();
    if (rm) {
        if (dsg_cfg_need_finite(c, "model.leg_mass", rm->leg_mass, &p.leg_mass) ||
            dsg_cfg_need_finite(c, "model.leg_length", rm->leg_length, &p.leg_length) ||
            dsg_cfg_need_finite(c, "model.gravity", rm->gravity, &p.gravity) ||
            dsg_cfg_need_finite(c, "model.leg_stiffness", rm->leg_stiffness, &p.leg_stiffness) ||
            dsg_cfg_need_finite(c, "model.hip_stiffness", rm->hip_stiffness, &p.hip_stiffness) ||
            dsg_cfg_need_finite(c, "model.damping", rm->damping, &p.damping))
            return -1;
    }
    /* Mass and length positive, the rest non-negative, within bounds far beyond any robot
     * so that the model stays finite: the ranges of the sweepable-key table, which a gait's
     * own robot meets too. */
    const struct {
        const char *key;
        double v;
    } robot[] = {{"leg_mass", p.leg_mass},
                 {"leg_length", p.leg_length},
                 {"leg_stiffness", p.leg_stiffness},
                 {"hip_stiffness", p.hip_stiffness},
                 {"damping", p.damping}};
    for (size_t k = 0; k < sizeof robot / sizeof robot[0]; k++) {
        char path[64];
        snprintf(path, sizeof path, "model.%s", robot[k].key);
        if (dsg_cfg_check_key(c, path, dsg_cfg_sweep_key_find(robot[k].key), robot[k].v))
            return -1;
    }
    if (dsg_cfg_need_range(c, "model.gravity", p.gravity, 0.0, 0, 1e3))
        return -1;
    for (int i = 0; rm && i < 4; i++) {
        const double *m[3] = {rm->J, rm->K, rm->G};
        const char *name[3] = {"model.J", "model.K", "model.G"};
        for (int k = 0; k < 3; k++)
            if (m[k] && dsg_cfg_need_range(c, name[k], m[k][i], -1e9, 0, 1e9))
                return -1;
    }
    char why[200];
    int given = rm && (rm->J || rm->K || rm->G);
    cfg->physical = p;
    cfg->model_matrices = given;
    if (!given) {
        if (dyn_model_from_physical(&p, &cfg->model, why, sizeof why))
            return dsg_cfg_fail(c, "model", "%s", why);
        return 0;
    }
    if (!(rm->J && rm->K && rm->G))
        return dsg_cfg_fail(c, rm->J ? (rm->K ? "model.G" : "model.K") : "model.J",
                            "J, K and G must be given together (2x2, four numbers row by row)");
    double J[2][2], K[2][2], G[2][2];
    for (int i = 0; i < 4; i++) {
        J[i / 2][i % 2] = rm->J[i];
        K[i / 2][i % 2] = rm->K[i];
        G[i / 2][i % 2] = rm->G[i];
    }
    if (dyn_model_from_matrices(J, K, G, p.damping, p.leg_length, &cfg->model, why, sizeof why))
        return dsg_cfg_fail(c, strstr(why, "J must") ? "model.J" : "model.K", "%s", why);
    return 0;
}

int dsg_cfg_build_contact(const dsg_cfg_ctx *c, const raw_contact *rc, dsg_config *cfg)
{
    cfg->walking_gamma = 20000.0;
    if (!rc || !rc->walking_gamma)
        return 0;
    cfg->walking_gamma = *rc->walking_gamma;
    return dsg_cfg_check_key(c, "contact.walking_gamma", dsg_cfg_sweep_key_find("walking_gamma"),
                             cfg->walking_gamma);
}

/* Controller gains: NaN keeps the controller's default. */
/* control: rate, delay, noise, quantum, seed (SPEC 10.3). */
static int build_sampling(const dsg_cfg_ctx *c, const raw_control *rc, dsg_control *o)
{
    const struct {
        const char *key;
        const double *v;
        double *out, hi;
        const char *unit;
    } f[] = {
        {"control.rate", rc->rate, &o->rate, 1e6, "Hz"},
        {"control.delay", rc->delay, &o->delay, 10.0, "s"},
        {"control.noise.angle", rc->noise ? rc->noise->angle : NULL, &o->noise_angle, 1.0, "rad"},
        {"control.noise.velocity", rc->noise ? rc->noise->velocity : NULL, &o->noise_velocity,
         100.0, "rad/s"},
        {"control.quantum", rc->quantum, &o->quantum, 0.1, "rad"}};
    for (size_t k = 0; k < sizeof f / sizeof f[0]; k++) {
        if (!f[k].v)
            continue;
        if (!(*f[k].v >= 0.0) || !(*f[k].v <= f[k].hi))
            return dsg_cfg_fail(c, f[k].key, "must lie in [0, %g] %s (got %g)", f[k].hi, f[k].unit,
                                *f[k].v);
        *f[k].out = *f[k].v;
    }
    if (o->rate > 0.0 && o->rate < 1.0)
        return dsg_cfg_fail(c, "control.rate", "must be 0 (continuous) or at least 1 Hz (got %g)",
                            o->rate);
    if (rc->seed) {
        if (dsg_cfg_need_whole(c, "control.seed"))
            return -1;
        if (*rc->seed < 0)
            return dsg_cfg_fail(c, "control.seed", "must be a whole number >= 0 (got %d)",
                                *rc->seed);
        o->seed = *rc->seed;
    }
    return 0;
}

int dsg_cfg_build_control(const dsg_cfg_ctx *c, const raw_control *rc, dsg_control *o)
{
    *o = (dsg_control){.kp = NAN, .kd = NAN, .k_phase = NAN, .k_freq = NAN, .k_effort = NAN};
    if (!rc)
        return 0;
    const struct {
        const char *key;
        const double *v;
        double *out;
    } f[] = {{"control.kp", rc->kp, &o->kp},
             {"control.kd", rc->kd, &o->kd},
             {"control.k_phase", rc->k_phase, &o->k_phase},
             {"control.k_freq", rc->k_freq, &o->k_freq},
             {"control.k_effort", rc->k_effort, &o->k_effort}};
    for (size_t k = 0; k < sizeof f / sizeof f[0]; k++) {
        if (!f[k].v)
            continue;
        if (!(*f[k].v >= 0.0) || !isfinite(*f[k].v) || *f[k].v > 1e6)
            return dsg_cfg_fail(c, f[k].key, "must be a gain in [0, 1e6] (got %g)", *f[k].v);
        *f[k].out = *f[k].v;
    }
    if (build_sampling(c, rc, o))
        return -1;
    if (!isnan(o->k_freq) && o->k_freq > 0.0 && !isnan(o->k_phase) && o->k_phase == 0.0)
        return dsg_cfg_fail(c, "control.k_phase",
                            "must be positive when k_freq is (the oscillator "
                            "would not lock)");
    return 0;
}

int dsg_cfg_build_ocp(const dsg_cfg_ctx *c, const raw_ocp *ro, ocp_options *o)
{
    *o = ocp_options_default();
    if (!ro)
        return 0;
    if (dsg_cfg_need_whole(c, "ocp.intervals") || dsg_cfg_need_whole(c, "ocp.max_iter") ||
        dsg_cfg_need_whole(c, "ocp.coarse_intervals"))
        return -1;
    if (ro->intervals) {
        if (*ro->intervals < 2 || *ro->intervals > 100000)
            return dsg_cfg_fail(c, "ocp.intervals", "must lie in [2, 100000] (got %d)",
                                *ro->intervals);
        o->intervals = *ro->intervals;
    }
    if (ro->coarse_intervals) {
        if (*ro->coarse_intervals < 0 || *ro->coarse_intervals == 1 ||
            *ro->coarse_intervals > 100000)
            return dsg_cfg_fail(c, "ocp.coarse_intervals",
                                "must be 0 (off) or lie in [2, 100000] (got %d)",
                                *ro->coarse_intervals);
        o->coarse_intervals = *ro->coarse_intervals;
    }
    if (ro->method)
        o->method = (ocp_method)*ro->method;
    if (ro->hessian)
        o->hessian = (ocp_hessian)*ro->hessian;
    if (ro->objective)
        o->objective = (ocp_objective)*ro->objective;
    if (ro->u_max)
        return dsg_cfg_fail(c, "ocp.u_max",
                            "is now actuation.u_max (N m, the bound of every actuator, "
                            "also in the simulations): write actuation: { u_max: %g }",
                            *ro->u_max);
    if (dsg_cfg_need_finite(c, "ocp.tol", ro->tol, &o->tol) ||
        dsg_cfg_need_finite(c, "ocp.period_min", ro->period_min, &o->period_min) ||
        dsg_cfg_need_finite(c, "ocp.period_max", ro->period_max, &o->period_max))
        return -1;
    if (dsg_cfg_need_range(c, "ocp.tol", o->tol, 0.0, 1, 1.0) ||
        (ro->period_min && dsg_cfg_need_range(c, "ocp.period_min", o->period_min, 0.0, 1, 1e6)) ||
        (ro->period_max && dsg_cfg_need_range(c, "ocp.period_max", o->period_max, 0.0, 1, 1e6)))
        return -1;
    if (ro->period_max && ro->period_min && !(o->period_max > o->period_min))
        return dsg_cfg_fail(c, "ocp.period_max", "must be above period_min (got %g)",
                            o->period_max);
    if (ro->max_iter) {
        if (*ro->max_iter < 0)
            return dsg_cfg_fail(c, "ocp.max_iter", "must be non-negative (got %d)", *ro->max_iter);
        o->max_iter = *ro->max_iter;
    }
    if (dsg_cfg_need_finite(c, "ocp.time_budget", ro->time_budget, &o->time_budget) ||
        dsg_cfg_need_range(c, "ocp.time_budget", o->time_budget, 0.0, 1, 1e7))
        return -1;
    if (ro->smoothing) {
        o->n_stages = (int)ro->smoothing_count;
        for (unsigned k = 0; k < ro->smoothing_count; k++) {
            char p[64];
            double sv = *ro->smoothing[k].sigma_v, sf = *ro->smoothing[k].sigma_f;
            /* The power's width, unless given: a decade a stage, down to 0.1 W. */
            double sp = ro->smoothing[k].sigma_p
                            ? *ro->smoothing[k].sigma_p
                            : 0.1 * pow(10.0, (double)(ro->smoothing_count - 1 - k));
            snprintf(p, sizeof p, "ocp.smoothing[%u].sigma_v", k);
            if (dsg_cfg_need_range(c, p, sv, 0.0, 1, 1e3))
                return -1;
            snprintf(p, sizeof p, "ocp.smoothing[%u].sigma_f", k);
            if (dsg_cfg_need_range(c, p, sf, 0.0, 1, 1e6))
                return -1;
            snprintf(p, sizeof p, "ocp.smoothing[%u].sigma_p", k);
            if (dsg_cfg_need_range(c, p, sp, 0.0, 1, 1e6))
                return -1;
            o->schedule[k] = (dyn_smoothing){.sigma_v = sv, .sigma_f = sf, .sigma_p = sp};
        }
    }
    return 0;
}

int dsg_cfg_build_actuation(const dsg_cfg_ctx *c, const raw_actuation *ra, dsg_config *cfg)
{
    cfg->actuation = dyn_actuation_default();
    if (!(ra && ra->motor) && cfg->ocp.objective == OCP_OBJECTIVE_ELECTRICAL)
        return dsg_cfg_fail(c, "ocp.objective",
                            "electrical needs actuation.motor: { torque_constant, resistance, "
                            "gear_ratio }");
    if (!ra)
        return 0;
    dyn_actuation *a = &cfg->actuation;
    if (ra->type)
        a->type = (dyn_actuation_type)*ra->type;
    if (ra->u_max) {
        if (dsg_cfg_check_key(c, "actuation.u_max", dsg_cfg_sweep_key_find("u_max"), *ra->u_max))
            return -1;
        a->u_max = *ra->u_max;
    }
    const raw_motor *m = ra->motor;
    if (!m)
        return 0;
    a->motor.gear_ratio = 1.0;
    if (dsg_cfg_need_finite(c, "actuation.motor.torque_constant", m->torque_constant,
                            &a->motor.torque_constant) ||
        dsg_cfg_need_finite(c, "actuation.motor.resistance", m->resistance, &a->motor.resistance) ||
        dsg_cfg_need_finite(c, "actuation.motor.gear_ratio", m->gear_ratio, &a->motor.gear_ratio))
        return -1;
    if (dsg_cfg_need_range(c, "actuation.motor.torque_constant", a->motor.torque_constant, 0.0, 1,
                           1e6) ||
        dsg_cfg_need_range(c, "actuation.motor.resistance", a->motor.resistance, 0.0, 0, 1e9) ||
        dsg_cfg_need_range(c, "actuation.motor.gear_ratio", a->motor.gear_ratio, 0.0, 1, 1e6))
        return -1;
    return 0;
}

/* Animations of 3 cycles unless configured; 0 turns them off. */
int dsg_cfg_build_animation(const dsg_cfg_ctx *c, const raw_animation *ra, int *cycles)
{
    *cycles = 3;
    if (!ra || !ra->cycles)
        return 0;
    if (dsg_cfg_need_whole(c, "animation.cycles"))
        return -1;
    if (*ra->cycles < 0 || *ra->cycles > 20)
        return dsg_cfg_fail(c, "animation.cycles", "must lie in [0, 20] (got %d)", *ra->cycles);
    *cycles = *ra->cycles;
    return 0;
}

/* The resonance band (SPEC 9.2): default 0.7 to 1.3 of omega_opt, 61 points. */
int dsg_cfg_build_resonance(const dsg_cfg_ctx *c, const raw_analysis *ra, dsg_resonance_band *b)
{
    *b = (dsg_resonance_band){.from = 0.7, .to = 1.3, .points = 61};
    const raw_resonance *rr = ra ? ra->resonance : NULL;
    if (!rr)
        return 0;
    if (dsg_cfg_need_whole(c, "analysis.resonance.points"))
        return -1;
    if (rr->points) {
        if (*rr->points < 0 || *rr->points > 10000)
            return dsg_cfg_fail(c, "analysis.resonance.points", "must lie in [0, 10000] (got %d)",
                                *rr->points);
        b->points = *rr->points;
    }
    if (rr->from && dsg_cfg_need_range(c, "analysis.resonance.from", *rr->from, 0.0, 1, 10.0))
        return -1;
    if (rr->to && dsg_cfg_need_range(c, "analysis.resonance.to", *rr->to, 0.0, 1, 10.0))
        return -1;
    b->from = rr->from ? *rr->from : b->from;
    b->to = rr->to ? *rr->to : b->to;
    if (!(b->from < b->to))
        return dsg_cfg_fail(c, rr->to ? "analysis.resonance.to" : "analysis.resonance.from",
                            "the band needs from < to (got %g to %g)", b->from, b->to);
    return 0;
}

/* The integrator by its name in the table (dyn_sim_integrator_named); a relative
 * tolerance for every simulation, absolute rtol / 100 (0: each simulation's default). */
int dsg_cfg_build_sim(const dsg_cfg_ctx *c, const raw_sim *rs, dsg_config *cfg)
{
    cfg->sim_integrator = dyn_sim_default_integrator();
    cfg->sim_rtol = 0.0;
    if (!rs)
        return 0;
    if (rs->integrator) {
        cfg->sim_integrator = dyn_sim_integrator_named(rs->integrator);
        if (!cfg->sim_integrator)
            return dsg_cfg_fail(c, "sim.integrator", "'%s': use erk or bdf", rs->integrator);
    }
    if (rs->rtol) {
        if (dsg_cfg_need_range(c, "sim.rtol", *rs->rtol, 1e-13, 0, 1e-4))
            return -1;
        cfg->sim_rtol = *rs->rtol;
    }
    return 0;
}

/* analysis.floquet: true or false as written (cyaml takes any other word for false). */
/* A true/false key of analysis: (default on). */
static int build_flag(const dsg_cfg_ctx *c, const bool *v, const char *path, int *on)
{
    *on = 1;
    if (!v)
        return 0;
    const char *t = dsg_cfg_index_text(c->ix, path);
    if (t && strcmp(t, "true") != 0 && strcmp(t, "false") != 0)
        return dsg_cfg_fail(c, path, "must be true or false (got '%s')", t);
    *on = *v;
    return 0;
}

int dsg_cfg_build_margins(const dsg_cfg_ctx *c, const raw_analysis *ra, int *on)
{
    return build_flag(c, ra ? ra->margins : NULL, "analysis.margins", on);
}

int dsg_cfg_build_floquet(const dsg_cfg_ctx *c, const raw_analysis *ra, int *on)
{
    return build_flag(c, ra ? ra->floquet : NULL, "analysis.floquet", on);
}
