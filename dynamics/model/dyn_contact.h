/* Ground contact of SPEC 2: the exact torque (2), the gait contact parameters, and the
 * smoothed torque used by the optimiser, with its first and second derivatives. */
#ifndef DYN_CONTACT_H
#define DYN_CONTACT_H

#include <stddef.h>

typedef enum { DYN_GAIT_WALKING, DYN_GAIT_JOGGING, DYN_GAIT_FREE } dyn_gait_type;

typedef struct {
    dyn_gait_type type;
    double alpha;      /* rad, gait amplitude */
    double delta;      /* contact duration, 1 - cos(delta alpha) = eps */
    double eps;        /* maximum spring compression / leg length */
    double gamma;      /* N/m, contact spring; INFINITY gives a flat force (walking only) */
    double F_max;      /* N, saturation; INFINITY for jogging */
    double leg_length; /* m */
    double x_contact;  /* rad, contact boundary |q| = delta alpha */
    double x_sat;      /* rad, force saturated for |q| < x_sat (0: never saturates) */
} dyn_contact;

/* Smoothing widths of SPEC 2 (optimisation only). */
typedef struct {
    double sigma_v; /* rad/s, width of the tanh switch on the velocity */
    double sigma_f; /* N, width of the softplus on the force */
    double sigma_p; /* W, width of the softplus on an actuator's power (electrical objective) */
} dyn_smoothing;

/* softplus of width w, max(a, 0) + w log1p(exp(-|a| / w)) (SPEC 2), its slope and
 * curvature: the one smoothed max(., 0) of the contact and of the electrical objective. */
void dyn_softplus(double a, double w, double *f, double *df, double *ddf);

/* Smoothed torque on one leg and its derivatives in q (rad) and v = q' (rad/s). */
typedef struct {
    double tau, tau_q, tau_v, tau_qq, tau_qv, tau_vv;
} dyn_tau_d;

/* Walking gait: delta = 1, saturation F_w (N), spring gamma (N/m). Returns 0 or -1. */
int dyn_contact_walking(double alpha, double F_w, double gamma, double leg_length, dyn_contact *c,
                        char *err, size_t errlen);

/* Jogging gait with a given spring gamma (N/m): no saturation. Returns 0 or -1. */
int dyn_contact_jogging(double alpha, double delta, double gamma, double leg_length, dyn_contact *c,
                        char *err, size_t errlen);

/* Jogging gait whose gamma gives the contact area `area` (N rad): closed form. */
int dyn_contact_jogging_matched(double alpha, double delta, double area, double leg_length,
                                dyn_contact *c, char *err, size_t errlen);

/* Free gait: no ground contact at all. */
int dyn_contact_free(double alpha, double leg_length, dyn_contact *c, char *err, size_t errlen);

/* Contact area I = integral of phi over [-alpha, alpha] (N rad), exact piecewise. */
double dyn_contact_area(const dyn_contact *c);

/* Peak normal force (N): F_w for walking, gamma eps l for jogging, 0 for free. */
double dyn_contact_peak_force(const dyn_contact *c);

/* The branches of the force law (2): no contact (|q| >= x_contact), the spring
 * gamma (eps l - h(q)), the saturation F (|q| < x_sat). */
typedef enum { DYN_REGION_FLIGHT, DYN_REGION_SPRING, DYN_REGION_SATURATED } dyn_region;

/* The branch of (2) that q (rad) lies on. */
dyn_region dyn_contact_region(const dyn_contact *c, double q);

/* Normal force phi (N) of branch r of (2) at q, the branch continued past its ends (the
 * simulator holds a leg's branch between events), and its slope dphi/dq in *dphi (N/rad, may
 * be NULL): the one place the law is written. */
double dyn_contact_force_on(const dyn_contact *c, dyn_region r, double q, double *dphi);

/* Exact normal force phi(q) of (2), N: the branch q lies on. */
double dyn_contact_force(const dyn_contact *c, double q);

/* Torque l sin(q) phi of branch r (N m) with the contact on, and its slope d tau/dq in *dtau
 * (N m/rad, may be NULL). */
double dyn_contact_torque_on(const dyn_contact *c, dyn_region r, double q, double *dtau);

/* Exact switch c(v) of (2): 1 while the leg swings backward (v < 0, rad/s), else 0. */
int dyn_contact_switch(double v);

/* Smoothed switch c(v) = (1 - tanh(v / sigma_v)) / 2 of SPEC 2 (sigma_v > 0, rad/s) and its
 * first and second derivatives in v (s/rad, s^2/rad^2). */
void dyn_contact_switch_smooth(double v, double sigma_v, double *c, double *dc, double *ddc);

/* Exact contact torque tau(q, v) of (2), N m. */
double dyn_contact_torque(const dyn_contact *c, double q, double v);

/* The normal force the ground exerts on a leg at q (N): phi(q) times the switch sw in [0, 1]
 * the leg is under, c(v) of (2), or, for a leg held stuck at v = 0 (the Filippov sliding
 * mode of SPEC 9.4), the share of its contact that holds it there: the force behind the
 * share of the torque that acts. The one definition every exported phi column uses. */
double dyn_contact_leg_force(const dyn_contact *c, double q, double sw);

/* Smoothed contact torque and its derivatives (SPEC 2, softplus and tanh). */
void dyn_contact_smooth(const dyn_contact *c, const dyn_smoothing *s, double q, double v,
                        dyn_tau_d *d);

/* The contact's parameters as variables of the smoothed torque, in this order. */
enum { DYN_TP_Q, DYN_TP_V, DYN_TP_GAMMA, DYN_TP_F, DYN_TP_DELTA, DYN_TP_N };

/* Smoothed torque on one leg with its gradient and Hessian in (q, v, gamma, F_max, delta). */
typedef struct {
    double tau, g[DYN_TP_N], H[DYN_TP_N][DYN_TP_N];
} dyn_tau_dp;

/* The contact with its saturation F_max (N, walking), spring gamma (N/m) and duration delta
 * (jogging) replaced and its geometry recomputed; the values are taken as they are (the
 * optimiser may step a rounding error past a bound). */
void dyn_contact_reparam(const dyn_contact *c, double F_max, double gamma, double delta,
                         dyn_contact *out);

/* dyn_contact_smooth with the derivatives also in the contact parameters gamma, F_max and
 * delta (through eps = 1 - cos(delta alpha)): what co-design of the contact needs. The F_max
 * derivatives are zero without saturation (jogging). */
void dyn_contact_smooth_param(const dyn_contact *c, const dyn_smoothing *s, double q, double v,
                              dyn_tau_dp *d);

/* Name of a gait type as in the config and CSV files. */
const char *dyn_gait_type_name(dyn_gait_type t);

#endif
