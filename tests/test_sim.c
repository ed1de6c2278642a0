/* The event-driven simulation with each integrator: conservation and the exact decay, the
 * free gait's frequency, events that land on every kink, a leg stuck in the Filippov
 * sliding mode (held at rest by the share of contact that the model itself gives, matching
 * the smoothed switch as it sharpens), and legs stuck for good that stop instead of
 * hanging. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <cmocka.h>

#include "dyn_freq.h"
#include "dyn_natural.h"
#include "dyn_sim_sundials.h"

static dyn_model model_with(double mu, double ks, double kc)
{
    dyn_physical p = dyn_physical_nominal();
    p.damping = mu;
    p.leg_stiffness = ks;
    p.hip_stiffness = kc;
    dyn_model m;
    char err[128];
    assert_int_equal(dyn_model_from_physical(&p, &m, err, sizeof err), 0);
    return m;
}

/* The integrator a test runs with (its cmocka state). */
static const dyn_sim_integrator *integrator_of(void **state)
{
    const dyn_sim_integrator *ig = dyn_sim_integrator_named(*state);
    assert_non_null(ig);
    return ig;
}

/* mu = 0, free gait, no actuation: energy is conserved over 50 cycles. */
static void test_energy_conserved(void **state)
{
    dyn_model m = model_with(0.0, 100.0, 100.0);
    dyn_contact c;
    char err[128];
    assert_int_equal(dyn_contact_free(0.4, 1.0, &c, err, sizeof err), 0);
    dyn_sim_setup s = {.model = &m,
                       .contact = &c,
                       .integrator = integrator_of(state),
                       .rtol = 1e-13,
                       .atol = 1e-15};
    double x0[4] = {0.4, -0.3, 0.0, 0.5}, T = 2.0 * M_PI / 10.233;
    dyn_sim_stats st;
    assert_int_equal(dyn_simulate(&s, x0, 50.0 * T, NULL, &st, err, sizeof err), 0);
    assert_int_equal(st.status, DYN_SIM_OK);
    double e0 = dyn_model_energy(&m, x0, x0 + 2);
    double e1 = dyn_model_energy(&m, st.x_end, st.x_end + 2);
    printf("%s: energy drift over 50 cycles: %.3e relative (%ld steps)\n", (char *)*state,
           fabs(e1 - e0) / e0, st.steps);
    assert_true(fabs(e1 - e0) / e0 < 1e-8);
}

/* With damping, the gait-mode energy decays as exp(-mu t) on average. */
static void test_energy_decay_rate(void **state)
{
    dyn_model m = model_with(0.2, 100.0, 100.0);
    dyn_contact c;
    char err[128];
    assert_int_equal(dyn_contact_free(0.4, 1.0, &c, err, sizeof err), 0);
    dyn_sim_setup s = {.model = &m,
                       .contact = &c,
                       .integrator = integrator_of(state),
                       .rtol = 1e-11,
                       .atol = 1e-13};
    double x0[4] = {0.4, -0.4, 0.0, 0.0};
    /* Underdamped mode: energy at the same phase after n periods falls by exp(-mu n Td). */
    double wl = sqrt(349.05 / (10.0 / 3.0)), wd = sqrt(wl * wl - 0.01), Td = 2.0 * M_PI / wd;
    dyn_sim_stats st;
    assert_int_equal(dyn_simulate(&s, x0, 20.0 * Td, NULL, &st, err, sizeof err), 0);
    double ratio = dyn_model_energy(&m, st.x_end, st.x_end + 2) / dyn_model_energy(&m, x0, x0 + 2);
    /* At t = n Td the decaying cosine q = a e^{-mu t/2}(cos + (mu/2wd) sin) repeats its
     * phase exactly, so the energy ratio is exp(-mu n Td). */
    printf("%s: energy ratio %.12f, exact %.12f\n", (char *)*state, ratio, exp(-0.2 * 20.0 * Td));
    assert_true(fabs(ratio - exp(-0.2 * 20.0 * Td)) < 1e-7);
}

