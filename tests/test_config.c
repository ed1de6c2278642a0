/* Config loading: the built-in library, sweeps, and every invalid config of SPEC 7 named
 * by file, line and key. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "dsg_config.h"
#include "dsg_config_impl.h"
#include "dsg_library_load.h"
#include "dyn_freq.h"

/* Two models are the same robot: every matrix entry, the damping and the leg length. */
static int same_model(const dyn_model *a, const dyn_model *b)
{
    for (int i = 0; i < 2; i++)
        for (int k = 0; k < 2; k++)
            if (a->J[i][k] != b->J[i][k] || a->K[i][k] != b->K[i][k] || a->G[i][k] != b->G[i][k] ||
                a->Jinv[i][k] != b->Jinv[i][k])
                return 0;
    return a->mu == b->mu && a->leg_length == b->leg_length;
}

/* The built-in library, loaded once for a group of tests. */
static int builtin_setup(void **state)
{
    dsg_config *cfg = calloc(1, sizeof *cfg);
    char err[512];
    if (!cfg || dsg_library_load_data(dsg_builtin_paper_yaml, dsg_builtin_paper_yaml_len,
                                      "built-in", cfg, err, sizeof err)) {
        free(cfg);
        return -1;
    }
    *state = cfg;
    return 0;
}

static int builtin_teardown(void **state)
{
    dsg_config_free(*state);
    free(*state);
    return 0;
}

/* Fig. 1c of the paper: walking at F_w 100, 125, 150 N, each with its jogging partner. */
static void test_builtin_library_is_the_papers_six_gaits(void **state)
{
    const dsg_config *cfg = *state;
    assert_string_equal(cfg->library, "paper-fig1c");
    assert_int_equal(cfg->n_gaits, 6);
    const char *names[6] = {"walk_F100", "jog_F100",  "walk_F125",
                            "jog_F125",  "walk_F150", "jog_F150"};
    for (int i = 0; i < 6; i++) {
        assert_string_equal(cfg->gaits[i].name, names[i]);
        const dyn_contact *c = &cfg->gaits[i].contact;
        assert_true(fabs(c->alpha - 0.4) < 1e-15);
        if (i % 2 == 0) {
            assert_int_equal(c->type, DYN_GAIT_WALKING);
            int pair = i / 2; /* walk_F100, jog_F100, walk_F125, ... */
            assert_true(c->F_max == 100.0 + 25.0 * pair);
            assert_true(c->gamma == 20000.0);
        } else {
            assert_int_equal(c->type, DYN_GAIT_JOGGING);
            assert_true(isinf(c->F_max));
            assert_string_equal(cfg->gaits[i].match, names[i - 1]);
        }
    }
}

/* Each jogging gait is the equal-area partner of the walking gait before it. */
static void test_builtin_jogs_match_their_walks_area(void **state)
{
    const dsg_config *cfg = *state;
    for (int i = 1; i < cfg->n_gaits; i += 2) {
        double Iw = dyn_contact_area(&cfg->gaits[i - 1].contact);
        assert_true(fabs(dyn_contact_area(&cfg->gaits[i].contact) - Iw) <= 1e-10 * Iw);
    }
}

/* The nominal model of SPEC 2. */
static void test_builtin_model_is_spec2_nominal(void **state)
{
    const dsg_config *cfg = *state;
    assert_true(fabs(cfg->model.J[0][0] - 10.0 / 3.0) < 1e-14);
    assert_true(fabs(cfg->model.G[1][1] - 49.05) < 1e-12);
    assert_true(cfg->model.K[0][1] == -100.0 && cfg->model.K[0][0] == 200.0);
}

/* The jogging partner carries the walking gait's sweep and pairs value by value: its own
 * copy of the sweep is accepted when identical. */
