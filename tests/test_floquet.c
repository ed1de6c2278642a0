/* Floquet multipliers (SPEC 9.3): the free gait's open loop against exp(lambda T), the
 * monodromy by sensitivities against central finite differences of one period (and the
 * saltation matrices that make them agree), the trivial multiplier of the autonomous
 * loops, and the saltation formula on a field with a jump. */
#include <complex.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "dsg_config.h"
#include "dsg_floquet.h"
#include "dsg_freq.h"
#include "dsg_optimise.h"

/* One gait solved, simulated and its three orbits found. */
typedef struct {
    int gi;
    dsg_config cfg;
    dsg_row row;
    ocp_result opt;
    dsg_floquet fl;
} gait;

/* Gait gi of yaml, solved; its plant's contact force scaled by force_scale (1: the design
 * plant) for the orbits. */
static gait *gait_load_on(const char *yaml, int gi, double force_scale)
{
    gait *g = calloc(1, sizeof *g);
    if (g)
        g->gi = gi;
    char err[512];
    if (!g || dsg_config_load_data(yaml, strlen(yaml), "test", &g->cfg, err, sizeof err) ||
        dsg_analyze_gait(&g->cfg, gi, &g->row)) {
        free(g);
        return NULL;
    }
    ocp_problem prob = dsg_ocp_problem(&g->cfg, gi, &g->row);
    if (ocp_solve(&prob, &g->cfg.ocp, NULL, &g->opt, err, sizeof err) ||
        strcmp(g->opt.status_text, "ok") != 0)
        return NULL;
    dsg_job job = dsg_job_of(&g->cfg, gi);
    dsg_natural_gait(&job, &g->row);
    dyn_contact *ct = &g->cfg.gaits[gi].contact;
    if (force_scale != 1.0 && dyn_contact_walking(ct->alpha, force_scale * ct->F_max, ct->gamma,
                                                  ct->leg_length, ct, err, sizeof err))
        return NULL;
    if (dsg_floquet_gait(&job, &g->opt, &g->row, &g->fl))
        return NULL;
    for (int k = 0; k < DSG_FLOQUET_CYCLES; k++) {
        const dyn_floquet *c = &g->fl.cycle[k];
        printf("           %-5s T %.9f residual %.1e (%d Newton), |mu|max %.6f:",
               dsg_floquet_cycle_names[k], c->T, c->residual, c->newton_iterations, c->max_modulus);
        for (int j = 0; j < c->n; j++)
            printf(" %s%.6f%+.6fi", j == c->trivial ? "*" : "", c->re[j], c->im[j]);
        printf("\n");
    }
    return g;
}

static gait *gait_load(const char *yaml, int gi)
{
    return gait_load_on(yaml, gi, 1.0);
}

static void gait_free(gait *g)
{
    dsg_floquet_free(&g->fl);
    ocp_result_free(&g->opt);
    dsg_config_free(&g->cfg);
    free(g);
}

static const char free_yaml[] = "library: t\ngaits:\n  - { name: free, type: free, alpha: 0.4 }\n";
static const char walk_yaml[] =
    "library: t\ngaits:\n  - { name: walk, type: walking, alpha: 0.4, F_w: 100 }\n";
static const char walk_heavy_yaml[] =
    "library: t\ngaits:\n  - { name: walk, type: walking, alpha: 0.4, F_w: 150 }\n";
static const char jog_yaml[] = "library: t\ngaits:\n"
                               "  - { name: walk, type: walking, alpha: 0.4, F_w: 100 }\n"
                               "  - { name: jog, type: jogging, alpha: 0.4, delta: 0.3, "
                               "match_area: walk }\n";

static int setup_free(void **state)
{
    return (*state = gait_load(free_yaml, 0)) ? 0 : -1;
}

static int setup_walk(void **state)
{
    return (*state = gait_load(walk_yaml, 0)) ? 0 : -1;
}

/* Walking on a plant whose contact force is 20 % above the design's (the mismatch
 * scenario's): the orbits turn away from the contact boundary. */
