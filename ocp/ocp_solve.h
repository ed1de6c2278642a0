/* Minimum-effort periodic gait (SPEC 4) by direct collocation solved with Ipopt:
 * a problem (model, contact, boundary values), a method (Hermite-Simpson or trapezoidal)
 * and a solution (mesh values and the method's interpolant). */
#ifndef OCP_SOLVE_H
#define OCP_SOLVE_H

#include <signal.h>
#include <stddef.h>

#include "dyn_actuation.h"
#include "dyn_contact.h"
#include "dyn_model.h"
#include "ocp_clock.h"

enum { OCP_MAX_STAGES = 8 };

/* Robot parameters the optimiser can choose (co-design, SPEC 9.1). */
typedef enum {
    OCP_KEY_LEG_STIFFNESS, /* k_s, N m/rad */
    OCP_KEY_HIP_STIFFNESS, /* k_c, N m/rad */
    OCP_KEY_F_W,           /* walking saturation, N */
    OCP_KEY_GAMMA,         /* contact spring, N/m */
    OCP_KEY_DELTA,         /* jogging contact duration */
    OCP_N_KEYS
} ocp_key;

/* A free parameter and its bounds (in its unit above). */
typedef struct {
    ocp_key key;
    double lo, hi;
} ocp_free;

typedef enum { OCP_HERMITE_SIMPSON, OCP_TRAPEZOIDAL } ocp_method;
/* SPEC 10.2: the mean squared actuator torque, or the electrical energy per cycle (copper
 * loss plus the positive mechanical work, its max(., 0) a softplus of width sigma_p). */
typedef enum { OCP_OBJECTIVE_EFFORT, OCP_OBJECTIVE_ELECTRICAL } ocp_objective;
typedef enum { OCP_HESSIAN_EXACT, OCP_HESSIAN_LIMITED_MEMORY } ocp_hessian;

typedef struct {
    int intervals; /* N, mesh intervals over one step */
    ocp_method method;
    ocp_hessian hessian;
    ocp_objective objective;
    double u_max;                           /* N m, |u_k| <= u_max for every actuator */
    int max_iter;                           /* Ipopt iterations per continuation stage */
    double tol;                             /* Ipopt tol */
    double stage_tol;                       /* Ipopt tol of the stages before the last */
    int coarse_intervals;                   /* > 0: the first stage on this mesh */
    double period_min;                      /* s; NaN: 0.5 of the guess period */
    double period_max;                      /* s; NaN: 2 times the guess period */
    double fixed_period;                    /* s; > 0 fixes T (used to test optimality in T) */
    dyn_smoothing schedule[OCP_MAX_STAGES]; /* continuation, widest first */
    int n_stages;
    int print_level;               /* Ipopt print_level (0 silent) */
    int derivative_test;           /* 1: run Ipopt's second-order derivative checker */
    const char *ipopt_output_file; /* if set, Ipopt's log at print level 5 goes there */
    /* Checked at every Ipopt iteration: a set stop flag ends the solve with the status
     * "ocp:stopped", passing the deadline (CLOCK_MONOTONIC, ms; 0: none) "ocp:time_budget". */
    const volatile sig_atomic_t *stop;
    double deadline_ms;
    double time_budget; /* s of solving per gait (ocp.time_budget): the caller's deadline */
    /* A long solve says so: called from Ipopt's iterations at most every progress_ms (ms;
     * 0 or a NULL progress: never) with the stage (from 0, of n_stages), the iteration and
     * the ms since the solve began. */
    void (*progress)(void *ctx, int stage, int n_stages, int iteration, double elapsed_ms);
    void *progress_ctx;
    double progress_ms;
} ocp_options;

/* Problem data: the plant, its contact and the natural oscillation used as initial guess. */
typedef struct {
    const dyn_model *model;
    const dyn_contact *contact; /* its alpha sets the boundary values */
    double omega_guess;         /* rad/s, omega_ql */
    double mode[2];             /* gait mode shape (z1 > 0 > z2) */
    double period;              /* s; > 0: the demanded period, T fixed (else opt's) */
    /* The model's k_s and k_c (N m/rad): a free stiffness changes K by its difference. */
    double leg_stiffness, hip_stiffness;
    /* SPEC 10.1: legs (the default) or one hip motor; for hip the point's control u1 is the
     * motor torque and u2 is fixed at 0 (Ipopt takes it out of the problem), the joint
     * torques B u1 = (u1, -u1). */
    dyn_actuation_type actuation;
    int n_free; /* the gait's own free parameters (co-design), none by default */
    ocp_free free[OCP_N_KEYS];
    /* Electrical objective: the copper loss R / (n k_t)^2 per squared actuator torque,
     * W/(N m)^2. */
    double copper;
} ocp_problem;