/* The natural-oscillation feedback cancels damping: the free gait oscillates at omega_lin. */
static void test_free_omega_nl(void **state)
{
    (void)state;
    dyn_model m = model_with(0.2, 100.0, 100.0);
    dyn_contact c;
    char err[128];
    dyn_modes md;
    assert_int_equal(dyn_contact_free(0.4, 1.0, &c, err, sizeof err), 0);
    assert_int_equal(dyn_modes_solve(&m, 0.0, &md, err, sizeof err), 0);
    dyn_nl_setup nl = {.model = &m,
                       .contact = &c,
                       .mode = {md.z[md.gait][0], md.z[md.gait][1]},
                       .omega0 = md.omega[md.gait],
                       .cycles = 10};
    dyn_nl_result r;
    assert_int_equal(dyn_measure_omega_nl(&nl, &r), DYN_SIM_OK);
    printf("free gait: omega_nl %.9f omega_lin %.9f amp_nl %.6f\n", r.omega_nl, md.omega[md.gait],
           r.amp_nl);
    assert_true(fabs(r.omega_nl - md.omega[md.gait]) / md.omega[md.gait] < 1e-6);
    assert_true(fabs(r.amp_nl - 0.4) < 0.02 * 0.4);
    assert_true(r.spread < 1e-3);
}

/* Every contact switch on a walking gait is an event: no step straddles a kink. Both
 * free-running (decaying) and under the natural-oscillation feedback (steady). */
static void test_events_on_kinks(void **state)
{
    (void)state;
    dyn_model m = model_with(0.2, 100.0, 100.0);
    dyn_contact c;
    char err[128];
    assert_int_equal(dyn_contact_walking(0.4, 100.0, 20000.0, 1.0, &c, err, sizeof err), 0);
    dyn_sim_setup s = {.model = &m, .contact = &c, .rtol = 1e-10, .atol = 1e-12};
    double x0[4] = {0.35, -0.35, 0.0, 0.0};
    dyn_sim_stats st;
    assert_int_equal(dyn_simulate(&s, x0, 5.0, NULL, &st, err, sizeof err), 0);
    assert_int_equal(st.status, DYN_SIM_OK);
    assert_true(st.events > 20);
    assert_true(st.max_straddle == 0.0);

    dyn_natural_fb fb = {
        .model = &m, .z = {1.0, -1.0}, .alpha = 0.4, .gain_p = 2.0, .gain_i = 0.3, .kappa = 1.0};
    dyn_sim_setup a = {.model = &m,
                       .contact = &c,
                       .feedback = dyn_natural_feedback,
                       .feedback_ctx = &fb,
                       .ctrl_root = dyn_natural_root,
                       .on_ctrl_root = dyn_natural_turn,
                       .rtol = 1e-10,
                       .atol = 1e-12};
    dyn_sim_log log = {0};
    assert_int_equal(dyn_simulate(&a, x0, 30.0, &log, &st, err, sizeof err), 0);
    assert_int_equal(st.status, DYN_SIM_OK);
    /* Per cycle each leg reverses twice and q1 - q2 crosses zero twice: at least six
     * events a cycle, each on its own root. */
    int cycles = log.n_crossings - 1;
    printf("walking under feedback: %d cycles, %ld events, %ld steps, straddle %g\n", cycles,
           st.events, st.steps, st.max_straddle);
    assert_true(cycles > 40);
    assert_true(st.events >= 6L * cycles);
    assert_true(log.n_turns >= 2 * cycles);
    assert_true(st.max_straddle == 0.0);
    free(fb.turn_eta);
    dyn_sim_log_free(&log);
}

/* Weak springs, no actuation: both legs come to rest stuck (the contact holds them against
 * the springs) and stay: a leg stuck longer than max_stuck is no gait, reported at once. */
