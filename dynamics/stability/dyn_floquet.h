/* Floquet multipliers of a periodic orbit of the exact model (SPEC 9.3): the orbit by
 * Newton's method on the period map (its Jacobian is the monodromy matrix), then the
 * eigenvalues of the monodromy. A forced loop (feed-forward torque in time) has a fixed
 * period; an autonomous loop is sought on the section q1 = q2 (its Poincare map: the
 * return time from the event), and has one trivial multiplier 1 along the flow. */
#ifndef DYN_FLOQUET_H
#define DYN_FLOQUET_H

#include <stddef.h>

#include "dyn_monodromy.h"
#include "dyn_natural.h"
#include "dyn_sim_modes.h"

typedef struct {
    int n;                                 /* states (plant and controller) */
    int autonomous;                        /* 1: T was solved for, multiplier 1 is trivial */
    double x0[DYN_SIM_NX];                 /* a point of the orbit */
    double T;                              /* s, its period */
    double M[DYN_SIM_NX * DYN_SIM_NX];     /* monodromy over T from x0 */
    double re[DYN_SIM_NX], im[DYN_SIM_NX]; /* multipliers, by decreasing modulus (the trivial one
                                            * last) */
    int trivial;        /* index of the trivial multiplier, -1 for a forced loop */
    double max_modulus; /* largest modulus of the nontrivial multipliers */
    double residual;    /* |x(T) - x0 - shift|, max norm, on return */
    int newton_iterations;
    int monodromies;       /* evaluated (the starting point's and the trial steps') */
    long steps;            /* integrator steps of all of them */
    dyn_sim_status status; /* of the last simulation */
    dyn_sim_stats stats;   /* of the last monodromy */
} dyn_floquet;

/* The periodic orbit through (near) x_guess of setup s and its multipliers. A forced loop
 * (autonomous 0) has period T; an autonomous loop starts from T as a guess, its x0 on the
 * section q1 = q2 where the trajectory from x_guess first crosses it rising, and returns
 * to x0 + shift (shift, n entries, may be NULL: zero; a phase coordinate returns 2 pi
 * further). Returns 0 (out->status and out->residual say how it went), or -1 with a
 * message when a solver cannot be set up. */
int dyn_floquet_orbit(const dyn_sim_setup *s, const double *x_guess, double T, int autonomous,
                      const double *shift, const dyn_monodromy_options *o, dyn_floquet *out,
                      char *err, size_t errlen);

/* The natural-oscillation loop of SPEC 5.1 run until steady (as for omega_nl), then its
 * gain held at the value reached, the mean applied over the last cycle: fb receives that
 * controller (kappa held, no adaptation) and x_end a state of the steady oscillation; the
 * feedback goes through act (NULL: B = I, unbounded). Returns the simulation status. */
dyn_sim_status dyn_natural_steady(const dyn_model *m, const dyn_contact *c, const double mode[2],
                                  double omega0, const dyn_actuation *act, dyn_natural_fb *fb,
                                  double x_end[4]);

#endif
