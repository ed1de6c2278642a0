/* Ipopt's C++ application behind a C interface (ocp_ipopt_reopt.cpp, private to ocp/): one
 * problem of fixed structure solved, then re-solved with other bounds and another start
 * (ReOptimizeTNLP with warm_start_same_structure), keeping Ipopt's set-up and MUMPS'
 * symbolic analysis across the solves. Plain C types only: the NLP is reached through the
 * callbacks (ocp_ipopt.c's, with its evaluation context as ud). */
#ifndef OCP_REOPT_H
#define OCP_REOPT_H

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    void *ud; /* handed to every callback */
    int n, m, nnz_jac, nnz_hess;
    const double *xl, *xu; /* variable bounds, read at every solve (the constraints are = 0) */
    double obj_scale;      /* user scaling of the objective, variables and constraints */
    const double *x_scale, *g_scale;
    /* Each returns 1 on success; iRow and jCol set (values NULL) the structure. */
    int (*f)(void *ud, const double *x, int new_x, double *obj);
    int (*grad_f)(void *ud, const double *x, int new_x, double *grad);
    int (*g)(void *ud, const double *x, int new_x, double *g);
    int (*jac_g)(void *ud, const double *x, int new_x, int *iRow, int *jCol, double *values);
    int (*h)(void *ud, const double *x, int new_x, double obj_factor, const double *lambda,
             int new_lambda, int *iRow, int *jCol, double *values);
    /* After each iteration: 1 to go on, 0 to stop the solve. */
    int (*iteration)(void *ud, int iter);
} ocp_reopt_nlp;

typedef struct ocp_reopt ocp_reopt;

/* The application for the NLP (its callbacks and arrays must outlive it); NULL if Ipopt
 * refused it or without memory. */
ocp_reopt *ocp_reopt_new(const ocp_reopt_nlp *nlp);
void ocp_reopt_free(ocp_reopt *r);

/* Options of the next solve. */
void ocp_reopt_num_option(ocp_reopt *r, const char *key, double v);
void ocp_reopt_int_option(ocp_reopt *r, const char *key, int v);
void ocp_reopt_str_option(ocp_reopt *r, const char *key, const char *v);

/* Solves from x and the multipliers (z_L, z_U, lambda), which the solution replaces, its
 * constraints into g and objective into *obj; the first call sets the structure up, the
 * later ones reuse it. Returns Ipopt's ApplicationReturnStatus. */
int ocp_reopt_solve(ocp_reopt *r, double *x, double *g, double *obj, double *lambda, double *z_L,
                    double *z_U);

#ifdef __cplusplus
}
#endif

#endif