static int setup_walk_stronger(void **state)
{
    return (*state = gait_load_on(walk_yaml, 0, 1.2)) ? 0 : -1;
}

static int setup_walk_heavy(void **state)
{
    return (*state = gait_load(walk_heavy_yaml, 0)) ? 0 : -1;
}

static int setup_jog(void **state)
{
    return (*state = gait_load(jog_yaml, 1)) ? 0 : -1;
}

static int teardown(void **state)
{
    gait_free(*state);
    return 0;
}

/* Largest |A - B| over the largest |B|. */
static double rel_diff(int n, const double *A, const double *B)
{
    double d = 0.0, s = 0.0;
    for (int k = 0; k < n * n; k++) {
        d = fmax(d, fabs(A[k] - B[k]));
        s = fmax(s, fabs(B[k]));
    }
    return d / s;
}

enum { NX2 = DYN_SIM_NX * DYN_SIM_NX };
static const double FD_STEP = 1e-5;
/* rad: an orbit turning closer than this to a kink grazes it, and is compared to
 * FD_AGREE_GRAZING (still a hundred times below the error without saltation). */
static const double GRAZING_MARGIN = 1e-4, FD_AGREE_GRAZING = 1e-4;
static const double FD_AGREE = 1e-5; /* largest relative difference of the two monodromies */

/* One period from x: the state at its end, and on which side of the contact and saturation
 * boundaries each turning point of leg 1 lies, as bits (the legs swap on the orbit: leg
 * 2's turns are leg 1's half a period on). Returns the number of turns, or -1. */
static int period_sides(const dyn_sim_setup *s, const double *x, double T, double *x_end,
                        unsigned long *sides, double *margin)
{
    dyn_sim_setup c = *s;
    const dyn_contact *ct = s->contact;
    int n = 4 + s->n_ctrl;
    memcpy(c.ctrl_x0, x + 4, (size_t)s->n_ctrl * sizeof *x);
    dyn_sim_log log = {0};
    dyn_sim_stats st;
    char err[200];
    int turns = -1;
    *sides = 0;
    if (dyn_simulate(&c, x, T, &log, &st, err, sizeof err) == 0 && st.status == DYN_SIM_OK) {
        memcpy(x_end, st.x_end, 4 * sizeof *x_end);
        memcpy(x_end + 4, st.xc_end, (size_t)(n - 4) * sizeof *x_end);
        turns = log.n_turns;
        if (margin)
            for (int j = 0; ct->type != DYN_GAIT_FREE && j < log.n_turns; j++) {
                *margin = fmin(*margin, fabs(fabs(log.turn_q1[j]) - ct->x_contact));
                if (ct->x_sat > 0.0)
                    *margin = fmin(*margin, fabs(fabs(log.turn_q1[j]) - ct->x_sat));
            }
        for (int j = 0; ct->type != DYN_GAIT_FREE && j < log.n_turns && j < 16; j++) {
            double a = fabs(log.turn_q1[j]);
            *sides |= (unsigned long)(a < ct->x_contact) << (2 * j);
            *sides |= (unsigned long)(ct->x_sat > 0.0 && a < ct->x_sat) << (2 * j + 1);
        }
    }
    dyn_sim_log_free(&log);
    return turns;
}

/* The point of cycle k where the comparison starts: an autonomous loop's orbit point is on
 * the section q1 = q2, which the perturbed runs cross right at their start and end, one
 * side or the other (the differences agree only to 1e-6 there); an eighth of the period
 * on, no root function is near zero. The open loop starts there already. */
static void base_point(const gait *g, int k, double *x)
{
    const dyn_floquet *c = &g->fl.cycle[k];
    memcpy(x, c->x0, (size_t)c->n * sizeof *x);
    unsigned long sides;
    if (k != DSG_FLOQUET_FF)
        assert_true(period_sides(&g->fl.setup[k], c->x0, c->T / 8.0, x, &sides, NULL) >= 0);
}

