/* The natural-oscillation controller of SPEC 5.1 and the omega_nl measurement (SPEC 3):
 * negative damping along the gait mode with amplitude regulation, no clock, simulated by
 * dyn_simulate with the exact contact. */
#ifndef DYN_NATURAL_H
#define DYN_NATURAL_H

#include "dyn_sim.h"

/* Natural-oscillation feedback of SPEC 5.1: u = J z eta' (mu + kappa), eta the gait-mode
 * coordinate: negative damping along the gait mode only, no clock, no reference. kappa
 * is set at each turning point of the gait mode (eta' = 0) by a PI law on the error of
 * |eta| from alpha (the amplitude obeys d ln A / dt = kappa / 2: an integrator, so PI is
 * stable). Runs with n_ctrl = 0 and dyn_natural_root / dyn_natural_turn as controller
 * event. */
typedef struct {
    const dyn_model *model;
    double z[2];      /* gait mode shape, z1 = 1 */
    double alpha;     /* rad, amplitude to regulate */
    double gain_p;    /* 1/s per unit relative amplitude error */
    double gain_i;    /* 1/s per unit relative amplitude error, added at each turning point */
    double kappa_i;   /* 1/s, integral part (removes the steady amplitude error) */
    double kappa;     /* 1/s, current excess of negative damping: kappa_i + gain_p error */
    double *turn_eta; /* |eta| at each turning point (grown by the callbacks) */
    int n_turn_eta, cap_turn_eta;
} dyn_natural_fb;

void dyn_natural_feedback(void *ctx, double t, const double x[4], const double *xc, double u[2],
                          double du_dx[2][4], double *du_dxc);

/* The controller event of dyn_natural_fb (eta' = 0) and its adaptation step. */
double dyn_natural_root(void *ctx, const double x[4], const double *xc);
void dyn_natural_turn(void *ctx, double t, const double x[4], const double *xc, int dir);

/* The natural-oscillation loop of one gait, the one set-up of the omega_nl measurement and
 * of its steady orbit (dyn_natural_steady): fb the controller along the gait mode `mode`
 * (scaled to z1 = 1) regulating to the contact's alpha, kappa 0, and s its simulation on
 * model m and contact c, the feedback through act (NULL: B = I) with its turning-point
 * event; integrator, tolerances and the rest of s are the caller's. */
void dyn_natural_loop(const dyn_model *m, const dyn_contact *c, const double mode[2],
                      const dyn_actuation *act, dyn_natural_fb *fb, dyn_sim_setup *s);

/* Default relative tolerance of the omega_nl simulation: omega_nl moves by under 1e-9
 * relative from 1e-10 (README), a thousand times less than the periodicity test allows. */
#define DYN_NL_RTOL 1e-8

/* The omega_nl simulation of one gait. */
typedef struct {
    const dyn_model *model;
    const dyn_contact *contact;
    double mode[2];                       /* gait mode shape (quasi-linear) */
    double omega0;                        /* rad/s, expected frequency (omega_ql) */
    int cycles;                           /* periods measured (at least 10 by SPEC 3) */
    const dyn_sim_integrator *integrator; /* NULL: the default */
    const dyn_actuation *actuation;       /* the feedback goes through it (NULL: B = I) */
    double rtol; /* relative tolerance, absolute rtol / 100 (0: DYN_NL_RTOL) */
    const volatile sig_atomic_t *stop; /* NULL, or set: end the simulation (DYN_SIM_STOPPED) */
} dyn_nl_setup;

typedef struct {
    double omega_nl;       /* rad/s */
    double amp_nl;         /* rad, mean gait-mode amplitude at the turning points */
    double spread;         /* largest relative deviation of a measured period from their mean, or of
                            * a turning amplitude from amp_nl (of alpha): 0 on a periodic orbit */
    double stick_fraction; /* largest fraction of the measured cycles one leg spends stuck (of
                            * the simulated time when a leg stuck for good: DYN_SIM_SLIDING) */
    dyn_sim_stats stats;   /* summed over the whole simulation */
} dyn_nl_result;

/* omega_nl and amp_nl: simulates the natural-oscillation feedback from the gait mode at
 * full amplitude (where the orbit is expected) until the last `cycles` periods are one
 * periodic orbit (spread under 1e-3), and measures them. Returns the simulation status. */
dyn_sim_status dyn_measure_omega_nl(const dyn_nl_setup *setup, dyn_nl_result *r);

#endif