static void test_partner_with_the_same_sweep_pairs_value_by_value(void **state)
{
    (void)state;
    const char *y = "library: sw\n"
                    "gaits:\n"
                    "  - name: walk\n"
                    "    type: walking\n"
                    "    alpha: 0.4\n"
                    "    F_w: 100\n"
                    "    sweep: { F_w: [100, 125], alpha: [0.3, 0.4] }\n"
                    "  - name: jog\n"
                    "    type: jogging\n"
                    "    alpha: 0.4\n"
                    "    delta: 0.3\n"
                    "    match_area: walk\n"
                    "    sweep: { F_w: [100, 125], alpha: [0.3, 0.4] }\n";
    dsg_config cfg;
    char err[512];
    assert_int_equal(dsg_library_load_data(y, strlen(y), "sw.yaml", &cfg, err, sizeof err), 0);
    assert_int_equal(cfg.n_gaits, 8);
    for (int i = 0; i < 4; i++) {
        const dsg_gait *w = &cfg.gaits[i], *j = &cfg.gaits[4 + i];
        char want[80];
        snprintf(want, sizeof want, "jog%s", w->name + 4);
        assert_string_equal(j->name, want);
        assert_string_equal(j->match, w->name);
        assert_true(j->contact.alpha == w->contact.alpha);
        assert_true(fabs(dyn_contact_area(&j->contact) - dyn_contact_area(&w->contact)) <
                    1e-9 * dyn_contact_area(&w->contact));
        assert_int_equal(j->sweep_index, i);
    }
    assert_string_equal(cfg.gaits[7].name, "jog_alpha0.4_F_w125");
    assert_string_equal(cfg.gaits[7].sweep_key, "F_w");
    dsg_config_free(&cfg);
}

/* Without its own sweep the partner inherits it. */
static void test_partner_without_a_sweep_inherits_it(void **state)
{
    (void)state;
    const char *inh =
        "library: sw\n"
        "gaits:\n"
        "  - { name: walk, type: walking, alpha: 0.4, F_w: 100,\n"
        "      sweep: { F_w: [80, 100, 120] } }\n"
        "  - { name: jog, type: jogging, alpha: 0.4, delta: 0.3, match_area: walk }\n";
    dsg_config cfg;
    char err[512];
    assert_int_equal(dsg_library_load_data(inh, strlen(inh), "inh.yaml", &cfg, err, sizeof err), 0);
    assert_int_equal(cfg.n_gaits, 6);
    assert_string_equal(cfg.gaits[4].name, "jog_F_w100");
    assert_string_equal(cfg.gaits[4].match, "walk_F_w100");
    assert_true(cfg.gaits[5].sweep_value == 120.0);
    dsg_config_free(&cfg);
}

/* A partner with a different sweep is an error naming its sweep. */
static void test_partner_with_another_sweep_refused(void **state)
{
    (void)state;
    const char *bad = "library: sw\n"
                      "gaits:\n"
                      "  - { name: walk, type: walking, alpha: 0.4, F_w: 100,\n"
                      "      sweep: { F_w: [80, 100, 120] } }\n"
                      "  - { name: jog, type: jogging, alpha: 0.4, delta: 0.3, match_area: walk,\n"
                      "      sweep: { alpha: [0.3, 0.4] } }\n";
    dsg_config cfg;
    char err[512];
    assert_int_equal(dsg_library_load_data(bad, strlen(bad), "bad.yaml", &cfg, err, sizeof err),
                     -1);
    printf("%s\n", err);
    assert_non_null(strstr(err, "bad.yaml:6: key 'gaits[1].sweep'"));
}

/* A sweep of two keys is their product, the later key of the table (F_w after alpha)
 * varying fastest, named by both. */
static void test_two_key_sweep_is_their_product(void **state)
{
    (void)state;
    const char *ok = "library: sw\n"
                     "gaits:\n"
                     "  - { name: walk, type: walking, alpha: 0.4, F_w: 100,\n"
                     "      sweep: { alpha: [0.3, 0.4], F_w: [100, 125, 150] } }\n";
    dsg_config cfg;
    char err[512];
    assert_int_equal(dsg_library_load_data(ok, strlen(ok), "ok.yaml", &cfg, err, sizeof err), 0);
    assert_int_equal(cfg.n_gaits, 6);
    assert_string_equal(cfg.gaits[0].name, "walk_alpha0.3_F_w100");
    assert_string_equal(cfg.gaits[5].name, "walk_alpha0.4_F_w150");
    assert_true(cfg.gaits[4].contact.F_max == 125.0);
    dsg_config_free(&cfg);
}

/* A gait sweeping the robot (SPEC 9.6) has its own model, built from the library's physical
 * parameters with the swept values: K = [[k_l + k_h, -k_h], [-k_h, k_l + k_h]] and
 * J11 = m l^2 / 3 (SPEC 2); the other gaits keep the library's model. */
