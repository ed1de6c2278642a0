/* Contact modes of the event-driven simulation (SPEC 5), plain code without an integrator:
 * which mode each leg is in (contact on or off, region of the force law), the field of
 * plant and controller with the modes held, the root functions that end a mode, the
 * switch at an event, and the test for a leg that sticks. */
#ifndef DYN_SIM_MODES_H
#define DYN_SIM_MODES_H

#include "dyn_sim.h"

/* Root functions, one per leg and kind (ARKODE and CVODE loop over all of them at every
 * step): each leg's velocity, or while it is stuck its Filippov share c reaching 0 or 1
 * (min(c, 1 - c)); its contact boundary and its saturation boundary (|q_i| against the
 * bound inside, the side it is on outside, so that no step can jump a region); the gait
 * crossing q1 - q2; the controller's own event. */
enum {
    DYN_ROOT_V = 0,
    DYN_ROOT_XC = 2,
    DYN_ROOT_XS = 4,
    DYN_ROOT_GAIT = 6,
    DYN_ROOT_CTRL = 7,
    DYN_N_ROOTS = 8
};

typedef struct {
    const dyn_sim_setup *s;
    const dyn_contact *k;
    int n;          /* 4 + n_ctrl */
    int contact[2]; /* c(q_i') held between events */
    int stuck[2];   /* held at q_i' = 0 by the Filippov combination (SPEC 9.4) */
    int region[2];  /* dyn_region of (2), held between events */
    int side[2];    /* sign of q_i when its region was set */
    int has_sat;    /* saturation boundary distinct from the contact boundary */
    int dist_on;    /* disturbance torque applied, held between breakpoints */
} dyn_sim_modes;

/* The mode logic of setup s, before any state. */
void dyn_sim_modes_init(dyn_sim_modes *c, const dyn_sim_setup *s);

/* The modes at the start, state x (plant then controller states) at time t, with the
 * disturbance already on or off. */
void dyn_sim_modes_start(dyn_sim_modes *c, double t, double *x);

/* Total applied torque (N m): feedback plus disturbance. */
void dyn_sim_modes_torque(const dyn_sim_modes *c, double t, const double *x, double u[2]);

/* Field of plant and controller with the modes held, and its Jacobian (n x n, row-major)
 * when J is not NULL. */
void dyn_sim_modes_field(const dyn_sim_modes *c, double t, const double *x, double *f, double *J);

/* The DYN_N_ROOTS root functions at x. */
void dyn_sim_modes_roots(const dyn_sim_modes *c, double t, const double *x, double *g);

/* Share c_i of its contact torque that holds each stuck leg at rest (0 for a leg that is
 * not stuck). */
void dyn_sim_modes_stick_share(const dyn_sim_modes *c, double t, const double *x, double cs[2]);

/* The switch each leg is under at x, as the field applies it (SPEC 2's c in [0, 1]): its
 * held contact (0 or 1), a stuck leg's Filippov share, or the smoothed c(v) when sigma_v > 0. */
void dyn_sim_modes_switch(const dyn_sim_modes *c, double t, const double *x, double sw[2]);

/* Whether any contact root function is among those found. */
int dyn_sim_modes_contact_event(const dyn_sim_modes *c, const int *found);

/* Modes after an event: from the state, except that a leg on a boundary takes the side its
 * root function (found, may be NULL) is crossing to; a leg whose velocity reverses into a
 * sliding mode (contact on pushes it forward, contact off pulls it back) sticks, and its
 * velocity in x is set to 0. Returns how many legs stuck. */
int dyn_sim_modes_update(dyn_sim_modes *c, double t, double *x, const int *found);

#endif