static void test_stuck_for_good(void **state)
{
    dyn_model m = model_with(0.2, 0.0, 10.0);
    dyn_contact c;
    char err[128];
    assert_int_equal(dyn_contact_walking(0.4, 150.0, 20000.0, 1.0, &c, err, sizeof err), 0);
    dyn_sim_setup s = {.model = &m,
                       .contact = &c,
                       .integrator = integrator_of(state),
                       .rtol = 1e-10,
                       .atol = 1e-12,
                       .max_events = 100000,
                       .max_stuck = 1.0};
    double x0[4] = {0.4, -0.4, 0.0, 0.0};
    dyn_sim_stats st;
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    assert_int_equal(dyn_simulate(&s, x0, 60.0, NULL, &st, err, sizeof err), 0);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    double wall = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
    printf("weak springs: status %d at t = %.4f s after %ld events, stuck %.3f s and %.3f s, "
           "%.3f s of wall time (%s)\n",
           st.status, st.t_end, st.events, st.stuck_time[0], st.stuck_time[1], wall, err);
    assert_int_equal(st.status, DYN_SIM_SLIDING);
    assert_true(fmax(st.stuck_time[0], st.stuck_time[1]) > 1.0);
    assert_true(st.t_end < 60.0);
    /* Reported within a second, never a hang. */
    assert_true(wall < 1.0);
}

/* The weak-spring robot of the issue (leg_stiffness 60, hip_stiffness 150, F_w 200,
 * alpha 0.5), driven from rest by an anti-phase torque 80 sin(6 t) N m: leg 1 sticks at a
 * forward turning point and is released by the drive. */
static double drive_u(double t)
{
    return 80.0 * sin(6.0 * t);
}

static void drive(void *ctx, double t, const double x[4], const double *xc, double u[2],
                  double du[2][4], double *du_c)
{
    (void)ctx;
    (void)x;
    (void)xc;
    (void)du_c;
    u[0] = drive_u(t);
    u[1] = -u[0];
    for (int i = 0; i < 2; i++)
        for (int k = 0; k < 4; k++)
            du[i][k] = 0.0;
}

typedef struct {
    const dyn_model *m;
    const dyn_contact *c;
    const dyn_sim_log *log;        /* Filippov run: its stuck intervals */
    double max_v, c_min, c_max;    /* while stuck: |q_i'|, and the share c from the model */
    double force_err, force_stuck; /* while stuck: |leg force - c phi(q_i)|, largest c phi (N) */
    int n_stuck_samples;
    double v_th, t_from, t_to; /* threshold crossings of |q1'| in [t_from, t_to] */
    double t_below, t_above, prev_t, prev_v;
} stick_probe;

static void weak_robot(dyn_model *m, dyn_contact *c)
{
    *m = model_with(0.2, 60.0, 150.0);
    char err[128];
    assert_int_equal(dyn_contact_walking(0.5, 200.0, 20000.0, 1.0, c, err, sizeof err), 0);
}

/* The share of contact that holds leg i at rest, computed here from (1) and (2): the
 * accelerations with the contact off and on, and c with c a_on + (1 - c) a_off = 0. */
static double filippov_share(const stick_probe *p, double t, const double x[4], int i)
{
    const dyn_model *m = p->m;
    double u[2] = {drive_u(t), -drive_u(t)}, r[2];
    for (int k = 0; k < 2; k++) {
        r[k] = u[k];
        for (int j = 0; j < 2; j++)
            r[k] -= m->mu * m->J[k][j] * x[2 + j] + (m->K[k][j] + m->G[k][j]) * x[j];
    }
    int j = 1 - i; /* the other leg, moving: its contact from its velocity */
    if (x[2 + j] < 0.0)
        r[j] += dyn_contact_torque(p->c, x[j], x[2 + j]);
    double tau_i = dyn_contact_torque(p->c, x[i], -1.0); /* contact on */
    double a_off = m->Jinv[i][0] * r[0] + m->Jinv[i][1] * r[1];
    double a_on = a_off + m->Jinv[i][i] * tau_i;
    return a_off / (a_off - a_on);
}