static void test_robot_sweep_models(void **state)
{
    (void)state;
    const char *y =
        "library: robot\n"
        "model: { leg_mass: 10, leg_length: 1, leg_stiffness: 100, hip_stiffness: 100 }\n"
        "gaits:\n"
        "  - { name: walk, type: walking, alpha: 0.4, F_w: 100, leg_mass: 8,\n"
        "      sweep: { leg_stiffness: [80, 120], hip_stiffness: [50, 150] } }\n"
        "  - { name: free, type: free, alpha: 0.4 }\n";
    dsg_config cfg;
    char err[512];
    assert_int_equal(dsg_library_load_data(y, strlen(y), "robot.yaml", &cfg, err, sizeof err), 0);
    assert_int_equal(cfg.n_gaits, 5);
    const double kl[4] = {80, 80, 120, 120}, kh[4] = {50, 150, 50, 150};
    for (int i = 0; i < 4; i++) {
        const dsg_gait *g = &cfg.gaits[i];
        char want[80];
        snprintf(want, sizeof want, "walk_leg_stiffness%g_hip_stiffness%g", kl[i], kh[i]);
        assert_string_equal(g->name, want);
        assert_true(g->model.K[0][0] == kl[i] + kh[i] && g->model.K[1][1] == kl[i] + kh[i]);
        assert_true(g->model.K[0][1] == -kh[i] && g->model.K[1][0] == -kh[i]);
        assert_true(fabs(g->model.J[0][0] - 8.0 / 3.0) < 1e-14);
        assert_string_equal(g->sweep_key, "hip_stiffness");
        assert_true(g->sweep_value == kh[i]);
    }
    assert_true(same_model(&cfg.gaits[4].model, &cfg.model));
    dsg_config_free(&cfg);
}

/* A jogging partner of a robot sweep runs on the same robot as its walking gait, value by
 * value, and matches its area; walking_gamma is the walking contact's and names the pair. */
static void test_robot_sweep_pairing(void **state)
{
    (void)state;
    const char *y = "library: robot\n"
                    "gaits:\n"
                    "  - { name: walk, type: walking, alpha: 0.4, F_w: 100,\n"
                    "      sweep: { leg_length: [0.8, 1.2], walking_gamma: [1e4, 3e4] } }\n"
                    "  - { name: jog, type: jogging, alpha: 0.4, delta: 0.3, match_area: walk }\n";
    dsg_config cfg;
    char err[512];
    assert_int_equal(dsg_library_load_data(y, strlen(y), "pair.yaml", &cfg, err, sizeof err), 0);
    assert_int_equal(cfg.n_gaits, 8);
    const double len[4] = {0.8, 0.8, 1.2, 1.2}, wg[4] = {1e4, 3e4, 1e4, 3e4};
    for (int i = 0; i < 4; i++) {
        const dsg_gait *w = &cfg.gaits[i], *j = &cfg.gaits[4 + i];
        char want[80];
        snprintf(want, sizeof want, "jog%s", w->name + 4);
        assert_string_equal(j->name, want);
        assert_string_equal(j->match, w->name);
        assert_true(w->model.leg_length == len[i] && j->model.leg_length == len[i]);
        assert_true(w->contact.leg_length == len[i] && j->contact.leg_length == len[i]);
        assert_true(same_model(&w->model, &j->model));
        assert_true(w->contact.gamma == wg[i]);
        double Iw = dyn_contact_area(&w->contact);
        assert_true(fabs(dyn_contact_area(&j->contact) - Iw) <= 1e-10 * Iw);
    }
    /* The area grows with the walking stiffness, so the partners differ pair by pair. */
    assert_true(dyn_contact_area(&cfg.gaits[5].contact) > dyn_contact_area(&cfg.gaits[4].contact));
    dsg_config_free(&cfg);
}

