/* Floquet multipliers of a solved gait (SPEC 9.3): three periodic orbits of the exact
 * model, each with its monodromy matrix (dyn_floquet.h): the optimal gait played open
 * loop (feed-forward torque in time), the natural oscillation with its gain held, and the
 * gait tracked by the entrainment controller. */
#ifndef DSG_FLOQUET_H
#define DSG_FLOQUET_H

#include "dsg_config.h"
#include "dsg_job.h"
#include "dsg_reference.h"
#include "dsg_summary.h"
#include "dyn_floquet.h"
#include "dyn_track.h"
#include "ocp_solve.h"

enum { DSG_FLOQUET_FF, DSG_FLOQUET_NL, DSG_FLOQUET_TRACK, DSG_FLOQUET_CYCLES };

/* The names of the cycles in DIR/<gait>_floquet.csv: ff, nl, track. */
extern const char *const dsg_floquet_cycle_names[DSG_FLOQUET_CYCLES];

/* The three loops and their orbits. The setups point into this struct: it stays where
 * dsg_floquet_gait filled it. */
typedef struct dsg_floquet {
    const ocp_result *gait;  /* the optimal gait the feed-forward plays */
    double t0;               /* s, where on the gait the forced cycle starts */
    dyn_natural_fb natural;  /* gain held */
    dsg_reference reference; /* the tracker's */
    dyn_tracker tracker;
    dyn_track_loop loop;
    dyn_sim_setup setup[DSG_FLOQUET_CYCLES];
    dyn_monodromy_options options[DSG_FLOQUET_CYCLES]; /* each cycle's monodromy */
    double shift[DSG_FLOQUET_CYCLES][DYN_SIM_NX];      /* x(T) - x0 on the orbit */
    int ran[DSG_FLOQUET_CYCLES];                       /* 1: cycle[k] holds an orbit */
    dyn_floquet cycle[DSG_FLOQUET_CYCLES];
} dsg_floquet;

/* The three orbits of the job's solved gait (res its optimum, row after dsg_natural_gait)
 * and their multipliers into fl, and the floquet_* columns of row. Returns DSG_STATUS_OK,
 * or the row's status code when a loop could not be set up (row->status says why). */
dsg_status dsg_floquet_gait(const dsg_job *job, const ocp_result *res, dsg_row *row,
                            dsg_floquet *fl);

/* Releases what dsg_floquet_gait allocated in fl. */
void dsg_floquet_free(dsg_floquet *fl);

#endif
