/* The summary of a library: one row per gait (dsg_row) and the table of its columns, read
 * by the writers of summary.csv and analysis.csv, the printed tables, row_init and the
 * report page.
 *
 * Adding a summary column: add its field to dsg_row and one entry to dsg_summary_columns
 * in dsg_summary.c (after the existing ones, SPEC 9). A DSG_COL_NUM field starts as NaN,
 * DSG_COL_INT and DSG_COL_LONG at the entry's `init`, a DSG_COL_TEXT field (a char array)
 * as its `text_init`; the stage that computes it fills it in. */
#ifndef DSG_SUMMARY_H
#define DSG_SUMMARY_H

#include <stddef.h>
#include <stdio.h>

#include "dsg_config.h"
#include "dsg_status.h"

/* One row of the summary: NaN where a stage did not run or failed. */
typedef struct {
    /* The gait's config (so that a row alone is a summary line). */
    char gait[DSG_NAME_MAX];
    char type[16];
    double alpha; /* rad */
    double delta; /* fraction of alpha in contact */
    double gamma; /* N/m */
    double eps;   /* 1 - cos(delta alpha) */
    double F_max; /* N, 0 for a free gait, inf for jogging */
    char match[DSG_NAME_MAX];
    double leg_length; /* m */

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
    unsigned outputs; /* bit k: dsg_gait_outputs[k] was written for this gait */
    double track_period, track_err_rms, track_effort_rms; /* start scenario, last cycles */
    int track_settle_cycles;    /* first cycle of the start scenario under 2 % of alpha */
    double track_push_cycles;   /* cycles of T_opt until |q - q_ref| < 2 % alpha for good
                                 * after the push (NaN: not recovered) */
    double track_push_err_peak; /* rad, largest |q - q_ref| after the push */
    double track_mis_period, track_mis_err_rms, track_mis_effort_rms; /* mismatched plant */
    long track_rhs_evals, track_jac_evals, track_events, track_steps; /* CVODE, start scenario */
    int track_sim_cycles;
    double track_sim_ms;    /* wall time of the start scenario */
    char track_status[192]; /* "ok", "not_run", or what went wrong in a scenario */
    long sim_events, sim_steps, sim_rhs, sim_jac; /* CVODE, the omega_nl simulation */
    /* N m, the optimum with T fixed at 2 pi / omega_lin, omega_ql, omega_nl (SPEC 9.2) */
    double effort_at_lin, effort_at_ql, effort_at_nl;
    double stick_fraction; /* largest fraction of a natural cycle a leg spends stuck (SPEC 9.4) */
    /* Co-design (SPEC 9.1): the demanded period (s), the designed values per key (ocp_key
     * order; NaN where not free), the keys that ended on a bound, the minimum effort at the
     * demanded period on the config's robot (N m) and the % of it the design saves. */
    double design_period;
    double design_value[OCP_N_KEYS];
    char design_at_bound[80];
    double effort_config, design_saving;
    /* Largest modulus of the nontrivial Floquet multipliers of each cycle (SPEC 9.3), the
     * cycles with one on or outside the unit circle ("ff;nl", "" when none), and the cycles
     * whose orbit Newton did not close (their multipliers are those of the near-orbit). */
    double floquet_ff_max, floquet_nl_max, floquet_track_max;
    char floquet_unstable[32];
    char floquet_no_orbit[32];
    /* SPEC 10.1, 10.2: the actuation, and the energy of the optimal cycle: largest |actuator
     * torque| (N m), fraction of the cycle on u_max, positive actuator work per cycle (J),
     * its mean power (W), the mechanical cost of transport, with a motor the electrical
     * energy per cycle (J) and its cost of transport; the positive work per tracked cycle. */
    char actuation[8];
    double u_peak, u_at_bound, work_pos, power_mean, cot, energy_elec, cot_elec;
    double track_work_pos;
    /* The sampled controller's margins (SPEC 10.3): the lowest loop rate of the ladder
     * 2000 ... 62.5 Hz at which the start scenario still settles (Hz) and the longest
     * measurement delay of the ladder 0 ... 16 ms at 1 kHz (s); NaN where none does. */
    double ctl_rate_min, ctl_delay_max;
    /* The codes of status and track_status (dsg_status.h): what the pipeline decides on,
     * set with their texts (dsg_row_set_status), the texts being what the CSV shows. */
    dsg_status code, track_code;
    char hint[320];     /* what to change when the gait failed ("" when it did not) */
    char warnings[200]; /* measurements that did not settle, the gait still ok ("" none) */
    double wall_ms;     /* wall time of the whole gait (optimiser and simulations) */
    char status[192];   /* "ok" or a short reason (last: the shard test forges it there) */
} dsg_row;