static void probe_sample(void *ctx, double t, const double x[4], const double *xc,
                         const double u[2], const double sw[2])
{
    (void)xc;
    (void)u;
    stick_probe *p = ctx;
    for (int k = 0; p->log && k + 2 < p->log->n_stuck; k += 3) {
        int i = (int)p->log->stuck[k];
        if (t > p->log->stuck[k + 1] && t < p->log->stuck[k + 2]) {
            double cs = filippov_share(p, t, x, i);
            p->max_v = fmax(p->max_v, fabs(x[2 + i]));
            p->c_min = fmin(p->c_min, cs);
            p->c_max = fmax(p->c_max, cs);
            /* The force the exporters write against the share's force from the model. */
            double want = cs * dyn_contact_force(p->c, x[i]);
            p->force_err =
                fmax(p->force_err, fabs(dyn_contact_leg_force(p->c, x[i], sw[i]) - want));
            p->force_stuck = fmax(p->force_stuck, want);
            p->n_stuck_samples++;
        }
    }
    double v = fabs(x[2]);
    if (t >= p->t_from && t <= p->t_to && p->prev_t >= p->t_from) {
        if (isnan(p->t_below) && v < p->v_th && p->prev_v >= p->v_th)
            p->t_below = p->prev_t + (t - p->prev_t) * (p->prev_v - p->v_th) / (p->prev_v - v);
        else if (!isnan(p->t_below) && isnan(p->t_above) && v > p->v_th && p->prev_v <= p->v_th)
            p->t_above = p->prev_t + (t - p->prev_t) * (p->v_th - p->prev_v) / (v - p->prev_v);
    }
    p->prev_t = t;
    p->prev_v = v;
}

/* Runs the driven weak robot to t_end (exact contact when sigma = 0, else the smoothed
 * switch), sampling every dt. */
static void run_driven(const dyn_sim_integrator *ig, double sigma, double t_end, double dt,
                       stick_probe *p, dyn_sim_log *log, dyn_sim_stats *st)
{
    dyn_sim_setup s = {.model = p->m,
                       .contact = p->c,
                       .feedback = drive,
                       .feedback_ctx = p,
                       .integrator = ig,
                       .sigma_v = sigma,
                       .rtol = 1e-11,
                       .atol = 1e-13,
                       .sample_dt = dt,
                       .on_sample = probe_sample};
    double x0[4] = {0.0, 0.0, 0.0, 0.0};
    char err[200];
    p->max_v = 0.0;
    p->c_min = INFINITY;
    p->c_max = -INFINITY;
    p->n_stuck_samples = 0;
    p->force_err = p->force_stuck = 0.0;
    p->t_below = p->t_above = NAN;
    p->prev_t = -1.0;
    assert_int_equal(dyn_simulate(&s, x0, t_end, log, st, err, sizeof err), 0);
    assert_int_equal(st->status, DYN_SIM_OK);
}

/* While stuck, leg 1 is at rest to solver tolerance and the share of contact holding it,
 * computed independently from the model, stays in [0, 1]; the leg leaves the mode. */
static void test_stuck_share_in_range(void **state)
{
    dyn_model m;
    dyn_contact c;
    weak_robot(&m, &c);
    dyn_sim_log log = {0};
    dyn_sim_stats st;
    stick_probe p = {.m = &m, .c = &c, .log = &log};
    run_driven(integrator_of(state), 0.0, 3.0, 1e-3, &p, &log, &st);
    /* The probe reads the intervals of the run it samples: run again with them known. */
    dyn_sim_log log2 = {0};
    run_driven(integrator_of(state), 0.0, 3.0, 1e-3, &p, &log2, &st);
    printf("%s: %d stuck intervals, first %.9f .. %.9f s; while stuck |q'| <= %.2e, c in "
           "[%.4f, %.4f] (%d samples)\n",
           (char *)*state, log.n_stuck / 3, log.stuck[1], log.stuck[2], p.max_v, p.c_min, p.c_max,
           p.n_stuck_samples);
    assert_true(log.n_stuck >= 3);
    assert_true(log.stuck[2] < 3.0); /* it leaves */
    assert_true(p.n_stuck_samples > 100);
    assert_true(p.max_v < 1e-9);
    assert_true(p.c_min >= -1e-9 && p.c_max <= 1.0 + 1e-9);
    dyn_sim_log_free(&log);
    dyn_sim_log_free(&log2);
}