/* The monodromy of cycle k by central differences of one period (the simulator at rtol
 * 1e-12), with the largest step 1e-5 / 10^j at which the 2 n perturbed periods all turn on
 * the same sides of the kinks: a walking orbit turns within 1e-5 rad of the contact
 * boundary (delta = 1 puts it at the swing's extreme), and a difference that straddles it
 * (one side turning in contact, the other beyond the boundary) measures neither side's
 * derivative. Returns the step (0: no step keeps the sides). */
static double monodromy_fd(const gait *g, int k, double *M_fd)
{
    const dyn_floquet *c = &g->fl.cycle[k];
    double x0[DYN_SIM_NX];
    base_point(g, k, x0);
    dyn_sim_setup fd = g->fl.setup[k];
    fd.rtol = 1e-13;
    fd.atol = 1e-15;
    int n = c->n;
    double h = FD_STEP;
    for (int shrink = 0; shrink < 5; shrink++, h *= 0.1) {
        int same = 1, turns = 0;
        unsigned long sides = 0;
        for (int j = 0; j < n && same; j++) {
            double xp[DYN_SIM_NX], xm[DYN_SIM_NX], ep[DYN_SIM_NX] = {0}, em[DYN_SIM_NX] = {0};
            memcpy(xp, x0, (size_t)n * sizeof *xp);
            memcpy(xm, x0, (size_t)n * sizeof *xm);
            double d = h * (1.0 + fabs(x0[j]));
            xp[j] += d;
            xm[j] -= d;
            unsigned long sp, sm;
            int tp = period_sides(&fd, xp, c->T, ep, &sp, NULL),
                tm = period_sides(&fd, xm, c->T, em, &sm, NULL);
            if (j == 0) {
                turns = tp;
                sides = sp;
            }
            same = tp >= 0 && tp == turns && tm == turns && sp == sides && sm == sides;
            for (int r = 0; r < n; r++)
                M_fd[r * n + j] = (ep[r] - em[r]) / (2.0 * d);
        }
        if (same)
            return h;
    }
    return 0.0;
}

/* Sensitivities with or without the saltation matrices. */
static void monodromy_sens(const gait *g, int k, int saltation, double *M)
{
    char err[256];
    dyn_monodromy_options o = g->fl.options[k]; /* the run's own */
    o.saltation = saltation;
    dyn_sim_stats st;
    double x0[DYN_SIM_NX];
    base_point(g, k, x0);
    assert_int_equal(
        dyn_monodromy(&g->fl.setup[k], x0, g->fl.cycle[k].T, &o, M, NULL, &st, err, sizeof err), 0);
}

enum { ALL_CYCLES = 7u, FORCED_AND_TRACKED = 1u << DSG_FLOQUET_FF | 1u << DSG_FLOQUET_TRACK };

/* Sensitivities with saltation against central differences of the whole monodromy, on the
 * cycles in the bit set; returns how many were compared. */
static int sensitivities_match_fd(const gait *g, unsigned cycles)
{
    int compared = 0;
    for (int k = 0; k < DSG_FLOQUET_CYCLES; k++) {
        if (!(cycles & 1u << k))
            continue;
        const dyn_floquet *c = &g->fl.cycle[k];
        double M_fd[NX2], M_no[NX2], M[NX2];
        double h = monodromy_fd(g, k, M_fd), margin = INFINITY, x_end[DYN_SIM_NX];
        unsigned long sides;
        period_sides(&g->fl.setup[k], c->x0, c->T, x_end, &sides, &margin);
        monodromy_sens(g, k, 1, M);
        monodromy_sens(g, k, 0, M_no);
        double d = rel_diff(c->n, M, M_fd), d0 = rel_diff(c->n, M_no, M_fd);
        printf("           %-5s vs FD (step %.0e) %.2e, without saltation %.2e (turning %.1e rad "
               "from a kink)\n",
               dsg_floquet_cycle_names[k], h, d, d0, margin);
        assert_true(h > 0.0);
        /* An orbit that grazes a kink has an event time with unbounded second derivative
         * there: central differences are only good to about h / margin. Its clear-margin
         * twin is test_stronger_contact_sensitivities_match_fd. */
        assert_true(d < (margin >= GRAZING_MARGIN ? FD_AGREE : FD_AGREE_GRAZING));
        compared++;
    }
    return compared;
}

