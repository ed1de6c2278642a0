/* Entrainment controller of SPEC 5.2: an adaptive-frequency phase oscillator, entrained to
 * the measured phase of the gait mode, plays back a periodic gait (feed-forward torque and
 * reference state, by phase) with PD feedback on the reference. The oscillator's phase psi
 * and frequency omega_c are integrated with the plant. */
#ifndef DYN_TRACK_H
#define DYN_TRACK_H

#include <stddef.h>

#include "dyn_sim.h"
#include "gaitctl.h"

/* The gait to play back at phase psi (rad, any real; the gait has period 2 pi in psi and
 * starts at psi = 0): reference state (q1, q2, q1', q2') at the design frequency,
 * feed-forward torque (N m) and, unless a_ref is NULL, the reference accelerations
 * (q1'', q2'') at the design frequency. */
typedef void (*dyn_ref_fn)(void *ctx, double psi, double x_ref[4], double u_ff[2], double a_ref[2]);

/* The same on one half cycle: a gait whose torque jumps where its step meets the mirror
 * (psi a multiple of pi) is smooth on each half cycle [k pi, (k + 1) pi]; this evaluates the
 * branch of half cycle k, continued smoothly beyond its ends. A closed-loop simulation holds
 * k between its events at the multiples of pi, so that no integrator step straddles the
 * jump. */
typedef void (*dyn_ref_half_fn)(void *ctx, double psi, long k, double x_ref[4], double u_ff[2],
                                double a_ref[2]);

typedef struct {
    const dyn_model *design; /* model the gait was designed for: sets the gait coordinate */
    double z[2];             /* gait mode shape */
    dyn_ref_fn ref;
    dyn_ref_half_fn ref_half; /* NULL, or ref by half cycles (held by dyn_track_simulate) */
    void *ref_ctx;            /* of both */
    double omega_ref;         /* rad/s, frequency of the reference (omega_opt) */
    double kp;                /* N m/rad, PD stiffness on q - q_ref */
    double kd;                /* N m s/rad, PD damping on q' - q_ref' */
    double k_phase;           /* 1/s, phase coupling of the oscillator */
    double k_freq;            /* 1/s^2, frequency adaptation by the phase lead (its slope) */
    double k_effort;          /* frequency adaptation down the effort's slope: the share of
                               * the Gauss-Newton step taken per cycle */
    double freq_rate_max;     /* rad/s^2, bound of the adaptation rate |omega_c'| (0: none) */
    double amp_floor;         /* rad, floor of the measured phase radius (near rest) */
    /* The torques go through it (NULL: B = I, unbounded). */
    const dyn_actuation *actuation;
} dyn_tracker;

/* Default gains: PD about as stiff as the gait mode itself (J omega^2 = 349 N m/rad on the
 * nominal model; at steady state it carries almost no torque, the feed-forward does), a
 * weak phase coupling, and a frequency adaptation mostly down the effort's slope (k_effort
 * 2: the Gauss-Newton step about halved each cycle), its rate bounded by 0.05 omega_ref^2
 * (see dyn_track.c for why). */
void dyn_tracker_defaults(dyn_tracker *tr, const dyn_model *design, const double z[2],
                          double omega_ref, double alpha);

/* Mean |du/d omega|^2 (N m s/rad)^2 over tr's reference at its own frequency: the effort's
 * Gauss-Newton curvature in the oscillator's frequency, which normalises its effort step. */
double dyn_track_effort_norm(const dyn_tracker *tr);

/* The controller as a robot runs it (SPEC 10.3): the runtime's step (runtime/gaitctl.c) on
 * gait, sampled at rate, on the state measured delay earlier plus seeded Gaussian noise and
 * rounded to quantum; its torque held between samples. */
typedef struct {
    const struct gaitctl_gait *gait; /* the tracker's gait for the runtime */
    double rate;                     /* Hz */
    double delay;                    /* s */
    double noise_angle;              /* rad, standard deviation (0: none) */
    double noise_velocity;           /* rad/s, standard deviation (0: none) */
    double quantum;                  /* rad, resolution of the angles (0: exact) */
    unsigned long long seed;         /* of the noise */
} dyn_track_sampling;

/* One closed-loop simulation. The plant may differ from the design model. */
typedef struct {
    const dyn_model *plant;
    const dyn_contact *contact;
    double t0;               /* s, time of the initial state (resuming a run: its time there) */
    double x0[4];            /* initial state */
    double psi0, omega0;     /* initial phase (rad) and frequency (rad/s) of the oscillator */
    double t_end;            /* s */
    double push_t0, push_t1; /* s, torque impulse window (push_t1 <= push_t0: none) */
    double push_u[2];        /* N m */
    double sample_dt;        /* s, spacing of the recorded samples */
    const dyn_sim_integrator *integrator; /* NULL: the default */
    double rtol;      /* relative tolerance, absolute rtol / 100 (0: DYN_TRACK_RTOL) */
    double max_stuck; /* s, a leg stuck longer is no gait: DYN_SIM_SLIDING (0: no limit) */
    const volatile sig_atomic_t *stop;  /* NULL, or set: end the simulation (DYN_SIM_STOPPED) */
    const dyn_track_sampling *sampling; /* NULL: the continuous controller */
} dyn_track_scenario;