/* The force on a stuck leg that the simulator hands its samples (every exported phi column
 * takes it, dyn_contact_leg_force) is the share of phi(q) that holds the leg at rest,
 * computed here from (1) and (2): not 0, as c(v) at v = 0 would say. */
static void test_stuck_leg_force_is_share(void **state)
{
    dyn_model m;
    dyn_contact c;
    weak_robot(&m, &c);
    dyn_sim_log log = {0}, log2 = {0};
    dyn_sim_stats st;
    stick_probe p = {.m = &m, .c = &c, .log = &log};
    run_driven(integrator_of(state), 0.0, 3.0, 1e-3, &p, &log, &st);
    run_driven(integrator_of(state), 0.0, 3.0, 1e-3, &p, &log2, &st);
    printf("%s: %d samples stuck, force there up to %.3f N, off the share's by %.2e N\n",
           (char *)*state, p.n_stuck_samples, p.force_stuck, p.force_err);
    assert_true(p.n_stuck_samples > 100);
    assert_true(p.force_stuck > 1.0);
    assert_true(p.force_err < 1e-6 * p.force_stuck);
    dyn_sim_log_free(&log);
    dyn_sim_log_free(&log2);
}

/* The smoothed switch c = (1 - tanh(v / sigma)) / 2 approaches the Filippov solution as
 * sigma shrinks: the times |q1'| falls under and rises over 1e-3 rad/s around the first
 * stuck interval converge to the Filippov ones at first order in sigma (the smoothed
 * solution follows the sliding one at a distance O(sigma), Sotomayor and Teixeira). */
static void test_stuck_matches_smoothed(void **state)
{
    (void)state;
    dyn_model m;
    dyn_contact c;
    weak_robot(&m, &c);
    dyn_sim_log flog = {0};
    dyn_sim_stats st;
    stick_probe p = {.m = &m, .c = &c, .v_th = 1e-3, .t_from = 1.15, .t_to = 1.6};
    run_driven(dyn_sim_integrator_named("erk"), 0.0, 1.6, 1e-6, &p, &flog, &st);
    assert_true(flog.n_stuck >= 3 && flog.stuck[1] > 1.15 && flog.stuck[2] < 1.6);
    double in_f = p.t_below, out_f = p.t_above;
    assert_true(in_f < flog.stuck[1] && out_f > flog.stuck[2]);
    const double sigma[3] = {1e-4, 3e-5, 1e-5};
    double e_in[3], e_out[3];
    for (int k = 0; k < 3; k++) {
        run_driven(dyn_sim_integrator_named("bdf"), sigma[k], 1.6, 1e-6, &p, NULL, &st);
        e_in[k] = fabs(p.t_below - in_f);
        e_out[k] = fabs(p.t_above - out_f);
        printf("sigma %.0e: entry %.9f (Filippov %.9f), exit %.9f (Filippov %.9f)\n", sigma[k],
               p.t_below, in_f, p.t_above, out_f);
    }
    double r = log(sigma[0] / sigma[2]);
    double p_in = log(e_in[0] / e_in[2]) / r, p_out = log(e_out[0] / e_out[2]) / r;
    printf("observed order in sigma: entry %.2f, exit %.2f\n", p_in, p_out);
    assert_true(p_in > 0.8 && p_in < 1.3);
    assert_true(p_out > 0.8 && p_out < 1.3);
    assert_true(e_in[2] < 1e-5 && e_out[2] < 1e-3);
    dyn_sim_log_free(&flog);
}

