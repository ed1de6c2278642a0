/* The NLP of one or several gaits (private to ocp/): the layout of the variables and
 * constraints, built once per problem size, and the evaluation context the Ipopt callbacks
 * fill numbers from. Variables x = (points of gait 0 | points of gait 1 | ... | p), the
 * parameter block p = (T_0, .., T_{G-1}, p_1 .. p_k) handled one way everywhere: a
 * parameter is a variable value / scale with bounds, fixed when its bounds meet. */
#ifndef OCP_NLP_H
#define OCP_NLP_H

#include "ocp_method_impl.h"
#include "ocp_solve.h"

enum { OCP_NZ = 6 }; /* per collocation point: q1, q2, v1, v2, u1, u2 */
enum { OCP_VQ1, OCP_VQ2, OCP_VV1, OCP_VV2, OCP_VU1, OCP_VU2 };
enum { OCP_PERIOD = OCP_N_KEYS };        /* the key of a period in the parameter block */
enum { OCP_MAX_LOCAL = 1 + OCP_N_KEYS }; /* a gait's parameters: its T and the free keys */

/* One parameter of the block. */
typedef struct {
    int key;       /* ocp_key, or OCP_PERIOD */
    int seg;       /* the gait it belongs to; -1: shared by all */
    double scale;  /* the variable is value / scale */
    double lo, hi; /* bounds of the value */
    double guess;  /* starting value */
} ocp_param;

/* A Jacobian entry: row r of a block of a gait, and a point variable (col < OCP_NZ) of one of
 * the block's slots or the gait's local parameter col - OCP_NZ. */
typedef struct {
    int seg, blk, r, slot_i, col;
} ocp_jac_entry;

/* A Hessian entry (lower triangle). */
typedef enum {
    OCP_H_ZZ, /* point variables (lr, lc) of one point */
    OCP_H_PZ, /* local parameter lp and point variable lc of one point */
    OCP_H_PT, /* local parameter lp (> 0) and the gait's period, summed over its points */
    OCP_H_PP, /* global parameters (gp, gq), summed over the gaits that have both */
    OCP_H_OBJ /* point variables (lr, lc) of one point coupled by the electrical objective only */
} ocp_hess_kind;

typedef struct {
    ocp_hess_kind kind;
    int seg, point, lr, lc, lp, gp, gq;
} ocp_hess_entry;

/* One gait: its problem, its points and blocks, and what was evaluated at the current x. */
typedef struct {
    const ocp_problem *prob;
    double weight;
    int P, n_blocks;
    ocp_block *blocks;
    double *w_obj;         /* quadrature weight of |u_p|^2 */
    int x0, g0;            /* offsets of its points in x and of its rows in g */
    int jac_end, hess_end; /* its Jacobian and Hessian entries end there (they come in order) */
    int np;                /* its parameters: par[0] its period, then its free ones */
    int par[OCP_MAX_LOCAL];
    int has_stiffness, has_contact; /* which kinds of free parameters it has */
    /* At the current x: the model and contact at the parameters, per point f (4), f_z
     * (4 x 6), the contact's second derivatives (tau_qq, tau_qv, tau_vv per leg), f_p
     * (4 x np), the contact's full derivatives (2 per point, contact parameters only) and
     * the multiplier sums for the Hessian (4). */
    double value[OCP_MAX_LOCAL];
    double h; /* s, interval length T / (2N) */
    dyn_model model;
    dyn_contact contact;
    double *f, *fz, *tq, *fp, *mu_acc;
    dyn_tau_dp *tp;
} ocp_seg;

typedef struct {
    const ocp_method_type *method;
    ocp_objective objective;
    int N; /* intervals per gait */
    int n_seg;
    ocp_seg *seg;
    int n_par, ip0; /* parameters and the index of the first in x */
    ocp_param *par;
    int n, m;
    ocp_jac_entry *jac;
    int nnz_jac;
    ocp_hess_entry *hess;
    int nnz_hess;
} ocp_nlp;

/* What an NLP is built from: the gaits, their weights and periods, the parameter block. */
typedef struct {
    int n_seg;
    const ocp_problem *probs;
    const double *weights;
    int n_par;
    const ocp_param *par; /* periods first (par[g] gait g's), then free parameters */
    ocp_objective objective;
} ocp_nlp_spec;

/* Lays out the NLP of `spec` on N intervals of `method`. Returns 0, or -1 without memory. */
int ocp_nlp_build(ocp_nlp *nlp, const ocp_nlp_spec *spec, int N, const ocp_method_type *method);
void ocp_nlp_free(ocp_nlp *nlp);

