#include "dsg_job.h"

dsg_job dsg_job_of(const dsg_config *cfg, int gi)
{
    dsg_job j = {.gait = &cfg->gaits[gi],
                 .control = &cfg->control,
                 .resonance = &cfg->resonance,
                 .sim_integrator = cfg->sim_integrator,
                 .sim_rtol = cfg->sim_rtol,
                 .floquet = cfg->floquet,
                 .margins = cfg->margins,
                 .stop = cfg->stop,
                 .ocp = cfg->ocp};
    j.ocp.stop = cfg->stop;
    return j;
}

ocp_options dsg_job_options(const dsg_job *job)
{
    ocp_options o = job->ocp;
    o.u_max = job->gait->u_max;
    o.max_iter = job->gait->max_iter;
    return o;
}
