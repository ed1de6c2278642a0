/* The resonance curve of a gait (SPEC 9.2): the minimum effort with the period held fixed,
 * over a band of frequencies around omega_opt, by warm-started continuation in T. */
#ifndef DSG_RESONANCE_H
#define DSG_RESONANCE_H

#include <stddef.h>

#include "dsg_config.h"
#include "dsg_job.h"
#include "dsg_summary.h"
#include "ocp_solve.h"

/* One fixed-period optimum. */
typedef struct {
    double omega;         /* rad/s, 2 pi / T */
    double T;             /* s */
    double effort_rms;    /* N m; NaN when the solve failed */
    double work_pos, cot; /* J per cycle and the cost of transport (SPEC 10.2); NaN: failed */
    double solve_ms;      /* wall time of the solve */
    int iterations;       /* Ipopt iterations, retries included */
    dsg_status code;      /* of status_text */
    char status_text[64]; /* "ok" or "ipopt:<status>" */
} dsg_resonance_point;

/* Solves the fixed-period optimum at each of the n frequencies omega[] (ascending, rad/s)
 * by continuation from `optimum` (the free-period optimum, whose warm start must match `opt`'s
 * mesh): the point nearest omega_opt first, then outward in both directions, each started
 * from the predictor (below) through the last solved points on its side; then each of the
 * n_extra frequencies extra[] from the nearest solved points, in steps no longer than the
 * grid's spacing (n = 0: from the optimum in steps of 1 % of omega_opt). A warm solve that
 * fails is retried from the last solved point, then cold. Returns 0, or -1 on a setup
 * failure (message in err). */
int dsg_resonance_solve(const ocp_problem *prob, const ocp_options *opt, const ocp_result *optimum,
                        int n, const double *omega, dsg_resonance_point *pts, int n_extra,
                        const double *extra, dsg_resonance_point *extra_pts, char *err,
                        size_t errlen);

/* Each point of the continuation starts from the polynomial of this degree in T through
 * the last solved points, primal and dual (0: from the last point; the benchmark compares). */
enum { DSG_RESONANCE_ORDER = 3, DSG_RESONANCE_MAX_ORDER = 3 };

/* dsg_resonance_solve with the predictor's degree `order` (0 to DSG_RESONANCE_MAX_ORDER). */
int dsg_resonance_solve_with(int order, const ocp_problem *prob, const ocp_options *opt,
                             const ocp_result *optimum, int n, const double *omega,
                             dsg_resonance_point *pts, int n_extra, const double *extra,
                             dsg_resonance_point *extra_pts, char *err, size_t errlen);

/* The band of SPEC 9.2: n frequencies from `from` to `to` times omega_opt, spaced evenly. */
void dsg_resonance_grid(double omega_opt, double from, double to, int n, double *omega);

/* A gait's curve on its band: n points (0 when the band is off). */
typedef struct {
    int n;
    dsg_resonance_point *pts;
} dsg_resonance_curve;

/* The resonance curve of the job's solved gait (res: its free-period optimum) on the job's
 * band into curve, and row->effort_at_lin, _ql, _nl (after dsg_natural_gait). Returns
 * DSG_STATUS_OK, or the row's status code when it could not run (row->status says why). A
 * band of 0 points does nothing. curve is released by dsg_resonance_curve_free either way. */
dsg_status dsg_resonance_gait(const dsg_job *job, const ocp_result *res, dsg_row *row,
                              dsg_resonance_curve *curve);

void dsg_resonance_curve_free(dsg_resonance_curve *curve);

#endif