/* The same cycle without the saltation matrices: the jump of the field is lost. */
static void saltation_needed(const gait *g, int k)
{
    double M_fd[NX2], M_no[NX2];
    assert_true(monodromy_fd(g, k, M_fd) > 0.0);
    monodromy_sens(g, k, 0, M_no);
    double d0 = rel_diff(g->fl.cycle[k].n, M_no, M_fd);
    printf("           %-5s without saltation: %.2e from FD\n", dsg_floquet_cycle_names[k], d0);
    assert_true(d0 > 10.0 * FD_AGREE);
}

static void test_free_sensitivities_match_fd(void **state)
{
    assert_int_equal(sensitivities_match_fd(*state, ALL_CYCLES), 3);
}

static void test_walking_sensitivities_match_fd(void **state)
{
    assert_int_equal(sensitivities_match_fd(*state, ALL_CYCLES), 3);
}

/* Walking: the contact switch at q_i' = 0 makes the field jump (the natural oscillation
 * turns 0.03 rad inside the contact boundary, the tracked gait just inside it). */
static void test_walking_needs_saltation(void **state)
{
    saltation_needed(*state, DSG_FLOQUET_NL);
    saltation_needed(*state, DSG_FLOQUET_TRACK);
}

/* The same walking gait and controller on a plant whose contact force is 20 % stronger:
 * the orbits turn 1e-3 to 1e-2 rad from the contact boundary, so the comparison holds at
 * the full step too. */
static void test_stronger_contact_sensitivities_match_fd(void **state)
{
    assert_int_equal(sensitivities_match_fd(*state, ALL_CYCLES), 3);
    saltation_needed(*state, DSG_FLOQUET_TRACK);
}

/* A natural loop's orbit closes as a row requires (to 1e-6 of its largest state), its
 * trivial multiplier 1. */
static void natural_orbit_closes(const dyn_floquet *c)
{
    double size = 0.0;
    for (int j = 0; j < 4; j++)
        size = fmax(size, fabs(c->x0[j]));
    printf("           nl    residual %.1e of its largest state after %d Newton steps, trivial "
           "multiplier %.10f\n",
           c->residual / size, c->newton_iterations, c->re[c->trivial]);
    assert_int_equal(c->status, DYN_SIM_OK);
    assert_true(c->residual < 1e-6 * size);
    assert_true(hypot(c->re[c->trivial] - 1.0, c->im[c->trivial]) < 1e-6);
}

static void test_stronger_contact_natural_orbit_closes(void **state)
{
    const gait *g = *state;
    natural_orbit_closes(&g->fl.cycle[DSG_FLOQUET_NL]);
}

/* The natural loop of walking with F_w 150 N held at a gain 10 % below its own: the orbit
 * lies far from where the adaptive loop leaves it along the nearly neutral amplitude
 * (0.995 a cycle). Newton on the Poincare map, its steps accepted by the natural
 * monotonicity test, closes it; on the period map with a phase condition, or accepting
 * only steps that lower the residual, it stalls at 1e-4. */
static void test_natural_orbit_closes_far_from_its_start(void **state)
{
    const gait *g = *state;
    const dsg_gait *gg = &g->cfg.gaits[g->gi];
    dyn_natural_fb fb;
    double x[DYN_SIM_NX] = {0};
    assert_int_equal(
        dyn_natural_steady(&gg->model, &gg->contact, g->row.mode_ql, g->row.omega_ql, NULL, &fb, x),
        DYN_SIM_OK);
    fb.kappa = fb.kappa_i = 0.9 * fb.kappa;
    dyn_sim_setup s = g->fl.setup[DSG_FLOQUET_NL];
    s.feedback_ctx = &fb;
    dyn_floquet c;
    char err[256];
    assert_int_equal(dyn_floquet_orbit(&s, x, g->fl.cycle[DSG_FLOQUET_NL].T, 1, NULL,
                                       &g->fl.options[DSG_FLOQUET_NL], &c, err, sizeof err),
                     0);
    natural_orbit_closes(&c);
}

