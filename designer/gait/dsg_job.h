/* The job of one gait's stages (optimise, design, natural oscillation, track, resonance,
 * floquet, energy): the gait, the library's settings they share and the solver's options,
 * built once by the caller (dsg_run_gait) and read by every stage. */
#ifndef DSG_JOB_H
#define DSG_JOB_H

#include <signal.h>

#include "dsg_config.h"
#include "ocp_solve.h"

typedef struct {
    const dsg_gait *gait; /* the gait (of a co-design: the designed robot's) */
    /* The library's settings the stages share. */
    const dsg_control *control;
    const dsg_resonance_band *resonance;
    const dyn_sim_integrator *sim_integrator; /* NULL: the default */
    double sim_rtol;                          /* 0: the simulations' defaults */
    int floquet, margins;                     /* 1: the stage runs (analysis.floquet, margins) */
    const volatile sig_atomic_t *stop;        /* the run's stop flag (may be NULL) */
    /* The library's solver options with the caller's deadline, stop flag and progress
     * callback; each solve takes the gait's u_max and max_iter (dsg_job_options). */
    ocp_options ocp;
} dsg_job;

/* The job of gait gi of cfg: cfg's settings and solver options, the solves stopped by
 * cfg->stop, no deadline or progress beyond cfg->ocp's. */
dsg_job dsg_job_of(const dsg_config *cfg, int gi);

/* The job's solver options with its gait's torque bound and iterations. */
ocp_options dsg_job_options(const dsg_job *job);

#endif