/* Default relative tolerance of the closed-loop simulations. */
#define DYN_TRACK_RTOL 1e-8

enum { DYN_TRACK_COLS = 11 }; /* t,q1,q2,dq1,dq2,u1,u2,phi1,phi2,psi,omega_c */
enum { DYN_TRACK_STATE = 6 }; /* q1,q2,dq1,dq2,psi,omega_c */

/* What a run produced: the samples (rows of DYN_TRACK_COLS) and the cycles between
 * increasing zero crossings of q1 - q2 with their period (s), RMS tracking error
 * |q - q_ref(psi)| (rad) and RMS torque |u| (N m, the OCP's effort measure). */
typedef struct {
    dyn_sim_stats stats;
    double *samples;
    int n_samples, cap_samples;
    double *sq_err, *sq_u; /* per sample, |q - q_ref|^2 and |u|^2 */
    int n_cycles;
    double *cycle_start, *period, *err_rms, *effort_rms;
    double (*cycle_state)[DYN_TRACK_STATE]; /* at each cycle start: x, psi, omega_c (to resume) */
} dyn_track_run;

/* The reference at the last phase asked for: one field evaluation asks for it several times
 * (the torque, the oscillator's phase error and effort slope), and an interpolant lookup
 * costs as much as the rest of the field. */
typedef struct {
    dyn_ref_fn ref;
    dyn_ref_half_fn ref_half; /* NULL: ref */
    void *ctx;
    int valid;
    long half, half_at; /* held half cycle, and the one the cached values are on */
    double psi, x[4], u[2], a[2];
} dyn_track_ref_cache;

/* What the closed loop's callbacks need (must outlive the setup that points to it, and stay
 * where it was set up: tr points into it). The tracker is copied at setup (its design and
 * ref_ctx must outlive the loop; later changes to it are not seen), and the reference cache
 * makes the loop serve one simulation at a time. */
typedef struct {
    const dyn_tracker *tr;
    dyn_tracker cached_tr;          /* dyn_track_setup's: the tracker reading cache */
    dyn_track_ref_cache cache;      /* of cached_tr */
    const dyn_contact *contact;     /* plant's, for the exported contact force */
    dyn_track_run *run;             /* samples go there (NULL: none recorded) */
    long *ref_half;                 /* the half cycle the reference holds (NULL: none held) */
    double effort_norm;             /* (N m s/rad)^2, mean |du/d omega|^2 over the reference */
    double Jz[2], zJz;              /* the design's gait direction (dyn_gait_direction) */
    const dyn_actuation *actuation; /* of the run's effort (NULL: B = I) */
    /* Sampled (dyn_track_scenario.sampling): the runtime's state, the joint torques (N m)
     * and the oscillator's drive held since the last sample at t_held (s). */
    const dyn_track_sampling *sampling;
    struct gaitctl ctl;
    double u_held[2], t_held, dpsi_held, domega_held;
    unsigned long long rng;
} dyn_track_loop;

/* The closed loop of tr on plant and contact as a simulation setup: controller states
 * (psi, omega_c) with ctrl_x0 zero, no push, no samples, rtol 1e-8. */
void dyn_track_setup(const dyn_tracker *tr, const dyn_model *plant, const dyn_contact *contact,
                     dyn_track_loop *loop, dyn_sim_setup *s);

/* Where the played-back gait's torque jumps (the step meets its mirror: psi a multiple of
 * pi), as a controller root function, and the controller event there (dyn_simulate restarts
 * its integrator): the held half cycle, if any, moves on to the one psi enters. */
double dyn_track_ref_root(void *ctx, const double x[4], const double *xc);
void dyn_track_ref_restart(void *ctx, double t, const double x[4], const double *xc, int dir);

/* Simulates a scenario; run is allocated here and released by dyn_track_run_free.
 * Returns 0 (the run's status is in run->stats.status) or -1 with a message. */
int dyn_track_simulate(const dyn_tracker *tr, const dyn_track_scenario *sc, dyn_track_run *run,
                       char *err, size_t errlen);

void dyn_track_run_free(dyn_track_run *run);

/* First cycle from which every cycle's error stays below err_tol (rad), or -1 if the last
 * one does not; cycles counted from `from`. */
int dyn_track_settled_from(const dyn_track_run *run, int from, double err_tol);

/* After t_from (s): time until the instantaneous error |q - q_ref| falls under err_tol
 * (rad) for good (0 if it never exceeds it, NaN if it is still above at the end) and the
 * peak error (rad). */
void dyn_track_recovery(const dyn_track_run *run, double t_from, double err_tol, double *t_recover,
                        double *err_peak);

/* Mean period (s) and RMS error and torque over the last n cycles (NaN if fewer). */
void dyn_track_tail(const dyn_track_run *run, int n, double *period, double *err_rms,
                    double *effort_rms);

#endif