/* The natural loop adapting, its integral part after each turning point recorded. */
typedef struct {
    dyn_natural_fb fb;
    double kappa_i[2]; /* after the last two turns */
    int turns;
} adapting;

static void adapting_u(void *ctx, double t, const double x[4], const double *xc, double u[2],
                       double du[2][4], double *du_c)
{
    dyn_natural_feedback(&((adapting *)ctx)->fb, t, x, xc, u, du, du_c);
}

static double adapting_root(void *ctx, const double x[4], const double *xc)
{
    return dyn_natural_root(&((adapting *)ctx)->fb, x, xc);
}

static void adapting_turn(void *ctx, double t, const double x[4], const double *xc, int dir)
{
    adapting *a = ctx;
    dyn_natural_turn(&a->fb, t, x, xc, dir);
    a->kappa_i[a->turns++ % 2] = a->fb.kappa_i;
}

/* The adapting loop of a gait (for continuing from its steady state). */
static dyn_sim_setup adapting_loop(const dsg_gait *gg, adapting *a)
{
    return (dyn_sim_setup){.model = &gg->model,
                           .contact = &gg->contact,
                           .feedback = adapting_u,
                           .feedback_ctx = a,
                           .ctrl_root = adapting_root,
                           .on_ctrl_root = adapting_turn,
                           .rtol = 1e-10,
                           .atol = 1e-12,
                           .max_events = 100000};
}

/* From the natural loop's steady state (its held gain in *held), adapting on for `seconds`:
 * the mean of the integral part over the last two turns, and the turns in *turns. */
static double adapt_on(const gait *g, double seconds, double *held, int *turns)
{
    const dsg_gait *gg = &g->cfg.gaits[g->gi];
    adapting a = {0};
    double x[DYN_SIM_NX] = {0};
    assert_int_equal(dyn_natural_steady(&gg->model, &gg->contact, g->row.mode_ql, g->row.omega_ql,
                                        NULL, &a.fb, x),
                     DYN_SIM_OK);
    *held = a.fb.kappa;
    dyn_sim_setup s = adapting_loop(gg, &a);
    dyn_sim_stats st;
    char err[200];
    assert_int_equal(dyn_simulate(&s, x, seconds, NULL, &st, err, sizeof err), 0);
    free(a.fb.turn_eta);
    assert_int_equal(st.status, DYN_SIM_OK);
    printf("           held gain %.9e, adapting %.0f s: %.9e and %.9e after the last two turns\n",
           *held, seconds, a.kappa_i[0], a.kappa_i[1]);
    *turns = a.turns;
    return 0.5 * (a.kappa_i[0] + a.kappa_i[1]);
}

/* The natural loop's gain is held at the mean its adaptive loop applies over a cycle: a
 * walking orbit's two half-swings differ, the turning points' errors alternate in sign and
 * the integral part with them. Adapting again from the steady state for 16 s, the integral
 * part averages the held gain over its last two turns (to 1e-3 of it; the value after the
 * last turn, held before, is 2 % off on walk_F100). */
static void test_natural_gain_held_at_its_cycle_mean(void **state)
{
    double held;
    int turns;
    double mean = adapt_on(*state, 16.0, &held, &turns);
    assert_true(turns > 40);
    assert_true(fabs(mean - held) < 1e-3 * held);
}

/* The natural loop's transient, integrated at a loose tolerance, leaves no trace in the
 * held gain: adapting on from the steady state at 1e-10 for another 60 s, the mean of the
 * integral part over the last two turns stands within 1e-8 of the held gain (that
 * tolerance's error left alone holds this gait's gain 4e-6 off). */
static void test_natural_gain_settles_to_its_limit(void **state)
{
    double held;
    int turns;
    double limit = adapt_on(*state, 60.0, &held, &turns);
    printf("           limit - held %.1e\n", limit - held);
    assert_true(turns > 150);
    assert_true(fabs(limit - held) < 1e-8);
}