typedef enum { DSG_COL_NUM, DSG_COL_INT, DSG_COL_LONG, DSG_COL_TEXT } dsg_col_type;

/* One column of summary.csv. */
typedef struct {
    const char *name;      /* header of the CSV file */
    const char *unit;      /* "" when the number has none */
    size_t field;          /* offsetof(dsg_row, ...) */
    size_t size;           /* sizeof the field */
    const char *print;     /* printf format in the table on stdout, NULL: not printed */
    const char *text_init; /* start value of a text field (NULL: "") */
    long init;             /* start value of an int or long field */
    dsg_col_type type;     /* of the field: double, int, long or a char array */
    int analysis;          /* 1: also a column of analysis.csv */
} dsg_summary_column;

extern const dsg_summary_column dsg_summary_columns[];
extern const int dsg_n_summary_columns;

/* A fresh row for gait gi of cfg: its config copied, every column at its start value. */
void dsg_row_init(dsg_row *row, const dsg_config *cfg, int gi);

/* The same for gait g alone. */
void dsg_row_init_gait(dsg_row *row, const dsg_gait *g);

/* The row's status: code's text, then detail (may be NULL); or a text from outside the
 * pipeline (the solver's status) and its code. */
void dsg_row_set_status(dsg_row *row, dsg_status code, const char *detail);
void dsg_row_set_status_text(dsg_row *row, const char *text);
void dsg_row_set_track_status(dsg_row *row, dsg_status code, const char *detail);

/* The row's codes from its texts (a row read from a shard part: its codes not trusted). */
void dsg_row_recode(dsg_row *row);

/* Column c of a row as CSV text (numbers at full precision, "nan" and "inf" spelled out). */
void dsg_put_column(FILE *f, const dsg_summary_column *c, const dsg_row *row);

/* Writes DIR/analysis.csv atomically. Returns 0, or -1 with a message. */
int dsg_write_analysis(const char *dir, const dsg_row *rows, int n_rows, char *err, size_t errlen);

/* Writes DIR/summary.csv atomically. Returns 0, or -1 with a message. */
int dsg_write_summary(const char *dir, const dsg_row *rows, int n_rows, char *err, size_t errlen);

/* The first stage that failed, as the progress line and the printed table say it: the
 * status, else "track:<track_status>" when tracking failed, else "ok". */
const char *dsg_row_outcome(const dsg_row *row, char *buf, size_t len);

/* One line of analysis.csv (analysis_only) or summary.csv: row's values, or the header
 * when row is NULL. */
void dsg_put_csv_line(FILE *f, int analysis_only, const dsg_row *row);

/* The analysis table on a stream, line by line as its rows come: the head (the linear modes
 * of the first gait's row, when there is one) and the row of gait gi. */
void dsg_print_analysis_head(FILE *out, const dsg_config *cfg, const dsg_row *first);
void dsg_print_analysis_row(FILE *out, const dsg_config *cfg, int gi, const dsg_row *row);

/* The columns with a print format, readable, on a stream (the solver's table). */
void dsg_print_summary(FILE *out, const dsg_row *rows, int n_rows);

/* 100 (omega - omega_lin) / omega_lin: one formula for every shift printed. */
double dsg_shift_percent(double omega, double omega_lin);

/* One line per hint ("GAIT: what to do: ...") and per warning ("GAIT: warning: ..."). */
void dsg_print_notes(FILE *out, const dsg_row *rows, int n_rows);

#endif