/* Primal and dual point of a solve, to warm-start another of the same size. */
typedef struct {
    int n, m;
    double *x, *z_L, *z_U, *lambda;
} ocp_warm;

typedef struct {
    int status;           /* Ipopt ApplicationReturnStatus of the last stage */
    char status_text[64]; /* "ok" or "ipopt:<status>" */
    int iterations;       /* all stages */
    int stage_iterations[OCP_MAX_STAGES];
    int n_stages_run;
    int n_free;          /* free parameters (below) */
    double solve_ms;     /* wall time of all stages */
    double objective;    /* mean squared torque over the cycle, N^2 m^2 (electrical: J) */
    double effort_rms;   /* N m */
    double T_opt;        /* s, period */
    double omega_opt;    /* rad/s */
    double defect_exact; /* largest defect re-evaluated with the exact contact */
    /* Free parameters (the gait's own, or a shared design's): designed values and whether
     * each ended on a bound. */
    ocp_free free[OCP_N_KEYS];
    double free_value[OCP_N_KEYS];
    int free_at_bound[OCP_N_KEYS];
    /* Solution on the mesh of one step: points 0..n_points-1 at times t (s). */
    ocp_method method;
    int intervals;
    int n_points;
    double *t, (*x)[4], (*u)[2], (*f)[4]; /* u: the joint torques B u */
    dyn_actuation_type actuation;
    ocp_warm warm;
} ocp_result;

/* "ocp:stopped" when o's stop flag is set, "ocp:time_budget" past its deadline, else NULL:
 * a caller with many solves to do skips the rest. */
const char *ocp_halted(const ocp_options *o);

/* Default options: Hermite-Simpson, N = 100, exact Hessian, the measured schedule. */
ocp_options ocp_options_default(void);

/* Solves the continuation. Returns 0 when the solve ran (its Ipopt status is in res), -1
 * on a setup failure with a message in err. `warm`, if not NULL and of matching size,
 * replaces the natural-oscillation guess. res must be released by ocp_result_free. The
 * first call has glibc keep freed heap memory (up to 32 MB) rather than return it to the
 * kernel: MUMPS frees and reallocates its workspace at every factorisation. */
int ocp_solve(const ocp_problem *prob, const ocp_options *opt, const ocp_warm *warm,
              ocp_result *res, char *err, size_t errlen);

/* One NLP for n gaits whose shared free parameters couple them (SPEC 9.1, a library-level
 * design), minimising sum_g weight_g (mean squared torque of gait g); each problem's period
 * must be fixed (probs[g].period > 0) and its own n_free 0. res[g] receives gait g's solution
 * (objective: its own mean squared torque) and the shared values; res[0].warm warm-starts a
 * solve of the same shape. Returns 0 when the solve ran, -1 on a setup failure. */
int ocp_solve_shared(const ocp_problem *probs, const double *weights, int n, const ocp_free *shared,
                     int n_shared, const ocp_options *opt, const ocp_warm *warm, ocp_result *res,
                     char *err, size_t errlen);

/* Name of a free key as in the config ("leg_stiffness", ...). */
const char *ocp_key_name(ocp_key k);

/* Releases a result. */
void ocp_result_free(ocp_result *res);

/* Copies a warm start (dst is released first; a zeroed dst is empty). Returns 0 or -1. */
int ocp_warm_copy(ocp_warm *dst, const ocp_warm *src);
void ocp_warm_free(ocp_warm *w);

/* dst = sum_j c[j] w[j] over k warm starts of one size, primal and dual (the bound
 * multipliers kept >= 0): a continuation's predictor (dst is reused when of their size;
 * warm starts of different sizes give a copy of w[0]). Returns 0 or -1 without memory. */
int ocp_warm_combine(ocp_warm *dst, int k, const ocp_warm *const *w, const double *c);

/* Samples the full cycle (the step and its mirror) of a solved gait at time t in [0, T]:
 * state (q1, q2, q1', q2') and torque from the collocation method's own interpolant. */
void ocp_sample(const ocp_result *res, double t, double x[4], double u[2]);

#endif
