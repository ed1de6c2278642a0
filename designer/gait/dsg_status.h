/* What became of a gait, stage by stage: the code the pipeline decides on, and the text the
 * CSV's status and track_status columns show (one table, dsg_status.c). A status of a kind
 * marked "prefix" is its text followed by the details (the solver's status, the system's
 * reason). */
#ifndef DSG_STATUS_H
#define DSG_STATUS_H

#include <stddef.h>

#include "dyn_sim.h"
#include "ocp_solve.h"

typedef enum {
    DSG_STATUS_OK,                   /* "ok" */
    DSG_STATUS_NOT_RUN,              /* "not_run": a gait (or its tracking) that never ran */
    DSG_STATUS_WORKER_CRASHED,       /* "worker:crashed" */
    DSG_STATUS_SHARD_MISSING,        /* "shard:missing" */
    DSG_STATUS_IO,                   /* prefix "io:" (the file and the system's reason) */
    DSG_STATUS_ANALYSIS_GAIN,        /* "analysis:contact_gain_exceeds_stiffness" */
    DSG_STATUS_ANALYSIS,             /* prefix "analysis:" */
    DSG_STATUS_OCP_SETUP_FAILED,     /* "ocp:setup_failed" */
    DSG_STATUS_OCP_TIME_BUDGET,      /* "ocp:time_budget" */
    DSG_STATUS_OCP_STOPPED,          /* "ocp:stopped" */
    DSG_STATUS_OCP_PERIOD_AT_BOUND,  /* "ocp:period_at_bound" */
    DSG_STATUS_IPOPT_MAX_ITER,       /* "ipopt:Maximum_Iterations_Exceeded" */
    DSG_STATUS_IPOPT,                /* prefix "ipopt:" (Ipopt's return status) */
    DSG_STATUS_DESIGN_INVALID_ROBOT, /* "design:invalid_robot" */
    DSG_STATUS_DESIGN,               /* prefix "design:" (the design solve's status) */
    DSG_STATUS_SLIDING,              /* "sliding" */
    DSG_STATUS_SIM,                  /* prefix "sim:" (dyn_sim_status_text, its message) */
    DSG_STATUS_UNSETTLED,            /* "unsettled": the start scenario did not settle */
    DSG_STATUS_PUSH,                 /* prefix "push:" (the push scenario's simulation) */
    DSG_STATUS_MISMATCH,             /* prefix "mismatch:" (the mismatched plant's) */
    DSG_STATUS_RESONANCE,            /* prefix "resonance:" */
    DSG_STATUS_FLOQUET,              /* prefix "floquet:" */
    DSG_STATUS_NO_FREQUENCY,         /* "no_frequency": a resonance point of no frequency */
    DSG_STATUS_OTHER,                /* any other text (a part written by another build) */
    DSG_N_STATUS
} dsg_status;

/* One entry of the table: the text, its code, and whether details follow the text. */
typedef struct {
    const char *text;
    dsg_status code;
    int prefix;
} dsg_status_entry;

/* The table, in the order of the enum (dsg_status_table[c].code == c). */
extern const dsg_status_entry dsg_status_table[DSG_N_STATUS];

/* The text of code c (of a prefix kind: the prefix). */
const char *dsg_status_text(dsg_status c);

/* The code of a status text: the entry whose text it is, or that it starts with (a prefix
 * kind); DSG_STATUS_OTHER when none. Texts from outside the pipeline (the solver's, a
 * shard part's) become codes here and only here. */
dsg_status dsg_status_parse(const char *text);

/* The code of a simulation's status (DYN_SIM_OK: ok, sliding, else sim:). */
dsg_status dsg_status_of_sim(dyn_sim_status s);

/* The code of a solve's status_text. */
dsg_status dsg_status_of_solve(const ocp_result *r);

/* 1 when tracking did not fail: it was ok or did not run. */
int dsg_status_tracked(dsg_status track);

/* 1 for the solver's halts: the time budget or a stop (the numbers are no results). */
int dsg_status_halted(dsg_status c);

/* Writes code c's text, then `detail` (may be NULL) into buf of len bytes. Returns c. */
dsg_status dsg_status_write(char *buf, size_t len, dsg_status c, const char *detail);

#endif