static void test_jogging_sensitivities_match_fd(void **state)
{
    assert_int_equal(sensitivities_match_fd(*state, ALL_CYCLES), 3);
}

/* Jogging turns in flight (no jump at q_i' = 0); the tracked gait's feed-forward jumps
 * where the step meets its mirror (psi = k pi), a state-dependent surface. */
static void test_jogging_needs_saltation(void **state)
{
    saltation_needed(*state, DSG_FLOQUET_TRACK);
}

/* Along the flow an autonomous loop's monodromy maps f(x0) to itself. */
static void test_trivial_multiplier_is_one(void **state)
{
    const gait *g = *state;
    for (int k = DSG_FLOQUET_NL; k <= DSG_FLOQUET_TRACK; k++) {
        const dyn_floquet *c = &g->fl.cycle[k];
        assert_true(c->trivial >= 0);
        printf("           %-5s trivial multiplier %.10f%+.1ei (orbit residual %.1e)\n",
               dsg_floquet_cycle_names[k], c->re[c->trivial], c->im[c->trivial], c->residual);
        assert_true(hypot(c->re[c->trivial] - 1.0, c->im[c->trivial]) < 1e-6);
    }
}

/* A field that jumps across x1 = 0, constant on each side: the flow map from x1 < 0 over
 * a time T that crosses is x0 + (f- - f+) tau + f+ T with tau = -x1 / f-_1, whose
 * derivative (by central differences of that closed form) is the saltation matrix. */
static void test_saltation_matrix_of_a_jump(void **state)
{
    (void)state;
    const double fm[3] = {2.0, -1.0, 0.5}, fp[3] = {0.5, 3.0, -2.0}, grad[3] = {1.0, 0.0, 0.0};
    const double x0[3] = {-0.3, 0.2, 0.1}, T = 1.0;
    double S[9], worst = 0.0;
    dyn_saltation(3, fm, fp, grad, S);
    for (int k = 0; k < 3; k++) {
        double xe[2][3];
        for (int side = 0; side < 2; side++) {
            double x[3] = {x0[0], x0[1], x0[2]};
            x[k] += side ? 1e-6 : -1e-6;
            double tau = -x[0] / fm[0];
            for (int r = 0; r < 3; r++)
                xe[side][r] = x[r] + (fm[r] - fp[r]) * tau + fp[r] * T;
        }
        for (int r = 0; r < 3; r++)
            worst = fmax(worst, fabs((xe[1][r] - xe[0][r]) / 2e-6 - S[r * 3 + k]));
    }
    printf("           largest |S - d x(T) / d x0|: %.1e\n", worst);
    assert_true(worst < 1e-8);
}

/* Without contact the open loop is linear: its monodromy is exp(A T) whatever the torque,
 * with eigenvalues exp(lambda T), lambda = -mu/2 +- i sqrt(omega^2 - mu^2/4) for both
 * linear modes (omega_lin and omega_lin_inphase). */
static void test_free_open_loop_multipliers_are_exp_lambda_T(void **state)
{
    gait *g = *state;
    const dyn_floquet *c = &g->fl.cycle[DSG_FLOQUET_FF];
    double mu = g->cfg.model.mu, T = c->T;
    const double w[2] = {g->row.omega_lin, g->row.omega_inphase};
    double worst = 0.0;
    for (int m = 0; m < 2; m++) {
        for (int sgn = -1; sgn <= 1; sgn += 2) {
            double complex want =
                cexp((-0.5 * mu + sgn * I * sqrt(w[m] * w[m] - 0.25 * mu * mu)) * T);
            double best = INFINITY;
            for (int k = 0; k < c->n; k++)
                best = fmin(best, cabs(c->re[k] + I * c->im[k] - want));
            worst = fmax(worst, best);
        }
    }
    printf("           largest |multiplier - exp(lambda T)|: %.2e\n", worst);
    assert_true(worst < 1e-8);
}

