/* Actuation of equation (1) (SPEC 10.1): the joint torques are B u. `legs` is B = I, one
 * actuator between the trunk and each leg, u = (u1, u2); `hip` is one motor between the
 * legs, B = [1, -1]^T, its torque on leg 1 and the reaction on leg 2. A bound u_max
 * (N m) holds for every actuator; the energy of a cycle (SPEC 10.2) is one quadrature. */
#ifndef DYN_ACTUATION_H
#define DYN_ACTUATION_H

typedef enum { DYN_ACT_LEGS, DYN_ACT_HIP } dyn_actuation_type;

/* A DC motor behind a gear: u = n k_t i at the joint, copper loss R i^2. */
typedef struct {
    double torque_constant; /* k_t, N m/A; 0: no motor model */
    double resistance;      /* R, ohm */
    double gear_ratio;      /* n */
} dyn_motor;

typedef struct {
    dyn_actuation_type type;
    double u_max; /* N m, bound of every actuator; inf: unbounded */
    dyn_motor motor;
} dyn_actuation;

/* Legs, unbounded, no motor: today's B = I. */
dyn_actuation dyn_actuation_default(void);

/* "legs" or "hip". */
const char *dyn_actuation_name(dyn_actuation_type t);

/* Actuators: 2 for legs, 1 for hip. */
int dyn_actuators(const dyn_actuation *a);

/* Joint torques tau = B u from the actuator torques u (dyn_actuators of them). */
void dyn_actuation_joint(const dyn_actuation *a, const double *u, double tau[2]);

/* The actuator torques that come closest to the joint torques tau, saturated at u_max, and
 * the joint torques B u they apply (tau_out, may alias tau). *slope (may be NULL) is
 * d u_k / d tau_j, row-major (dyn_actuators rows of 2), zero on a saturated actuator. */
void dyn_actuation_apply(const dyn_actuation *a, const double tau[2], double *u, double tau_out[2],
                         double *slope);

/* Sum of the squared actuator torques (N^2 m^2) that apply the joint torques tau = B u (the
 * least-squares u, unsaturated): the effort's measure. */
double dyn_actuation_sq(const dyn_actuation *a, const double tau[2]);

/* Actuator rates w = B^T q' (rad/s): q' for legs, q1' - q2' for hip. */
void dyn_actuation_rates(const dyn_actuation *a, const double dq[2], double *w);

/* Energy of a cycle by the trapezoidal rule over samples fed in time order, the positive
 * part of each actuator's power u_k w_k integrated exactly on the linear interpolant
 * (split where it changes sign): SPEC 10.2. */
typedef struct {
    dyn_actuation act;
    int n;                /* samples so far */
    double t, u[2], w[2]; /* the previous sample's time (s), actuator torques and rates */
    double work_pos;      /* J, integral of sum_k max(u_k w_k, 0) */
    double work_net;      /* J, integral of sum_k u_k w_k */
    double u2;            /* N^2 m^2 s, integral of sum_k u_k^2 */
    double u_peak;        /* N m, largest |u_k| */
    double t_bound;       /* s, time with an actuator on its bound */
    double duration;      /* s */
} dyn_energy;

void dyn_energy_begin(dyn_energy *e, const dyn_actuation *a);

/* One sample at time t (s): joint rates dq (rad/s) and actuator torques u (N m). */
void dyn_energy_add(dyn_energy *e, double t, const double dq[2], const double *u);

/* Copper loss of the motor over the samples, R (u_k / (n k_t))^2 integrated (J); 0 without
 * a motor model. */
double dyn_energy_copper(const dyn_energy *e);

/* The summary figures of a cycle of period T (s) of a robot of leg mass m (kg), leg length
 * l (m), gravity g and amplitude alpha (rad): power_mean (W) = work_pos / T, cot =
 * work_pos / (2 m g d) with d = 4 l sin(alpha) the distance of the cycle's two steps. */
double dyn_energy_cot(double work, double leg_mass, double gravity, double leg_length,
                      double alpha);

#endif