/* Every swept robot value is checked like the library's own, named by its sweep entry. */
static void test_robot_sweep_invalid(void **state)
{
    (void)state;
    static const struct {
        const char *key;
        const char *bad; /* out of the library's range */
    } keys[] = {{"leg_mass", "0"},        {"leg_length", "-1"}, {"leg_stiffness", "-1"},
                {"hip_stiffness", "2e9"}, {"damping", "-0.1"},  {"walking_gamma", "0"}};
    for (size_t k = 0; k < sizeof keys / sizeof keys[0]; k++) {
        char y[512], want[160], err[512] = "";
        dsg_config cfg;
        snprintf(y, sizeof y,
                 "library: x\ngaits:\n  - name: w\n    type: walking\n    alpha: 0.4\n"
                 "    F_w: 100\n    sweep:\n      %s: [1, %s]\n",
                 keys[k].key, keys[k].bad);
        assert_int_equal(dsg_library_load_data(y, strlen(y), "bad.yaml", &cfg, err, sizeof err),
                         -1);
        snprintf(want, sizeof want, "bad.yaml:8: key 'gaits[0].sweep.%s[1]'", keys[k].key);
        if (!strstr(err, want))
            fail_msg("swept %s: \"%s\" lacks \"%s\"", keys[k].key, err, want);
        /* The same value given on the gait itself. */
        snprintf(y, sizeof y,
                 "library: x\ngaits:\n  - name: w\n    type: walking\n    alpha: 0.4\n"
                 "    F_w: 100\n    %s: %s\n",
                 keys[k].key, keys[k].bad);
        assert_int_equal(dsg_library_load_data(y, strlen(y), "bad.yaml", &cfg, err, sizeof err),
                         -1);
        snprintf(want, sizeof want, "bad.yaml:7: key 'gaits[0].%s'", keys[k].key);
        if (!strstr(err, want))
            fail_msg("given %s: \"%s\" lacks \"%s\"", keys[k].key, err, want);
    }
}

/* A gait's own robot needs physical parameters to start from. */
static void test_own_robot_needs_physical_parameters(void **state)
{
    (void)state;
    const char *m = "library: x\nmodel: { J: [1, 0, 0, 1], K: [100, 0, 0, 100], G: [0, 0, 0, 0] }\n"
                    "gaits:\n  - { name: w, type: free, alpha: 0.4, leg_mass: 3 }\n";
    dsg_config cfg;
    char err[512] = "";
    assert_int_equal(dsg_library_load_data(m, strlen(m), "bad.yaml", &cfg, err, sizeof err), -1);
    assert_non_null(strstr(err, "bad.yaml:4: key 'gaits[0].leg_mass'"));
}

typedef struct {
    const char *yaml;
    const char *key; /* the key the message must name */
    int line;        /* the line it must name */
} bad_case;

