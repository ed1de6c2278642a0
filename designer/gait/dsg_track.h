/* The entrainment-controller scenarios of SPEC 5.2 for one optimal gait: start, push and
 * model mismatch, and their summary figures. */
#ifndef DSG_TRACK_H
#define DSG_TRACK_H

#include "dsg_config.h"
#include "dsg_job.h"
#include "dsg_reference.h"
#include "dsg_summary.h"
#include "dyn_track.h"
#include "gaitctl.h"
#include "ocp_solve.h"

/* The margins' ladders as they ran (SPEC 10.3): the loop rates without delay, then the
 * delays at 1 kHz, each rung with its outcome and the figures it was judged by. */
enum { DSG_MARGIN_RUNGS = 13 };
typedef struct {
    int delay;           /* 0: a rate rung (value in Hz), 1: a delay rung (s) */
    double value;        /* Hz or s */
    int settled;         /* by the criterion of dsg_track_settles */
    double worst_period; /* largest |period - T_opt| / T_opt from the 10th cycle (NaN: the
                          * scenario did not run its cycles) */
    double err_rms;      /* rad, tracking error of the last five cycles */
} dsg_margin_rung;

typedef struct {
    int n;
    dsg_margin_rung rung[DSG_MARGIN_RUNGS];
} dsg_margins;

/* The entrainment controller of gait g (row: its analysis) on the reference ref of its
 * solved gait: the default gains, or the control's, playing back ref by phase (ref must
 * outlive tr). */
void dsg_tracker(const dsg_gait *g, const dsg_control *control, const dsg_row *row,
                 const dsg_reference *ref, dyn_tracker *tr);

/* The tracker tr on the reference ref as the runtime's gait (runtime/gaitctl.h), with the
 * tracker's actuation and its bound: g points into ref's splines (ref must outlive g). */
void dsg_track_runtime_gait(const dyn_tracker *tr, const dsg_reference *ref,
                            struct gaitctl_gait *g);

/* The start scenario of the job's gait (solved as res, analysed into row): from q = (0.1, -0.1) at
 * rest, the oscillator at omega_ql and at the phase of that state (a forward extreme of leg
 * 1, where the gait starts), for 40 cycles of T_opt; continuous (sampling NULL). */
dyn_track_scenario dsg_track_start_scenario(const dsg_job *job, const ocp_result *res,
                                            const dsg_row *row);

/* 1 when the job's gait's start scenario settles with the controller sampled at rate (Hz) on
 * measurements delay (s) old, by the margins' criterion of SPEC 10.3 (every period from the
 * 10th cycle within 0.2 % of T_opt, the last five cycles' tracking error under 2 % of alpha);
 * 0 when it does not, -1 when it cannot be set up. */
int dsg_track_settles(const dsg_job *job, const ocp_result *res, const dsg_row *row, double rate,
                      double delay);

/* Runs the scenarios on the solved gait res (the job's gait) into row; start receives the start
 * scenario's run for the gait's files (released by the caller with dyn_track_run_free;
 * empty when it could not be set up), margins the ladders of ctl_rate_min and
 * ctl_delay_max (n 0 when analysis.margins is off or the start scenario failed). Returns
 * DSG_STATUS_OK, or row->track_code when the start scenario could not run to its end. */
dsg_status dsg_track_gait(const dsg_job *job, const ocp_result *res, dsg_row *row,
                          dyn_track_run *start, dsg_margins *margins);

#endif
