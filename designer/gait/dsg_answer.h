/* The answer of each gait, as the printed table and the report page lead with it: the
 * frequency shifts, the optimum and what missing it costs, the tracking, the stability in
 * words; and for a design the designed values with their bounds and the saving. */
#ifndef DSG_ANSWER_H
#define DSG_ANSWER_H

#include <stdio.h>

#include "dsg_config.h"
#include "dsg_summary.h"

typedef struct {
    double shift_ql, shift_nl; /* %, omega_ql and omega_nl against omega_lin */
    double excess_lin;         /* %, the effort at omega_lin above the optimum's */
    double err_pct;            /* the tracking error (RMS), % of alpha */
    double multiplier;         /* the tracked loop's largest Floquet multiplier */
    const char *stability;     /* "stable", "unstable", or "-" (not computed) */
} dsg_answer;

/* The answer of row r (NaN where a stage did not run or failed). */
void dsg_answer_of(const dsg_row *r, dsg_answer *a);

/* What the stability column means, for the notes under a table and the page. */
extern const char dsg_stability_meaning[];

/* The gait of cfg named name, -1 when none (a shard's rows are a part of the library). */
int dsg_gait_named(const dsg_config *cfg, const char *name);

/* One line of a designed gait: the values with their units and bounds (those on a bound
 * marked), the demanded period and the saving against the config's robot; "" when the gait
 * has no design. */
void dsg_design_line(const dsg_config *cfg, const dsg_row *r, char *buf, size_t len);

/* The headline table on a stream: one line per row, in the order given. */
void dsg_print_answers(FILE *out, const dsg_config *cfg, const dsg_row *rows, int n_rows);

/* The whole printed result: the headline, its notes (design, what to do, warnings) and the
 * solver's columns (dsg_print_summary). */
void dsg_print_results(FILE *out, const dsg_config *cfg, const dsg_row *rows, int n_rows);

#endif