static void test_invalid_configs(void **state)
{
    (void)state;
    static const bad_case cases[] = {
        /* unknown key */
        {"library: x\ngaits:\n  - { name: w, type: walking, alpha: 0.4, F_w: 100, colour: red }\n",
         "gaits[0].colour", 3},
        {"library: x\nmodel: { leg_mas: 3 }\ngaits:\n  - { name: w, type: free, alpha: 0.4 }\n",
         "model.leg_mas", 2},
        /* wrong type */
        {"library: x\ngaits:\n  - { name: w, type: walking, alpha: big, F_w: 100 }\n",
         "gaits[0].alpha", 3},
        {"library: x\nocp: { intervals: 1.5 }\ngaits:\n  - { name: w, type: free, alpha: 0.4 }\n",
         "ocp.intervals", 2},
        {"library: x\nocp: { coarse_intervals: 1 }\ngaits:\n  - { name: w, type: free, alpha: 0.4 "
         "}\n",
         "ocp.coarse_intervals", 2},
        {"library: x\ngaits:\n  - { name: w, type: hopping, alpha: 0.4 }\n", "gaits[0].type", 3},
        /* missing required keys */
        {"library: x\ngaits:\n  - { name: w, type: walking, F_w: 100 }\n", "gaits[0].alpha", 3},
        {"gaits:\n  - { name: w, type: free, alpha: 0.4 }\n", "library", 1},
        {"library: x\ngaits:\n  - { name: w, type: walking, alpha: 0.4 }\n", "gaits[0].F_w", 3},
        {"library: x\ngaits:\n  - name: j\n    type: jogging\n    alpha: 0.4\n    gamma: 5e4\n",
         "gaits[0].delta", 3},
        /* physically impossible values */
        {"library: x\nmodel:\n  leg_mass: -1\ngaits:\n  - { name: w, type: free, alpha: 0.4 }\n",
         "model.leg_mass", 3},
        {"library: x\nmodel:\n  leg_length: 0\ngaits:\n  - { name: w, type: free, alpha: 0.4 }\n",
         "model.leg_length", 3},
        {"library: x\ngaits:\n  - { name: w, type: walking, alpha: 1.6, F_w: 100 }\n",
         "gaits[0].alpha", 3},
        {"library: x\ngaits:\n  - { name: w, type: walking, alpha: -0.1, F_w: 100 }\n",
         "gaits[0].alpha", 3},
        {"library: x\ngaits:\n  - name: j\n    type: jogging\n    alpha: 0.4\n    delta: 1.5\n"
         "    gamma: 5e4\n",
         "gaits[0].delta", 6},
        {"library: x\ngaits:\n  - name: j\n    type: jogging\n    alpha: 0.4\n    delta: 0\n"
         "    gamma: 5e4\n",
         "gaits[0].delta", 6},
        /* a jogging gait matching a gait that does not exist */
        {"library: x\ngaits:\n  - { name: w, type: walking, alpha: 0.4, F_w: 100 }\n"
         "  - name: j\n    type: jogging\n    alpha: 0.4\n    delta: 0.3\n"
         "    match_area: walk_F999\n",
         "gaits[1].match_area", 8},
        /* duplicate names, bad matrices */
        {"library: x\ngaits:\n  - { name: w, type: free, alpha: 0.4 }\n"
         "  - { name: w, type: free, alpha: 0.3 }\n",
         "gaits[1].name", 4},
        {"library: x\nmodel: { J: [1, 0, 0, -1], K: [1, 0, 0, 1], G: [0, 0, 0, 0] }\n"
         "gaits:\n  - { name: w, type: free, alpha: 0.4 }\n",
         "model.J", 2},
        {"library: x\nocp: { smoothing: [ { sigma_v: 0.1, sigma_f: -1 } ] }\n"
         "gaits:\n  - { name: w, type: free, alpha: 0.4 }\n",
         "ocp.smoothing[0].sigma_f", 2},
        /* the resonance band */
        {"library: x\nanalysis:\n  resonance: { from: 1.2, to: 0.8 }\n"
         "gaits:\n  - { name: w, type: free, alpha: 0.4 }\n",
         "analysis.resonance.to", 3},
        {"library: x\nanalysis:\n  resonance: { points: -1 }\n"
         "gaits:\n  - { name: w, type: free, alpha: 0.4 }\n",
         "analysis.resonance.points", 3},
        {"library: x\nanalysis:\n  resonance: { points: 2.5 }\n"
         "gaits:\n  - { name: w, type: free, alpha: 0.4 }\n",
         "analysis.resonance.points", 3},
        {"library: x\nanalysis:\n  resonance: { from: 0 }\n"
         "gaits:\n  - { name: w, type: free, alpha: 0.4 }\n",
         "analysis.resonance.from", 3},
        {"library: x\nanalysis:\n  floquet: maybe\n"
         "gaits:\n  - { name: w, type: free, alpha: 0.4 }\n",
         "analysis.floquet", 3},
        /* the simulations */
        {"library: x\nsim:\n  integrator: rk4\ngaits:\n  - { name: w, type: free, alpha: 0.4 }\n",
         "sim.integrator", 3},
        {"library: x\nsim: { rtol: 0.1 }\ngaits:\n  - { name: w, type: free, alpha: 0.4 }\n",
         "sim.rtol", 2},
        {"library: x\nsim: { integrator: erk, order: 5 }\ngaits:\n  - { name: w, type: free, "
         "alpha: 0.4 }\n",
         "sim.order", 2},
        /* the animations */
        {"library: x\nanimation: { cycles: -1 }\ngaits:\n  - { name: w, type: free, alpha: 0.4 }\n",
         "animation.cycles", 2},
        {"library: x\nanimation: { cycles: 1.5 }\ngaits:\n  - { name: w, type: free, alpha: 0.4 "
         "}\n",
         "animation.cycles", 2},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        dsg_config cfg;
        char err[512] = "";
        int st = dsg_library_load_data(cases[i].yaml, strlen(cases[i].yaml), "bad.yaml", &cfg, err,
                                       sizeof err);
        if (st != -1)
            fail_msg("case %zu loaded, expected an error naming %s", i, cases[i].key);
        char want[200];
        snprintf(want, sizeof want, "bad.yaml:%d: key '%s'", cases[i].line, cases[i].key);
        if (!strstr(err, want))
            fail_msg("case %zu: message \"%s\" does not start with \"%s\"", i, err, want);
    }
}

