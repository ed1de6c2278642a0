/* Event-driven simulation of (1) with the exact contact (2) (SPEC 5): the contact mode of
 * each leg is held between events (dyn_sim_modes.h), root functions find every switch
 * (velocity sign, contact boundary, saturation boundary), and the integrator, an entry of
 * a table (dyn_sim_integrator.h), is re-initialised at each one so that no step straddles
 * a kink. */
#ifndef DYN_SIM_H
#define DYN_SIM_H

#include <signal.h>
#include <stddef.h>

#include "dyn_actuation.h"
#include "dyn_contact.h"
#include "dyn_model.h"

/* Controller states (an oscillator's phase and frequency, say) integrated with the plant. */
#define DYN_SIM_MAX_CTRL 4
#define DYN_SIM_NX (4 + DYN_SIM_MAX_CTRL)

/* State feedback u(t, x, xc), smooth between events, with its Jacobians du/dx (2 x 4) and
 * du/dxc (2 x n_ctrl, row-major; NULL when n_ctrl = 0). */
typedef void (*dyn_feedback_fn)(void *ctx, double t, const double x[4], const double *xc,
                                double u[2], double du_dx[2][4], double *du_dxc);

/* Controller dynamics xc' = f(t, x, xc) and its Jacobian, n_ctrl rows of 4 + n_ctrl
 * (row-major): d/dx then d/dxc. */
typedef void (*dyn_ctrl_fn)(void *ctx, double t, const double x[4], const double *xc, double *dxc,
                            double *jac);

/* An integrator: one table of functions per method (dyn_sim_integrator.h). */
typedef struct dyn_sim_integrator dyn_sim_integrator;

/* SUNDIALS CVODE BDF, dense Newton with the analytic Jacobian. */
extern const dyn_sim_integrator dyn_sim_bdf;

/* SUNDIALS ARKODE ERKStep, explicit Runge-Kutta (dyn_sim_erk.c). */
extern const dyn_sim_integrator dyn_sim_erk;

/* The default integrator (erk), and the one named `name` (NULL if none). */
const dyn_sim_integrator *dyn_sim_default_integrator(void);
const dyn_sim_integrator *dyn_sim_integrator_named(const char *name);

/* Name of an integrator as in the config. */
const char *dyn_sim_integrator_name(const dyn_sim_integrator *ig);

typedef enum {
    DYN_SIM_OK,
    DYN_SIM_SLIDING,
    DYN_SIM_SOLVER_ERROR,
    DYN_SIM_LIMIT,
    DYN_SIM_STOPPED
} dyn_sim_status;

/* The status as it appears in the results: "ok", "sliding", "sim:solver_error",
 * "sim:limit", "sim:stopped". */
const char *dyn_sim_status_text(dyn_sim_status s);

/* What a simulation records: the times of the increasing zero crossings of q1 - q2 with
 * the state there, q1 at every velocity reversal of leg 1, and the stuck intervals. */
typedef struct {
    double *crossings; /* s */
    int n_crossings, cap_crossings;
    double *crossing_x; /* DYN_SIM_NX per crossing: plant state, then controller states */
    int n_crossing_x, cap_crossing_x;
    double *stuck; /* (leg 0 or 1, t_in, t_out) per stuck interval (one still open at the end
                    * closes there) */
    int n_stuck, cap_stuck;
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
     * both ends are breakpoints where the integrator is re-initialised. */
    double dist_t0, dist_t1, dist_u[2];
    /* Dense output: on_sample at the multiples of sample_dt from t0 on (0: none). The torque
     * passed is the total applied one (feedback plus disturbance), sw the contact switch each
     * leg is under as the field applies it (dyn_sim_modes_switch: a stuck leg's Filippov
     * share). */
    double sample_dt;
    void (*on_sample)(void *ctx, double t, const double x[4], const double *xc, const double u[2],
                      const double sw[2]);
    /* Sampled control (SPEC 10.3): with ctl_dt > 0 the integrator stops at t0 + k ctl_dt,
     * k = 0, 1, ..., and on_ctl gets the plant state measured ctl_delay earlier (the initial
     * state for times before t0); the torque feedback returns from then on is held. */
    double ctl_dt, ctl_delay; /* s */
    void (*on_ctl)(void *ctx, double t, const double x_measured[4]);
    const dyn_sim_integrator *integrator; /* NULL: the default */
    double sigma_v;   /* rad/s; > 0: the smoothed switch c = (1 - tanh(v / sigma_v)) / 2 instead
                       * of the exact one (no velocity events, no stuck mode; for comparison) */
    double max_stuck; /* s, a leg stuck longer than this is no gait: DYN_SIM_SLIDING (0: no
                       * limit) */
    double t0;        /* s, time of the initial state */
    double rtol, atol;
    long max_events; /* stop with DYN_SIM_LIMIT beyond this */
    long max_steps;  /* the same for integrator steps (0: 5 000 000): a motion that chatters
                      * without an event still ends */
    const volatile sig_atomic_t *stop; /* NULL, or set (by a signal): end with DYN_SIM_STOPPED
                                        * at the next step */
    /* What the feedback's joint torques go through (SPEC 10.1): the least-squares actuator
     * torques, saturated at u_max, applied as B u. NULL: B = I, unbounded. */
    const dyn_actuation *actuation;
} dyn_sim_setup;

typedef struct {
    dyn_sim_status status;
    double t_end; /* s, time reached */
    double x_end[4];
    double xc_end[DYN_SIM_MAX_CTRL];
    long steps, rhs_evals, jac_evals, events;
    long rejected;        /* steps rejected by the integrator's error test */
    double stuck_time[2]; /* s, each leg's time in the stuck mode */
    double max_straddle;  /* largest |g| of a contact root function of opposite sign at the
                           * two ends of one step: 0 when every switch lands on its event */
    char message[160];    /* DYN_SIM_SOLVER_ERROR: the integrator's own text, or "" */
} dyn_sim_stats;

/* Simulates from x0 (and ctrl_x0) at t0 to t_end (s). Fills log (may be NULL) and stats. Returns 0,
 * or -1 with a message when the integrator cannot be set up. */
int dyn_simulate(const dyn_sim_setup *s, const double x0[4], double t_end, dyn_sim_log *log,
                 dyn_sim_stats *stats, char *err, size_t errlen);

/* Settles a loop whose transient needs no accuracy: t_loose (s) at rtol_loose (atol a
 * hundredth of it), then t_tight on at s's own tolerances, which take out the loose run's
 * error on an attracting steady state; the controller states carried. stats: the end of
 * both (of the first when it did not end DYN_SIM_OK). Returns as dyn_simulate. */
int dyn_simulate_settle(const dyn_sim_setup *s, const double x0[4], double t_loose,
                        double rtol_loose, double t_tight, dyn_sim_stats *stats, char *err,
                        size_t errlen);

/* Releases a log. */
void dyn_sim_log_free(dyn_sim_log *log);

/* Appends x to a growing array (capacity doubled as needed). Returns 0, or -1 out of
 * memory. */
int dyn_sim_append(double **v, int *n, int *cap, double x);

#endif
