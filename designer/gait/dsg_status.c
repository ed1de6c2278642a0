#include "dsg_status.h"

#include <stdio.h>
#include <string.h>

/* The exact texts of the CSV's status columns (SPEC 6, 9): an entry that is the prefix of
 * another comes after it, so that the longer text is found first. */
const dsg_status_entry dsg_status_table[DSG_N_STATUS] = {
    {DSG_STATUS_OK, "ok", 0},
    {DSG_STATUS_NOT_RUN, "not_run", 0},
    {DSG_STATUS_WORKER_CRASHED, "worker:crashed", 0},
    {DSG_STATUS_SHARD_MISSING, "shard:missing", 0},
    {DSG_STATUS_IO, "io:", 1},
    {DSG_STATUS_ANALYSIS_GAIN, "analysis:contact_gain_exceeds_stiffness", 0},
    {DSG_STATUS_ANALYSIS, "analysis:", 1},
    {DSG_STATUS_OCP_SETUP_FAILED, "ocp:setup_failed", 0},
    {DSG_STATUS_OCP_TIME_BUDGET, "ocp:time_budget", 0},
    {DSG_STATUS_OCP_STOPPED, "ocp:stopped", 0},
    {DSG_STATUS_OCP_PERIOD_AT_BOUND, "ocp:period_at_bound", 0},
    {DSG_STATUS_IPOPT_MAX_ITER, "ipopt:Maximum_Iterations_Exceeded", 0},
    {DSG_STATUS_IPOPT, "ipopt:", 1},
    {DSG_STATUS_DESIGN_INVALID_ROBOT, "design:invalid_robot", 0},
    {DSG_STATUS_DESIGN, "design:", 1},
    {DSG_STATUS_SLIDING, "sliding", 0},
    {DSG_STATUS_SIM, "sim:", 1},
    {DSG_STATUS_UNSETTLED, "unsettled", 0},
    {DSG_STATUS_PUSH, "push:", 1},
    {DSG_STATUS_MISMATCH, "mismatch:", 1},
    {DSG_STATUS_RESONANCE, "resonance:", 1},
    {DSG_STATUS_FLOQUET, "floquet:", 1},
    {DSG_STATUS_NO_FREQUENCY, "no_frequency", 0},
    {DSG_STATUS_OTHER, "", 1},
};

const char *dsg_status_text(dsg_status c)
{
    return c >= 0 && c < DSG_N_STATUS ? dsg_status_table[c].text : "";
}

dsg_status dsg_status_parse(const char *text)
{
    for (int k = 0; k < DSG_N_STATUS; k++) {
        const dsg_status_entry *e = &dsg_status_table[k];
        size_t n = strlen(e->text);
        if (e->prefix ? strncmp(text, e->text, n) == 0 : strcmp(text, e->text) == 0)
            return e->code;
    }
    return DSG_STATUS_OTHER;
}

dsg_status dsg_status_of_sim(dyn_sim_status s)
{
    return s == DYN_SIM_OK        ? DSG_STATUS_OK
           : s == DYN_SIM_SLIDING ? DSG_STATUS_SLIDING
                                  : DSG_STATUS_SIM;
}

dsg_status dsg_status_of_solve(const ocp_result *r)
{
    return dsg_status_parse(r->status_text);
}

int dsg_status_tracked(dsg_status track)
{
    return track == DSG_STATUS_OK || track == DSG_STATUS_NOT_RUN;
}

int dsg_status_halted(dsg_status c)
{
    return c == DSG_STATUS_OCP_TIME_BUDGET || c == DSG_STATUS_OCP_STOPPED;
}

dsg_status dsg_status_write(char *buf, size_t len, dsg_status c, const char *detail)
{
    snprintf(buf, len, "%s%s", dsg_status_text(c), detail ? detail : "");
    return c;
}
