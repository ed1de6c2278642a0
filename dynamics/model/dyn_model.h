/* Linear part of the biped model, equation (1) of SPEC 2:
 *     J q'' + mu J q' + (K + G) q = Tc(q, q') + B u,   B = I. */
#ifndef DYN_MODEL_H
#define DYN_MODEL_H

#include <stddef.h>

typedef struct {
    double leg_mass;      /* kg */
    double leg_length;    /* m */
    double gravity;       /* m/s^2 */
    double leg_stiffness; /* N m/rad, each leg to the trunk */
    double hip_stiffness; /* N m/rad, between the legs */
    double damping;       /* 1/s */
} dyn_physical;

typedef struct {
    double J[2][2];    /* kg m^2 */
    double K[2][2];    /* N m/rad */
    double G[2][2];    /* N m/rad */
    double Jinv[2][2]; /* 1/(kg m^2) */
    double mu;         /* 1/s */
    double leg_length; /* m, used by the contact */
} dyn_model;

/* The nominal parameter set of SPEC 2. */
dyn_physical dyn_physical_nominal(void);

/* Builds J, K, G from physical parameters. Returns 0, or -1 with a message in err. */
int dyn_model_from_physical(const dyn_physical *p, dyn_model *m, char *err, size_t errlen);

/* Builds the model from given matrices (J positive definite, K + G positive definite,
 * all symmetric). Returns 0, or -1 with a message in err. */
int dyn_model_from_matrices(const double J[2][2], const double K[2][2], const double G[2][2],
                            double mu, double leg_length, dyn_model *m, char *err, size_t errlen);

/* Acceleration q'' of (1) given the contact torque tau (N m) and the actuation u (N m). */
void dyn_model_accel(const dyn_model *m, const double q[2], const double dq[2], const double tau[2],
                     const double u[2], double ddq[2]);

/* Equation (1) as a first-order field, the one place the optimiser, the simulator and the
 * analysis take it from: x = (q1, q2, q1', q2'), f = (q', q''), with the contact torque
 * tau (N m) and the actuation u (N m) given. */
void dyn_model_field(const dyn_model *m, const double x[4], const double tau[2], const double u[2],
                     double f[4]);

/* Jacobians of dyn_model_field, given the contact torque's slopes tau_q = d tau_i/d q_i
 * and tau_v = d tau_i/d q_i' (each torque depends on its own leg only): f_x (4 x 4) and
 * f_u (4 x 2, may be NULL). The field is linear in u, so f_u = (0; J^-1). */
void dyn_model_field_jac(const dyn_model *m, const double tau_q[2], const double tau_v[2],
                         double f_x[4][4], double f_u[4][2]);

/* The leg swap S of SPEC 4, y = S x = (q2, q1, q2', q1'): the gait's second step is S of its
 * first, and the model with equal legs commutes with it. x and y may be the same array. */
void dyn_mirror(const double x[4], double y[4]);

/* S on a pair of per-leg values (joint torques, contact torques): v = (u2, u1). u and v may
 * be the same array. */
void dyn_mirror_pair(const double u[2], double v[2]);

/* The model with its stiffnesses changed by d_ks (each leg to the trunk) and d_kc (between
 * the legs), N m/rad: K + d_ks I + d_kc D with D = [[1, -1], [-1, 1]] (SPEC 2). */
void dyn_model_stiffen(const dyn_model *m, double d_ks, double d_kc, dyn_model *out);

/* Derivatives of dyn_model_field in the stiffnesses at x: f_ks = df/dk_s and f_kc = df/dk_c
 * (4 each). The field is linear in both, so its only second derivatives are the constant
 * d2 f_{2+i}/(dq_k dk_s) = -(J^-1)_ik and d2 f_{2+i}/(dq_k dk_c) = -(J^-1 D)_ik, returned in
 * fq_ks and fq_kc (2 x 2, may be NULL). */
void dyn_model_field_stiffness(const dyn_model *m, const double x[4], double f_ks[4],
                               double f_kc[4], double fq_ks[2][2], double fq_kc[2][2]);

/* Torque u that produces q'' along (q, q') with contact torque tau: inverse dynamics. */
void dyn_model_inverse(const dyn_model *m, const double q[2], const double dq[2],
                       const double ddq[2], const double tau[2], double u[2]);

/* Kinetic plus potential energy of the linear part, (q' J q' + q (K + G) q) / 2 (J). */
double dyn_model_energy(const dyn_model *m, const double q[2], const double dq[2]);

/* The gait-mode coordinate is eta = z' J q / (z' J z); J z is also the direction of a
 * torque along the mode. Fills Jz and returns z' J z. */
double dyn_gait_direction(const dyn_model *m, const double z[2], double Jz[2]);

/* Gait-mode coordinate eta = z' J q / (z' J z) and its rate. */
void dyn_gait_coordinate(const dyn_model *m, const double z[2], const double x[4], double *eta,
                         double *deta);

/* The same from J z and z' J z (dyn_gait_direction), for a loop that asks at every step. */
void dyn_gait_coordinate_along(const double Jz[2], double zJz, const double x[4], double *eta,
                               double *deta);

#endif
