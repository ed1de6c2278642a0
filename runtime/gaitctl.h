/* gaitctl: the entrainment controller of a gaitdesign gait as a robot runs it (SPEC 10.4).
 *
 * C99, libm only: no allocation, no I/O, no global state. Thread-compatible: one
 * struct gaitctl per controller, owned by the caller; any number of controllers may share
 * one const struct gaitctl_gait (as exported in DIR/<gait>_ctl.h).
 *
 * Use: gaitctl_init once, then at every sample gaitctl_step with the time since the last
 * sample and the measured leg angles and rates; apply the torque it returns until the
 * next sample.
 *
 * The controller: an adaptive-frequency phase oscillator (phase psi, frequency omega)
 * entrained to the measured phase of the gait mode plays back the gait's reference state
 * and feed-forward torque by phase, with PD feedback on that reference:
 *   u     = u_ff(psi) + kp (q_ref(psi) - q) + kd ((omega / omega_ref) q_ref'(psi) - q')
 *   psi'  = omega + k_phase e
 *   omega' = r tanh((k_freq e - k_effort (omega_ref / 2 pi) s) / r)
 * with e the sine of the measured gait mode's phase lead over the reference and s the
 * effort's frequency step. Between samples the drive (psi', omega') is held: the oscillator
 * is advanced over dt by the rule that is exact for a constant drive. */
#ifndef GAITCTL_H
#define GAITCTL_H

#ifdef __cplusplus
extern "C" {
#endif

/* Channels of the reference, per spline interval: q1, q2, q1', q2', u1, u2. */
#define GAITCTL_CHANNELS 6

/* What drives the legs. */
enum gaitctl_actuation {
    GAITCTL_LEGS = 0, /* one actuator between the trunk and each leg: u = (u1, u2) */
    GAITCTL_HIP = 1   /* one motor between the legs: u acts on leg 1, -u on leg 2 */
};

/* Return codes. */
enum {
    GAITCTL_OK = 0,
    GAITCTL_EINVAL = -1,     /* a NULL pointer or a gait that cannot be played */
    GAITCTL_ENOTFINITE = -2, /* a measurement that is NaN or infinite */
    GAITCTL_EDT = -3         /* dt <= 0 or not finite */
};

/* One exported gait: the reference over one step as cubic splines in the phase, the gains
 * and what the oscillator needs of the design model. */
struct gaitctl_gait {
    int n; /* spline intervals over one step (psi in [0, pi]) */
    /* Per interval j and channel r: y = c[0] + w (c[1] + w (c[2] + w c[3])), w in [0, 1]
     * across interval j; the second step is the first with the legs swapped. */
    const double (*coef)[GAITCTL_CHANNELS][4];
    double omega_ref;     /* rad/s, the gait's frequency (omega_opt) */
    double Jz[2], zJz;    /* gait coordinate: eta = (Jz . q) / zJz (J times the mode shape) */
    double J[2][2];       /* kg m^2, the design model's inertia */
    double mu;            /* 1/s, its damping (as mu J) */
    double kp;            /* N m/rad */
    double kd;            /* N m s/rad */
    double k_phase;       /* 1/s */
    double k_freq;        /* 1/s^2 */
    double k_effort;      /* share of the effort's Gauss-Newton frequency step per cycle */
    double effort_norm;   /* (N m s/rad)^2, mean |du/d omega|^2 over the reference */
    double freq_rate_max; /* rad/s^2, bound r of |omega'| (0: none) */
    double amp_floor;     /* rad, floor of the phase radius (near rest) */
    int actuation;        /* enum gaitctl_actuation */
    double u_max;         /* N m, bound of every actuator (0: none) */
};

/* The controller's whole state. */
struct gaitctl {
    const struct gaitctl_gait *gait;
    double psi;    /* rad */
    double omega;  /* rad/s */
    double dpsi;   /* rad/s, phase rate held since the last sample */
    double domega; /* rad/s^2, frequency rate held since the last sample */
    int started;   /* a sample has been taken */
};

/* Starts c on gait g at phase 0 (the gait's start: leg 1 at its front extreme) and at the
 * gait's frequency. Returns GAITCTL_OK or GAITCTL_EINVAL. */
int gaitctl_init(struct gaitctl *c, const struct gaitctl_gait *g);

/* Sets the phase (rad) and frequency (rad/s, > 0) of the next sample. Returns GAITCTL_OK or
 * GAITCTL_EINVAL (state unchanged). */
int gaitctl_reset(struct gaitctl *c, double psi, double omega);

/* One sample: dt (s) since the last sample (checked, not used, on the first after init or
 * reset), the measured angles q (rad) and rates dq (rad/s). Writes the actuator torques to u
 * (N m: two for GAITCTL_LEGS, one for GAITCTL_HIP), saturated at u_max. Returns GAITCTL_OK,
 * or a negative code with u zero and the state unchanged. */
int gaitctl_step(struct gaitctl *c, double dt, const double q[2], const double dq[2], double *u);

/* The oscillator's phase (rad, unwrapped) and frequency (rad/s) at the last sample. */
double gaitctl_phase(const struct gaitctl *c);
double gaitctl_frequency(const struct gaitctl *c);

/* The reference of g at phase psi on half cycle k (psi in [k pi, (k + 1) pi]; the step's
 * splines continued beyond): state (q1, q2, q1', q2'), feed-forward torques (N m, per leg)
 * and, unless a is NULL, accelerations (rad/s^2) at the gait's frequency. */
void gaitctl_reference(const struct gaitctl_gait *g, double psi, long k, double x[4], double u[2],
                       double a[2]);

/* The same from the spline table alone: n intervals, coef as in struct gaitctl_gait,
 * omega_ref (rad/s) for the accelerations. */
void gaitctl_spline_eval(int n, const double (*coef)[GAITCTL_CHANNELS][4], double omega_ref,
                         double psi, long k, double x[4], double u[2], double a[2]);

/* What the actuators apply of the joint torques u_joint (N m per leg): for GAITCTL_LEGS
 * u_joint itself, for GAITCTL_HIP the motor torque whose joint torques (m, -m) are nearest,
 * m = (u1 - u2) / 2; each saturated at u_max (0: none). Writes 2 or 1 values to u. */
void gaitctl_actuate(const struct gaitctl_gait *g, const double u_joint[2], double *u);

#ifdef __cplusplus
}
#endif

#endif
