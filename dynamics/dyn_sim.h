/* Event-driven simulation of (1) with the exact contact (2) by SUNDIALS CVODE (SPEC 5):
 * the contact mode of each leg is held between events, root functions find every switch
 * (velocity sign, contact boundary, saturation boundary), and CVODE is re-initialised at
 * each one so that no step straddles a kink. */
#ifndef DYN_SIM_H
#define DYN_SIM_H

#include <stddef.h>

#include "dyn_contact.h"
#include "dyn_model.h"

/* State feedback u(t, x), smooth between events, with its Jacobian du/dx. */
typedef void (*dyn_feedback_fn)(void *ctx, double t, const double x[4], double u[2],
                                double du_dx[2][4]);

typedef enum { DYN_SIM_OK, DYN_SIM_SLIDING, DYN_SIM_SOLVER_ERROR, DYN_SIM_LIMIT } dyn_sim_status;

/* Called at every increasing zero crossing of q1 - q2 (time in s) and every velocity
 * reversal of leg 1 (its angle, rad). */
typedef struct {
    double *crossings; /* times of q1 - q2 = 0, increasing */
    int n_crossings, cap_crossings;
    double *turn_q1;   /* q1 at each q1' = 0 */
    int n_turns, cap_turns;
} dyn_sim_log;

typedef struct {
    const dyn_model *model;
    const dyn_contact *contact;
    dyn_feedback_fn feedback; /* NULL: no actuation */
    void *feedback_ctx;
    /* Called at every velocity reversal of leg 1 (may be NULL): lets a feedback adapt. */
    void (*on_turn)(void *feedback_ctx, const double x[4]);
    double rtol, atol;
    long max_events;          /* stop with DYN_SIM_LIMIT beyond this */
} dyn_sim_setup;

typedef struct {
    dyn_sim_status status;
    double t_end;      /* s, time reached */
    double x_end[4];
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
 * is set at each turning point of leg 1 by a PI law on the turning angle's error from
 * alpha (the amplitude obeys d ln A / dt = kappa / 2: an integrator, so PI is stable). */
typedef struct {
    const dyn_model *model;
    double z[2];    /* gait mode shape, z1 = 1 */
    double alpha;   /* rad, amplitude to regulate */
    double gain_p;  /* 1/s per unit relative amplitude error */
    double gain_i;  /* 1/s per unit relative amplitude error, added at each turning point */
    double kappa_i; /* 1/s, integral part (removes the steady amplitude error) */
    double kappa;   /* 1/s, current excess of negative damping: kappa_i + gain_p error */
} dyn_natural_fb;

void dyn_natural_feedback(void *ctx, double t, const double x[4], double u[2],
                          double du_dx[2][4]);

/* The adaptation step of dyn_natural_fb, for dyn_sim_setup.on_turn. */
void dyn_natural_feedback_turn(void *ctx, const double x[4]);

/* omega_nl and amp_nl: simulates the natural-oscillation feedback from a small swing until
 * steady and measures the last `cycles` periods. Returns the simulation status. */
dyn_sim_status dyn_measure_omega_nl(const dyn_model *m, const dyn_contact *c,
                                    const double mode[2], double omega0, int cycles,
                                    double *omega_nl, double *amp_nl, dyn_sim_stats *stats);

#endif