/* The weak-spring robot (leg_stiffness 60, hip_stiffness 150, F_w 200, alpha 0.5) driven
 * by the anti-phase torque 80 sin(6 t) N m from rest: leg 1 sticks at a forward turning
 * point (SPEC 9.4, the Filippov mode held at q_1' = 0) and the drive releases it. */
typedef struct {
    double t_shift; /* s, the drive's time at the simulation's t = 0 */
} sliding_drive;

static void sliding_drive_u(void *ctx, double t, const double x[4], const double *xc, double u[2],
                            double du[2][4], double *du_c)
{
    (void)x;
    (void)xc;
    (void)du_c;
    const sliding_drive *d = ctx;
    u[0] = 80.0 * sin(6.0 * (t + d->t_shift));
    u[1] = -u[0];
    memset(du, 0, 8 * sizeof(double));
}

typedef struct {
    dyn_model m;
    dyn_contact c;
    sliding_drive drive;
    dyn_sim_setup s;
    double x0[4], T; /* from shortly before the first stuck interval to shortly after it */
    double t_in, t_out;
} sliding_case;

static void sliding_setup(sliding_case *k)
{
    dyn_physical p = dyn_physical_nominal();
    p.leg_stiffness = 60.0;
    p.hip_stiffness = 150.0;
    char err[200];
    assert_int_equal(dyn_model_from_physical(&p, &k->m, err, sizeof err), 0);
    assert_int_equal(dyn_contact_walking(0.5, 200.0, 20000.0, 1.0, &k->c, err, sizeof err), 0);
    k->drive.t_shift = 0.0;
    k->s = (dyn_sim_setup){.model = &k->m,
                           .contact = &k->c,
                           .feedback = sliding_drive_u,
                           .feedback_ctx = &k->drive,
                           .rtol = 1e-13,
                           .atol = 1e-15,
                           .max_events = 100000};
    dyn_sim_log log = {0};
    dyn_sim_stats st;
    const double rest[4] = {0.0, 0.0, 0.0, 0.0};
    assert_int_equal(dyn_simulate(&k->s, rest, 6.0, &log, &st, err, sizeof err), 0);
    assert_int_equal(st.status, DYN_SIM_OK);
    assert_true(log.n_stuck >= 3);
    k->t_in = log.stuck[1];
    k->t_out = log.stuck[2];
    dyn_sim_log_free(&log);
    /* From a twentieth of a second before the leg sticks (clear of its turning point) to as
     * long after it leaves the mode. */
    double t0 = k->t_in - 0.05;
    assert_true(t0 > 0.0);
    assert_int_equal(dyn_simulate(&k->s, rest, t0, NULL, &st, err, sizeof err), 0);
    memcpy(k->x0, st.x_end, sizeof k->x0);
    k->drive.t_shift = t0;
    k->T = k->t_out + 0.05 - t0;
}

/* Across a stuck interval: entering the sliding mode the saltation matrix, with the
 * Filippov field after the switch, zeroes the stuck leg's velocity sensitivity; leaving it
 * at c = 0 or 1 the field is continuous. Sensitivities against central differences of the
 * flow map (the perturbed runs stick and leave too, a little earlier or later). */
static void test_sliding_sensitivities_match_fd(void **state)
{
    (void)state;
    sliding_case k;
    sliding_setup(&k);
    double M[16], M_no[16], M_fd[16];
    char err[256];
    dyn_sim_stats st;
    dyn_monodromy_options o = dyn_monodromy_options_default();
    o.rtol = 1e-12;
    o.atol = 1e-14;
    assert_int_equal(dyn_monodromy(&k.s, k.x0, k.T, &o, M, NULL, &st, err, sizeof err), 0);
    printf("           leg %s stuck from %.4f to %.4f s; monodromy status %s, stuck time %.4f s\n",
           "1", k.t_in, k.t_out, dyn_sim_status_text(st.status), st.stuck_time[0]);
    assert_int_equal(st.status, DYN_SIM_OK);
    assert_true(fabs(st.stuck_time[0] - (k.t_out - k.t_in)) < 1e-6);
    o.saltation = 0;
    assert_int_equal(dyn_monodromy(&k.s, k.x0, k.T, &o, M_no, NULL, &st, err, sizeof err), 0);
    assert_int_equal(dyn_monodromy_fd(&k.s, k.x0, k.T, FD_STEP, M_fd, err, sizeof err), 0);
    double d = rel_diff(4, M, M_fd), d0 = rel_diff(4, M_no, M_fd);
    printf("           through the stuck interval: vs FD %.2e, without saltation %.2e\n", d, d0);
    assert_true(d < FD_AGREE);
    assert_true(d0 > 10.0 * FD_AGREE);
}