typedef struct {
    const char *yaml, *key;
    int line;
    const char *reason; /* a part of the message */
} said_case;

static void expect_said(const said_case *cases, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        dsg_config cfg;
        char err[512] = "", want[200];
        int st = dsg_library_load_data(cases[i].yaml, strlen(cases[i].yaml), "bad.yaml", &cfg, err,
                                       sizeof err);
        if (st != -1)
            fail_msg("case %zu loaded, expected an error naming %s", i, cases[i].key);
        snprintf(want, sizeof want, "bad.yaml:%d: key '%s'", cases[i].line, cases[i].key);
        if (!strstr(err, want) || !strstr(err, cases[i].reason))
            fail_msg("case %zu: message \"%s\" is not \"%s: ...%s...\"", i, err, want,
                     cases[i].reason);
    }
}

/* The Levenshtein distances of the textbook pairs (kitten/sitting: two substitutions and an
 * insertion). */
static void test_edit_distance(void **state)
{
    (void)state;
    assert_int_equal(dsg_cfg_edit_distance("kitten", "sitting"), 3);
    assert_int_equal(dsg_cfg_edit_distance("flaw", "lawn"), 2);
    assert_int_equal(dsg_cfg_edit_distance("", "abc"), 3);
    assert_int_equal(dsg_cfg_edit_distance("leg_stifness", "leg_stiffness"), 1);
    assert_int_equal(dsg_cfg_edit_distance("F_W", "F_w"), 0); /* case does not count */
}

/* libcyaml's reasons in our words: the allowed values, the nearest key, the shape wanted. */
static void test_parser_errors_in_our_words(void **state)
{
    (void)state;
    static const said_case cases[] = {
        /* an enum typo: the allowed values, and the nearest one */
        {"library: x\ngaits:\n  - { name: w, type: running, alpha: 0.4, F_w: 100 }\n",
         "gaits[0].type", 3, "'running' is not one of walking, jogging, free"},
        {"library: x\ngaits:\n  - { name: w, type: joging, alpha: 0.4, F_w: 100 }\n",
         "gaits[0].type", 3, "did you mean `jogging`?"},
        {"library: x\nocp: { hessian: exakt }\ngaits:\n  - { name: w, type: free, alpha: 0.4 }\n",
         "ocp.hessian", 2, "not one of exact, limited-memory; did you mean `exact`?"},
        /* a sweep given a scalar */
        {"library: x\ngaits:\n  - name: w\n    type: walking\n    alpha: 0.4\n"
         "    sweep: { F_w: 100 }\n",
         "gaits[0].sweep.F_w", 6,
         "expected a list of values, got a single value: write `F_w: [100]`"},
        /* misspelt keys: the nearest key allowed at that place */
        {"library: x\nmodel: { leg_stifness: 3 }\ngaits:\n  - { name: w, type: free, alpha: 0.4 "
         "}\n",
         "model.leg_stifness", 2, "unknown key 'leg_stifness'; did you mean `leg_stiffness`?"},
        {"library: x\ngaits:\n  - { name: w, type: walking, alpha: 0.4, Fw: 100 }\n", "gaits[0].Fw",
         3, "did you mean `F_w`?"},
        {"library: x\nocp: { perod_max: 3 }\ngaits:\n  - { name: w, type: free, alpha: 0.4 }\n",
         "ocp.perod_max", 2, "did you mean `period_max`?"},
        {"library: x\nanimaton: { cycles: 1 }\ngaits:\n  - { name: w, type: free, alpha: 0.4 }\n",
         "animaton", 2, "did you mean `animation`?"},
        /* three edits away: no guess, the keys of the place instead */
        {"library: x\nsim: { rtolerance: 1e-6 }\ngaits:\n  - { name: w, type: free, alpha: 0.4 }\n",
         "sim.rtolerance", 2, "unknown key 'rtolerance'; the keys here are integrator, rtol"},
        /* other shapes and types */
        {"library: x\nmodel: 3\ngaits:\n  - { name: w, type: free, alpha: 0.4 }\n", "model", 2,
         "expected a mapping of keys"},
        {"library: x\ngaits:\n  - { name: w, type: walking, alpha: wide, F_w: 100 }\n",
         "gaits[0].alpha", 3, "'wide' is not a number"},
        {"library: x\ngaits:\n  - { name: w, type: walking, F_w: 100 }\n", "gaits[0].alpha", 3,
         "missing: this place needs `alpha`"},
        /* lists of the wrong length name the list */
        {"library: x\nmodel: { J: [1, 2] }\ngaits:\n  - { name: w, type: free, alpha: 0.4 }\n",
         "model.J", 2, "has 2 entries; it needs at least 4"},
        {"library: x\ngaits: []\n", "gaits", 2, "has 0 entries; it needs at least 1"},
        {"library: x\ngaits:\n  - { name: \"\", type: free, alpha: 0.4 }\n", "gaits[0].name", 3,
         "is too short: at least 1 character"},
    };
    expect_said(cases, sizeof cases / sizeof cases[0]);
}

