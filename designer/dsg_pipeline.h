/* The library pipeline: for each gait, natural frequencies (SPEC 3), the optimal gait
 * (SPEC 4), and the files and tables of SPEC 6. */
#ifndef DSG_PIPELINE_H
#define DSG_PIPELINE_H

#include <stdio.h>

#include "dsg_config.h"
#include "ocp_solve.h"

/* One row of the summary: NaN where a stage did not run or failed. */
typedef struct {
    double area;          /* N rad */
    double N_df;          /* N m/rad */
    double omega_lin;     /* rad/s, gait mode */
    double omega_inphase; /* rad/s, the other (in-phase) linear mode */
    double omega_ql;      /* rad/s */
    double mode_ql[2];    /* gait mode shape of the quasi-linear model */
    double omega_nl, amp_nl;
    double nl_spread; /* relative spread of the omega_nl cycles (0: one periodic orbit) */
    double omega_opt, T_opt, effort_rms, solve_ms, defect_exact;
    int iterations;
    double track_period, track_err_rms, track_effort_rms; /* start scenario, last cycles */
    int track_settle_cycles;    /* first cycle of the start scenario under 2 % of alpha */
    double track_push_cycles;   /* cycles of T_opt until |q - q_ref| < 2 % alpha for good
                                 * after the push (NaN: not recovered) */
    double track_push_err_peak; /* rad, largest |q - q_ref| after the push */
    double track_mis_period, track_mis_err_rms, track_mis_effort_rms; /* mismatched plant */
    long track_rhs_evals, track_jac_evals, track_events, track_steps; /* CVODE, start scenario */
    int track_sim_cycles;
    double track_sim_ms;                          /* wall time of the start scenario */
    char track_status[48];                        /* "ok" or what went wrong in a scenario */
    long sim_events, sim_steps, sim_rhs, sim_jac; /* CVODE, the omega_nl simulation */
    double wall_ms;  /* wall time of the whole gait (optimiser and simulations) */
    char status[96]; /* "ok" or a short reason */
} dsg_row;

/* Natural-frequency analysis of gait gi into row. Returns 0, or -1 (row->status says why). */
int dsg_analyze_gait(const dsg_config *cfg, int gi, dsg_row *row);

/* The optimiser's problem for analysed gait gi: plant, contact, the quasi-linear
 * oscillation as guess. */
ocp_problem dsg_ocp_problem(const dsg_config *cfg, int gi, const dsg_row *row);

/* Optimal gait of gait gi (after dsg_analyze_gait); writes DIR/<gait>.csv. Returns 0 when
 * the gait is done, 1 when it failed (row->status says why). `warm` may be NULL. */
int dsg_optimise_gait(const dsg_config *cfg, int gi, const char *dir, const ocp_warm *warm,
                      dsg_row *row, ocp_result *res);

/* omega_nl and amp_nl of gait gi by simulating the natural-oscillation feedback (SPEC 5.1)
 * with the exact contact. Returns 0, or 1 with the reason in row->status. */
int dsg_natural_gait(const dsg_config *cfg, int gi, dsg_row *row);

/* The entrainment controller's scenarios (SPEC 5.2) on the solved gait res; writes
 * DIR/<gait>_track.csv. Returns 0, or 1 when the start scenario could not run. */
int dsg_track_gait(const dsg_config *cfg, int gi, const char *dir, const ocp_result *res,
                   dsg_row *row);

/* The whole pipeline for one analysed gait: optimal gait, omega_nl, controller. `warm`
 * (may be NULL) starts the optimiser from a neighbour's solution; `warm_out` (may be NULL)
 * receives this one's when it solved. Returns 0 when done, 1 when it failed. */
int dsg_run_gait(const dsg_config *cfg, int gi, const char *dir, const ocp_warm *warm, dsg_row *row,
                 ocp_warm *warm_out);

/* The status text of a simulation that ended with s ("sliding", "sim:limit", ...), or
 * if_ok when it ran to its end. */
const char *dsg_sim_reason(int s, const char *if_ok);

/* Writes DIR/analysis.csv atomically. Returns 0, or -1 with a message. */
int dsg_write_analysis(const char *dir, const dsg_config *cfg, const dsg_row *rows, char *err,
                       size_t errlen);

/* Writes DIR/summary.csv atomically. Returns 0, or -1 with a message. */
int dsg_write_summary(const char *dir, const dsg_config *cfg, const dsg_row *rows, int n_rows,
                      char *err, size_t errlen);

/* Writes one full cycle of a solved gait to DIR/<name>.csv (SPEC 6). */
int dsg_write_gait_csv(const char *dir, const char *name, const dsg_gait *g, const ocp_result *res,
                       char *err, size_t errlen);

/* Readable tables on a stream. */
void dsg_print_analysis(FILE *out, const dsg_config *cfg, const dsg_row *rows);
void dsg_print_summary(FILE *out, const dsg_config *cfg, const dsg_row *rows, int n_rows);

#endif