/* A solver error of the monodromy's CVODES (here a negative tolerance) is returned with
 * its message and SUNDIALS' own text kept in the stats: nothing reaches stderr. */
static void test_monodromy_solver_errors_stay_off_stderr(void **state)
{
    (void)state;
    sliding_case k;
    sliding_setup(&k);
    dyn_monodromy_options o = dyn_monodromy_options_default();
    o.rtol = -1.0;
    double M[16];
    char err[256] = "";
    dyn_sim_stats st;
    fflush(stderr);
    FILE *cap = tmpfile();
    assert_non_null(cap);
    int saved = dup(fileno(stderr));
    dup2(fileno(cap), fileno(stderr));
    int rc = dyn_monodromy(&k.s, k.x0, k.T, &o, M, NULL, &st, err, sizeof err);
    fflush(stderr);
    dup2(saved, fileno(stderr));
    close(saved);
    long written = ftell(cap);
    fclose(cap);
    printf("           rc %d, message '%s', %ld bytes to stderr\n", rc, err, written);
    assert_int_equal(rc, -1);
    assert_non_null(strstr(err, "CVodeSStolerances"));
    assert_int_equal(written, 0);
}

int main(void)
{
    const struct CMUnitTest unit[] = {
        cmocka_unit_test(test_saltation_matrix_of_a_jump),
        cmocka_unit_test(test_sliding_sensitivities_match_fd),
        cmocka_unit_test(test_monodromy_solver_errors_stay_off_stderr)};
    const struct CMUnitTest free_tests[] = {
        cmocka_unit_test(test_free_open_loop_multipliers_are_exp_lambda_T),
        cmocka_unit_test(test_free_sensitivities_match_fd)};
    const struct CMUnitTest walk[] = {cmocka_unit_test(test_walking_sensitivities_match_fd),
                                      cmocka_unit_test(test_walking_needs_saltation),
                                      cmocka_unit_test(test_trivial_multiplier_is_one),
                                      cmocka_unit_test(test_natural_gain_held_at_its_cycle_mean),
                                      cmocka_unit_test(test_natural_gain_settles_to_its_limit)};
    const struct CMUnitTest walk_stronger[] = {
        cmocka_unit_test(test_stronger_contact_sensitivities_match_fd),
        cmocka_unit_test(test_stronger_contact_natural_orbit_closes)};
    const struct CMUnitTest walk_heavy[] = {
        cmocka_unit_test(test_natural_orbit_closes_far_from_its_start)};
    const struct CMUnitTest jog[] = {cmocka_unit_test(test_jogging_sensitivities_match_fd),
                                     cmocka_unit_test(test_jogging_needs_saltation),
                                     cmocka_unit_test(test_trivial_multiplier_is_one)};
    int failed = cmocka_run_group_tests_name("saltation", unit, NULL, NULL);
    failed += cmocka_run_group_tests_name("free", free_tests, setup_free, teardown);
    failed += cmocka_run_group_tests_name("walking", walk, setup_walk, teardown);
    failed += cmocka_run_group_tests_name("walking, stronger contact", walk_stronger,
                                          setup_walk_stronger, teardown);
    failed +=
        cmocka_run_group_tests_name("walking, F_w 150", walk_heavy, setup_walk_heavy, teardown);
    failed += cmocka_run_group_tests_name("jogging", jog, setup_jog, teardown);
    return failed;
}