/* Gait names whose files would be another gait's, the library's, or outside DIR. */
static void test_colliding_names_refused(void **state)
{
    (void)state;
    static const said_case cases[] = {
        {"library: x\ngaits:\n  - { name: a, type: free, alpha: 0.4 }\n"
         "  - { name: summary, type: free, alpha: 0.4 }\n",
         "gaits[1].name", 4, "summary.csv is one of the library's"},
        {"library: x\ngaits:\n  - { name: contact_forces, type: free, alpha: 0.4 }\n",
         "gaits[0].name", 3, "contact_forces.csv"},
        {"library: x\ngaits:\n  - { name: w, type: free, alpha: 0.4 }\n"
         "  - { name: w_track, type: free, alpha: 0.4 }\n",
         "gaits[1].name", 4, "w_track.csv is also a file of gait 'w'"},
        {"library: x\ngaits:\n  - { name: w, type: walking, alpha: 0.4, F_w: 100, sweep: { F_w: "
         "[90, 110] } }\n  - { name: sweep_w, type: free, alpha: 0.4 }\n",
         "gaits[1].name", 4, "sweep_w.csv is one of the library's"},
        {"library: \"..\"\ngaits:\n  - { name: w, type: free, alpha: 0.4 }\n", "library", 1,
         "not first"},
        {"library: x\ngaits:\n  - { name: .hidden, type: free, alpha: 0.4 }\n", "gaits[0].name", 3,
         "not first"},
    };
    expect_said(cases, sizeof cases / sizeof cases[0]);
}

/* Messages that name the key and line at fault, and say what is wrong with it. */
static void test_messages_name_the_cause(void **state)
{
    (void)state;
    static const said_case cases[] = {
        {"library: x\ngaits:\n  - name: w\n    type: walking\n    alpha: 0.4\n    F_w: 100\n"
         "    alpha: 0.3\n",
         "gaits[0].alpha", 7, "given twice (first on line 5)"},
        {"library: x\ngaits:\n  - { name: j, type: jogging, alpha: 0.4, delta: 0.3, match_area: j "
         "}\n",
         "gaits[0].match_area", 3, "this gait itself"},
        {"library: x\ngaits:\n  - { name: j, type: jogging, alpha: 0.4, delta: 0.3, match_area: k "
         "}\n  - { name: k, type: jogging, alpha: 0.4, delta: 0.3, match_area: j }\n",
         "gaits[0].match_area", 3, "matches another gait's area itself"},
        {"library: x\ngaits:\n  - { name: \"walk\\u0000x\", type: free, alpha: 0.4 }\n",
         "gaits[0].name", 3, "NUL"},
        {"library: x\ngaits:\n  - { name: f, type: free, alpha: 0.4, delta: 0.3 }\n",
         "gaits[0].delta", 3, "a free gait has no contact"},
        {"library: x\ngaits:\n  - { name: j, type: jogging, alpha: 0.4, delta: 1.0, gamma: 1e5 }\n",
         "gaits[0].delta", 3, "delta < 1"},
    };
    expect_said(cases, sizeof cases / sizeof cases[0]);
}

/* ocp.u_max is refused with a message naming its successor, actuation.u_max (SPEC 10.1);
 * the actuation keys are checked where they are written. */
