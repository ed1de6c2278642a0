/* A transcription method (SPEC 4): how the mesh of one step becomes collocation points and
 * defect blocks, its quadrature of the objective and its own interpolant. Each method is one
 * file ending in one of these tables (GSL's gsl_odeiv2_step_type is the model); the problem,
 * the layout and the solver never ask which method they run. */
#ifndef OCP_METHOD_H
#define OCP_METHOD_H

#include "ocp_solve.h"

/* One collocation point's part in a defect block: c = sum a x_p + h sum b f(z_p). */
typedef struct {
    int point;
    double a; /* coefficient of the point's state */
    double b; /* coefficient of h f(z_p) */
} ocp_slot;

typedef struct {
    ocp_slot s[3];
    int n;
} ocp_block;

typedef struct {
    const char *name;
    /* Collocation points and defect blocks (4 rows each) of N intervals. */
    int (*points)(int N);
    int (*blocks)(int N);
    /* Fills the blocks and the quadrature weights w_p of the objective
     * (2/T) int_0^{T/2} |u|^2 dt = sum_p w_p |u_p|^2, h = T/(2N): w does not depend on T. */
    void (*build)(int N, ocp_block *blocks, double *w);
    /* State and control at s in [0, 1] of interval k of length h, from the points' states x,
     * fields f and controls u (rows of the given strides). */
    void (*interpolate)(const double *x, int x_stride, const double *f, const double *u,
                        int u_stride, int k, double h, double s, double xs[4], double us[2]);
    /* The defect multipliers of an Nc-interval solution carried over to Nf intervals; NULL:
     * the method has no coarse first stage. */
    void (*refine_multipliers)(int Nc, const double *lambda_c, int Nf, double *lambda_f);
} ocp_method_type;

extern const ocp_method_type ocp_hermite_simpson;
extern const ocp_method_type ocp_trapezoidal;

/* The table of a method. */
const ocp_method_type *ocp_method_get(ocp_method m);

#endif