/* The integrator's own error text lands in the stats, and nothing on stderr (CVODE and
 * ERKStep print there by default): a tolerance below the machine precision fails the
 * first step. */
static void solver_error_in_stats(const char *integrator)
{
    dyn_model m = model_with(0.2, 100.0, 100.0);
    dyn_contact c;
    char err[128];
    assert_int_equal(dyn_contact_free(0.4, 1.0, &c, err, sizeof err), 0);
    dyn_sim_setup s = {.model = &m,
                       .contact = &c,
                       .integrator = dyn_sim_integrator_named(integrator),
                       .rtol = 1e-30,
                       .atol = 1e-300};
    double x0[4] = {0.4, -0.4, 0.0, 0.0};
    dyn_sim_stats st;
    fflush(stderr);
    int saved = dup(2);
    FILE *cap = tmpfile();
    assert_non_null(cap);
    dup2(fileno(cap), 2);
    int rc = dyn_simulate(&s, x0, 1.0, NULL, &st, err, sizeof err);
    fflush(stderr);
    dup2(saved, 2);
    close(saved);
    long printed = ftell(cap) >= 0 ? (fseek(cap, 0, SEEK_END), ftell(cap)) : -1;
    fclose(cap);
    printf("%s: status %s, message \"%s\", %ld bytes on stderr\n", integrator,
           dyn_sim_status_text(st.status), st.message, printed);
    assert_int_equal(rc, 0);
    assert_int_equal(st.status, DYN_SIM_SOLVER_ERROR);
    assert_true(strlen(st.message) > 10);
    assert_int_equal(printed, 0);
}

static void test_solver_error_text_bdf(void **state)
{
    (void)state;
    solver_error_in_stats("bdf");
}

static void test_solver_error_text_erk(void **state)
{
    (void)state;
    solver_error_in_stats("erk");
}

/* A set stop flag ends a simulation at its next step. */
static void test_stop_flag(void **state)
{
    (void)state;
    dyn_model m = model_with(0.2, 100.0, 100.0);
    dyn_contact c;
    char err[128];
    assert_int_equal(dyn_contact_free(0.4, 1.0, &c, err, sizeof err), 0);
    volatile sig_atomic_t stop = 1;
    dyn_sim_setup s = {.model = &m, .contact = &c, .rtol = 1e-8, .atol = 1e-10, .stop = &stop};
    double x0[4] = {0.4, -0.4, 0.0, 0.0};
    dyn_sim_stats st;
    assert_int_equal(dyn_simulate(&s, x0, 1e6, NULL, &st, err, sizeof err), 0);
    assert_int_equal(st.status, DYN_SIM_STOPPED);
    assert_true(st.steps <= 1);
}

/* Fills v with values whose sums and products round (thirds, sevenths, mixed signs). */
static void fill_rounding(N_Vector v, double s)
{
    for (sunindextype j = 0; j < NV_LENGTH_S(v); j++)
        NV_DATA_S(v)[j] = s * ((double)(j + 1) / 3.0 - (double)(j % 3) / 7.0);
}

static void assert_same_bits(N_Vector a, N_Vector b)
{
    assert_memory_equal(NV_DATA_S(a), NV_DATA_S(b), (size_t)NV_LENGTH_S(a) * sizeof(double));
}

/* The compiled kernels of dyn_sun_serial_ops give nvector_serial.c's results bit for bit:
 * the linear sum with every pair of unit, equal, opposite and other coefficients, out of
 * place and in place, the scale, the WRMS norm and the unfused linear combination. */
