#include "dsg_status.h"

#include <stdio.h>
#include <string.h>

/* The exact texts of the CSV's status columns (SPEC 6, 9): an entry that is the prefix of
 * another comes after it, so that the longer text is found first. */
const dsg_status_entry dsg_status_table[DSG_N_STATUS] = {
    {"ok", DSG_STATUS_OK, 0},
    {"not_run", DSG_STATUS_NOT_RUN, 0},
    {"worker:crashed", DSG_STATUS_WORKER_CRASHED, 0},
    {"shard:missing", DSG_STATUS_SHARD_MISSING, 0},
    {"io:", DSG_STATUS_IO, 1},
    {"analysis:contact_gain_exceeds_stiffness", DSG_STATUS_ANALYSIS_GAIN, 0},
    {"analysis:", DSG_STATUS_ANALYSIS, 1},
    {"ocp:setup_failed", DSG_STATUS_OCP_SETUP_FAILED, 0},
    {"ocp:time_budget", DSG_STATUS_OCP_TIME_BUDGET, 0},
    {"ocp:stopped", DSG_STATUS_OCP_STOPPED, 0},
    {"ocp:period_at_bound", DSG_STATUS_OCP_PERIOD_AT_BOUND, 0},
    {"ipopt:Maximum_Iterations_Exceeded", DSG_STATUS_IPOPT_MAX_ITER, 0},
    {"ipopt:", DSG_STATUS_IPOPT, 1},
    {"design:invalid_robot", DSG_STATUS_DESIGN_INVALID_ROBOT, 0},
    {"design:", DSG_STATUS_DESIGN, 1},
    {"sliding", DSG_STATUS_SLIDING, 0},
    {"sim:", DSG_STATUS_SIM, 1},
    {"unsettled", DSG_STATUS_UNSETTLED, 0},
    {"push:", DSG_STATUS_PUSH, 1},
    {"mismatch:", DSG_STATUS_MISMATCH, 1},
    {"resonance:", DSG_STATUS_RESONANCE, 1},
    {"floquet:", DSG_STATUS_FLOQUET, 1},
    {"no_frequency", DSG_STATUS_NO_FREQUENCY, 0},
    {"", DSG_STATUS_OTHER, 1},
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
