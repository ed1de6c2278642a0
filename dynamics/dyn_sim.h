/* Event-driven simulation of (1) with the exact contact (2) by SUNDIALS CVODE (SPEC 5):
 * the contact mode of each leg is held between events, root functions find every switch
 * (velocity sign, contact boundary, saturation boundary), and CVODE is re-initialised at
 * each one so that no step straddles a kink. */
#ifndef DYN_SIM_H
#define DYN_SIM_H

#include <stddef.h>

#include "dyn_contact.h"
#include "dyn_model.h"

/* Controller states (an oscillator's phase and frequency, say) integrated with the plant. */
#define DYN_SIM_MAX_CTRL 4

/* State feedback u(t, x, xc), smooth between events, with its Jacobians du/dx (2 x 4) and
 * du/dxc (2 x n_ctrl, row-major; NULL when n_ctrl = 0). */
typedef void (*dyn_feedback_fn)(void *ctx, double t, const double x[4], const double *xc,
                                double u[2], double du_dx[2][4], double *du_dxc);

/* Controller dynamics xc' = f(t, x, xc) and its Jacobian, n_ctrl rows of 4 + n_ctrl
 * (row-major): d/dx then d/dxc. */
typedef void (*dyn_ctrl_fn)(void *ctx, double t, const double x[4], const double *xc, double *dxc,
                            double *jac);

typedef enum { DYN_SIM_OK, DYN_SIM_SLIDING, DYN_SIM_SOLVER_ERROR, DYN_SIM_LIMIT } dyn_sim_status;

/* What a simulation records: the times of the increasing zero crossings of q1 - q2, and
 * q1 at every velocity reversal of leg 1. */
typedef struct {
    double *crossings; /* s */
    int n_crossings, cap_crossings;
    double *turn_q1; /* rad */
    int n_turns, cap_turns;
} dyn_sim_log;

typedef struct {
    const dyn_model *model;
    const dyn_contact *contact;
    dyn_feedback_fn feedback; /* NULL: no actuation */
    void *feedback_ctx;       /* passed to every callback below */
    int n_ctrl;               /* 0 .. DYN_SIM_MAX_CTRL controller states */
    dyn_ctrl_fn ctrl;         /* their dynamics (needed when n_ctrl > 0) */
    double ctrl_x0[DYN_SIM_MAX_CTRL];
    /* An event of the controller's own: a root function g(x, xc), smooth in the state, and
     * what to do when it crosses zero (dir +1 rising, -1 falling). Either may be NULL. */
    double (*ctrl_root)(void *ctx, const double x[4], const double *xc);
    void (*on_ctrl_root)(void *ctx, double t, const double x[4], const double *xc, int dir);
    /* A disturbance torque dist_u (N m) applied for t in [dist_t0, dist_t1) (a push);
     * both ends are breakpoints where CVODE is re-initialised. */
    double dist_t0, dist_t1, dist_u[2];
    /* Dense output: on_sample at t = 0, sample_dt, 2 sample_dt, ... (0: none). The torque
     * passed is the total applied one (feedback plus disturbance). */
    double sample_dt;
    void (*on_sample)(void *ctx, double t, const double x[4], const double *xc, const double u[2]);
    double rtol, atol;
    long max_events; /* stop with DYN_SIM_LIMIT beyond this */
    long max_steps;  /* the same for CVODE steps (0: 5 000 000): a motion that chatters
                      * without an event still ends */
} dyn_sim_setup;

typedef struct {
    dyn_sim_status status;
    double t_end; /* s, time reached */
    double x_end[4];
    double xc_end[DYN_SIM_MAX_CTRL];
    long steps, rhs_evals, jac_evals, events;
    double max_straddle; /* largest |g| of a contact root function of opposite sign at the
                          * two ends of one step: 0 when every switch lands on its event */
} dyn_sim_stats;

/* Simulates from x0 at t = 0 to t_end (s). Fills log (may be NULL) and stats. Returns 0,
 * or -1 with a message when CVODE cannot be set up. */
int dyn_simulate(const dyn_sim_setup *s, const double x0[4], double t_end, dyn_sim_log *log,
                 dyn_sim_stats *stats, char *err, size_t errlen);

/* Releases a log. */
void dyn_sim_log_free(dyn_sim_log *log);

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

/* Gait-mode coordinate eta = z' J q / (z' J z) and its rate. */
void dyn_gait_coordinate(const dyn_model *m, const double z[2], const double x[4], double *eta,
                         double *deta);

/* The controller event of dyn_natural_fb (eta' = 0) and its adaptation step. */
double dyn_natural_root(void *ctx, const double x[4], const double *xc);
void dyn_natural_turn(void *ctx, double t, const double x[4], const double *xc, int dir);

/* omega_nl and amp_nl: simulates the natural-oscillation feedback from a small swing until
 * steady and measures the last `cycles` periods; spread is the largest relative deviation
 * of one of those periods from their mean, or of one turning amplitude from amp_nl (of
 * alpha): near 0 on a periodic orbit. Returns the simulation status. */
dyn_sim_status dyn_measure_omega_nl(const dyn_model *m, const dyn_contact *c, const double mode[2],
                                    double omega0, int cycles, double *omega_nl, double *amp_nl,
                                    double *spread, dyn_sim_stats *stats);

#endif