static void test_serial_ops_match_sundials(void **state)
{
    (void)state;
    enum { N = 9 };
    SUNContext ctx;
    assert_int_equal(SUNContext_Create(NULL, &ctx), 0);
    N_Vector x = N_VNew_Serial(N, ctx), y = N_VNew_Serial(N, ctx), w = N_VNew_Serial(N, ctx);
    N_Vector zr = N_VNew_Serial(N, ctx), zf = N_VNew_Serial(N, ctx);
    dyn_sun_serial_ops(zf, 1);
    fill_rounding(x, 1.0);
    fill_rounding(y, -2.0 / 3.0);
    fill_rounding(w, 0.1);
    const double c[] = {1.0, -1.0, 0.3, -0.3, 0.7, 0.0, 2.5};
    enum { NC = sizeof c / sizeof c[0] };
    for (int i = 0; i < NC; i++) {
        for (int k = 0; k < NC; k++) {
            N_VLinearSum_Serial(c[i], x, c[k], y, zr);
            zf->ops->nvlinearsum(c[i], x, c[k], y, zf);
            assert_same_bits(zr, zf);
            /* In place, z = y (SUNDIALS' axpy case when b = 1). */
            fill_rounding(zr, 0.5);
            fill_rounding(zf, 0.5);
            N_VLinearSum_Serial(c[i], x, c[k], zr, zr);
            zf->ops->nvlinearsum(c[i], x, c[k], zf, zf);
            assert_same_bits(zr, zf);
        }
        N_VScale_Serial(c[i], x, zr);
        zf->ops->nvscale(c[i], x, zf);
        assert_same_bits(zr, zf);
    }
    assert_true(N_VWrmsNorm_Serial(x, w) == zf->ops->nvwrmsnorm(x, w));
    /* The combination, X0 = z as ARKODE's stages have it; zr has no fused operation. */
    double cc[] = {1.0, 0.3, -1.0, 0.7};
    fill_rounding(zr, 0.25);
    fill_rounding(zf, 0.25);
    N_Vector Xr[] = {zr, x, y, w}, Xf[] = {zf, x, y, w};
    N_VLinearCombination(4, cc, Xr, zr);
    N_VLinearCombination(4, cc, Xf, zf);
    assert_same_bits(zr, zf);
    /* And into a vector of its own, with a first coefficient other than 1. */
    double cd[] = {0.7, 0.3, -1.0};
    N_Vector Yr[] = {x, y, w};
    N_VLinearCombination(3, cd, Yr, zr);
    N_VLinearCombination(3, cd, Yr, zf);
    assert_same_bits(zr, zf);
    N_Vector all[] = {x, y, w, zr, zf};
    for (size_t k = 0; k < sizeof all / sizeof all[0]; k++)
        N_VDestroy(all[k]);
    SUNContext_Free(&ctx);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_prestate(test_energy_conserved, "bdf"),
        cmocka_unit_test_prestate(test_energy_conserved, "erk"),
        cmocka_unit_test_prestate(test_energy_decay_rate, "bdf"),
        cmocka_unit_test_prestate(test_energy_decay_rate, "erk"),
        cmocka_unit_test(test_free_omega_nl),
        cmocka_unit_test(test_events_on_kinks),
        cmocka_unit_test_prestate(test_stuck_for_good, "bdf"),
        cmocka_unit_test_prestate(test_stuck_for_good, "erk"),
        cmocka_unit_test_prestate(test_stuck_share_in_range, "bdf"),
        cmocka_unit_test_prestate(test_stuck_share_in_range, "erk"),
        cmocka_unit_test_prestate(test_stuck_leg_force_is_share, "bdf"),
        cmocka_unit_test_prestate(test_stuck_leg_force_is_share, "erk"),
        cmocka_unit_test(test_stuck_matches_smoothed),
        cmocka_unit_test(test_solver_error_text_bdf),
        cmocka_unit_test(test_solver_error_text_erk),
        cmocka_unit_test(test_stop_flag),
        cmocka_unit_test(test_serial_ops_match_sundials),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