/* Evaluation context of the callbacks: the NLP and the state of its evaluation. */
typedef struct {
    ocp_nlp *nlp;
    dyn_smoothing smooth;
    int exact;        /* 1: exact contact (2), for the defect report */
    int points_valid; /* the gaits' point arrays hold the values at the current x */
    int last_iter;
    const volatile sig_atomic_t *stop; /* from ocp_options */
    double deadline_ms;                /* from ocp_options, 0: none */
    int halted;                        /* the callback ended the solve: 1 stop flag, 2 deadline */
    const ocp_options *opt;            /* its progress callback; NULL: none */
    int stage;                         /* of the continuation, for the progress callback */
    double t0_ms, next_ms;             /* the solve's start, the next progress line's time */
} ocp_eval;

/* The problem (ocp_problem.c). */

/* Allocates the gaits' evaluation arrays. Returns 0 or -1. */
int ocp_eval_alloc(ocp_nlp *nlp);
void ocp_eval_free(ocp_nlp *nlp);

/* Evaluates every gait at x: the model and contact at the parameters, then the field and
 * its derivatives at every point. */
void ocp_eval_points(ocp_eval *E, const double *x);

/* The electrical objective's integrand at a point z of gait S (SPEC 10.2), W: the copper
 * loss plus the softplus (width sigma_p) of each actuator's power, its gradient in the
 * point's variables and its Hessian (lower triangle, [row][col] with row >= col). */
double ocp_electrical_point(const ocp_seg *S, const double *z, double sigma_p, double grad[OCP_NZ],
                            double hess[OCP_NZ][OCP_NZ]);

/* The parameter of key `key` and gait's own value in its problem (its default guess). */
double ocp_problem_base(const ocp_problem *prob, int key);

/* The boundary values of SPEC 4: x(0) and x(T/2) = S x(0). */
void ocp_problem_boundary(const ocp_problem *prob, double x0[4], double xN[4]);

/* Writes the natural-oscillation guess of every gait with period T_g (the parameter
 * guesses clamped into their bounds) into x. */
void ocp_natural_guess(const ocp_nlp *nlp, const dyn_smoothing *s, double *x);

/* The defects of all blocks at x into g. */
void ocp_defects(ocp_eval *E, const double *x, int new_x, double *g);

/* The period of gait s at x (s). */
double ocp_period(const ocp_nlp *nlp, int s, const double *x);

/* Fills res[s] (s over the gaits) from the solved point x (g: m numbers of workspace);
 * res[0]'s status, iterations and time set. Returns 0 or -1 without memory (ocp_solve.c). */
int ocp_store_results(ocp_eval *E, const ocp_options *opt, const double *x, double obj,
                      ocp_result *res, double *g);

/* The Ipopt binding (ocp_ipopt.c). */

/* An Ipopt problem with the bounds of the NLP and its callbacks; NULL if Ipopt refused. */
void *ocp_ipopt_create(const ocp_nlp *nlp, double u_max);

/* Sets the options of one stage (stage 0 is cold) with at most max_iter iterations. */
void ocp_ipopt_options(void *ip, const ocp_options *o, int stage, int max_iter);

/* Where options go: the C interface's problem or the C++ application (ocp_reopt_impl.h). */
typedef struct {
    void *h;
    void (*num)(void *h, const char *key, double v);
    void (*integer)(void *h, const char *key, int v);
    void (*str)(void *h, const char *key, const char *v);
} ocp_ipopt_setter;

/* The options of ocp_ipopt_options through a setter. */
void ocp_ipopt_set_options(const ocp_ipopt_setter *set, const ocp_options *o, int stage,
                           int max_iter);

/* The variable bounds of the NLP (its constraints are = 0). */
void ocp_ipopt_bounds(const ocp_nlp *nlp, double u_max, double *xl, double *xu);

/* The user scaling (in units of the gait) of the objective, the variables and constraints. */
void ocp_ipopt_scaling(const ocp_nlp *nlp, double *obj_scale, double *xs, double *gs);

/* The callbacks with plain types, ud an ocp_eval (for ocp_reopt_nlp). */
int ocp_ipopt_eval_f(void *ud, const double *x, int new_x, double *obj);
int ocp_ipopt_eval_grad_f(void *ud, const double *x, int new_x, double *grad);
int ocp_ipopt_eval_g(void *ud, const double *x, int new_x, double *g);
int ocp_ipopt_eval_jac_g(void *ud, const double *x, int new_x, int *iRow, int *jCol,
                         double *values);
int ocp_ipopt_eval_h(void *ud, const double *x, int new_x, double obj_factor, const double *lambda,
                     int new_lambda, int *iRow, int *jCol, double *values);
int ocp_ipopt_iteration(void *ud, int iter);

/* Overrides the stage's tolerance. */
void ocp_ipopt_set_tol(void *ip, double tol);

/* Solves; the point, multipliers and objective are updated in place. */
int ocp_ipopt_solve(void *ip, ocp_eval *E, double *x, double *g, double *obj, double *lambda,
                    double *z_L, double *z_U);
void ocp_ipopt_free(void *ip);

/* Name of an Ipopt return status. */
const char *ocp_ipopt_status_name(int s);

/* 1 when an Ipopt status counts as solved. */
int ocp_ipopt_solved(int s);

#endif