static void test_actuation_keys_refused(void **state)
{
    (void)state;
    static const said_case cases[] = {
        {"library: x\nocp:\n  intervals: 40\n  u_max: 200\ngaits:\n"
         "  - { name: f, type: free, alpha: 0.4 }\n",
         "ocp.u_max", 4, "actuation.u_max"},
        {"library: x\nactuation: { type: hip, u_max: -1 }\ngaits:\n"
         "  - { name: f, type: free, alpha: 0.4 }\n",
         "actuation.u_max", 2, "must lie in"},
        {"library: x\nactuation:\n  motor: { torque_constant: 0, resistance: 1 }\ngaits:\n"
         "  - { name: f, type: free, alpha: 0.4 }\n",
         "actuation.motor.torque_constant", 3, "must lie in"},
        {"library: x\nocp:\n  objective: electrical\ngaits:\n"
         "  - { name: f, type: free, alpha: 0.4 }\n",
         "ocp.objective", 3, "needs actuation.motor"},
    };
    expect_said(cases, sizeof cases / sizeof cases[0]);
}

/* The library's actuation, a gait's own type and u_max over it. */
static void test_actuation_per_gait(void **state)
{
    (void)state;
    static const char yaml[] =
        "library: x\nactuation: { type: hip, u_max: 30 }\ngaits:\n"
        "  - { name: a, type: free, alpha: 0.4 }\n"
        "  - { name: b, type: free, alpha: 0.4, actuation: legs, u_max: 7 }\n"
        "  - { name: c, type: free, alpha: 0.4, sweep: { u_max: [5, 6] } }\n";
    dsg_config cfg;
    char err[512];
    assert_int_equal(dsg_config_load_data(yaml, strlen(yaml), "t", &cfg, err, sizeof err), 0);
    assert_int_equal(cfg.n_gaits, 4);
    assert_int_equal(cfg.gaits[0].actuation.type, DYN_ACT_HIP);
    assert_true(cfg.gaits[0].actuation.u_max == 30.0 && cfg.gaits[0].u_max == 30.0);
    assert_int_equal(cfg.gaits[1].actuation.type, DYN_ACT_LEGS);
    assert_true(cfg.gaits[1].actuation.u_max == 7.0 && cfg.gaits[1].u_max == 7.0);
    assert_int_equal(cfg.gaits[3].actuation.type, DYN_ACT_HIP);
    assert_true(cfg.gaits[3].actuation.u_max == 6.0);
    dsg_config_free(&cfg);
}

/* A scalar alias stands for its anchor's value. */
static void test_scalar_alias_loads(void **state)
{
    (void)state;
    const char *yaml = "library: x\ngaits:\n  - { name: w, type: walking, alpha: &a 0.35, F_w: "
                       "100 }\n  - { name: v, type: walking, alpha: *a, F_w: 120 }\n";
    dsg_config cfg;
    char err[512] = "";
    if (dsg_library_load_data(yaml, strlen(yaml), "alias.yaml", &cfg, err, sizeof err))
        fail_msg("%s", err);
    assert_int_equal(cfg.n_gaits, 2);
    assert_true(cfg.gaits[1].contact.alpha == 0.35);
    dsg_config_free(&cfg);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_partner_with_the_same_sweep_pairs_value_by_value),
        cmocka_unit_test(test_partner_without_a_sweep_inherits_it),
        cmocka_unit_test(test_partner_with_another_sweep_refused),
        cmocka_unit_test(test_two_key_sweep_is_their_product),
        cmocka_unit_test(test_robot_sweep_models),
        cmocka_unit_test(test_robot_sweep_pairing),
        cmocka_unit_test(test_robot_sweep_invalid),
        cmocka_unit_test(test_own_robot_needs_physical_parameters),
        cmocka_unit_test(test_invalid_configs),
        cmocka_unit_test(test_colliding_names_refused),
        cmocka_unit_test(test_messages_name_the_cause),
        cmocka_unit_test(test_edit_distance),
        cmocka_unit_test(test_parser_errors_in_our_words),
        cmocka_unit_test(test_scalar_alias_loads),
        cmocka_unit_test(test_actuation_keys_refused),
        cmocka_unit_test(test_actuation_per_gait),
    };
    const struct CMUnitTest builtin[] = {
        cmocka_unit_test(test_builtin_library_is_the_papers_six_gaits),
        cmocka_unit_test(test_builtin_jogs_match_their_walks_area),
        cmocka_unit_test(test_builtin_model_is_spec2_nominal),
    };
    int failed =
        cmocka_run_group_tests_name("built-in library", builtin, builtin_setup, builtin_teardown);
    return failed + cmocka_run_group_tests_name("others", tests, NULL, NULL);
}
