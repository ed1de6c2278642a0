#include "dsg_hint.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

int dsg_hint_wants_torque(const dsg_row *row)
{
    return row->code == DSG_STATUS_IPOPT; /* not DSG_STATUS_IPOPT_MAX_ITER */
}

void dsg_row_blank_failed_solve(dsg_row *row)
{
    row->omega_opt = row->T_opt = row->effort_rms = NAN;
}

/* The optimum on the period bracket: which bound, and the period omega_ql predicts. */
static void period_hint(const dsg_config *cfg, const dsg_row *r, char *h, size_t n)
{
    double T_ql = 2.0 * M_PI / r->omega_ql;
    double lo = isnan(cfg->ocp.period_min) ? 0.5 * T_ql : cfg->ocp.period_min;
    double hi = isnan(cfg->ocp.period_max) ? 2.0 * T_ql : cfg->ocp.period_max;
    int low = fabs(r->T_opt - lo) <= fabs(r->T_opt - hi);
    const char *key = low ? "ocp.period_min" : "ocp.period_max";
    int given = low ? !isnan(cfg->ocp.period_min) : !isnan(cfg->ocp.period_max);
    int inside = T_ql > lo && T_ql < hi;
    snprintf(h, n,
             "the optimum sits on the %s bound of the period bracket (%s %.4g s%s); omega_ql "
             "predicts T = %.4g s%s: %s %s",
             low ? "lower" : "upper", key, low ? lo : hi, given ? "" : ", its default", T_ql,
             inside ? " inside the bracket and the optimum lies beyond it" : " outside the bracket",
             low ? "lower" : "raise", key);
}

static void torque_hint(const dsg_config *cfg, int gi, const dsg_need *need, const dsg_row *r,
                        char *h, size_t n)
{
    double u_max = cfg->gaits[gi].u_max;
    if (need && need->peak > u_max * (1.0 + 1e-9)) {
        snprintf(h, n,
                 "u_max %.4g N m is below the torque this gait needs (peak %.4g N m; RMS %.4g N m "
                 "without the bound): raise the gait's u_max (or actuation.u_max) above %.4g",
                 u_max, need->peak, need->rms, need->peak);
        return;
    }
    snprintf(h, n,
             "the optimiser did not converge (%s; stage: optimum): try more ocp.intervals; "
             "another ocp.smoothing schedule or a smaller alpha",
             r->status + strlen(dsg_status_text(DSG_STATUS_IPOPT)));
}

typedef struct {
    dsg_status code;
    const char *hint;
} status_hint;

/* The failures whose hint needs no number. */
static const status_hint fixed_hints[] = {
    {DSG_STATUS_OCP_TIME_BUDGET,
     "the solve ran past ocp.time_budget (stage: optimum): raise it (s of "
     "solving per gait)"},
    {DSG_STATUS_OCP_STOPPED, "the run was interrupted: run it again"},
    {DSG_STATUS_OCP_SETUP_FAILED,
     "the optimiser could not be set up (stage: optimum): out of memory; "
     "or ocp.intervals too large"},
    {DSG_STATUS_DESIGN_INVALID_ROBOT,
     "the designed values make no valid robot (stage: design): narrow "
     "the bounds under design.free"},
    {DSG_STATUS_DESIGN, "the co-design solve failed (stage: design): widen the bounds under "
                        "design.free; or change design.period (design.omega)"},
    {DSG_STATUS_SLIDING,
     "the legs slide in the natural oscillation (stage: natural oscillation): "
     "stiffer springs (model.leg_stiffness; model.hip_stiffness) or a smaller alpha"},
    {DSG_STATUS_SIM,
     "the simulation failed (stage: natural oscillation): try another sim.integrator "
     "or a looser sim.rtol"},
    {DSG_STATUS_ANALYSIS_GAIN,
     "the contact's stiffness (N_df) exceeds the springs' (stage: analysis): raise "
     "model.leg_stiffness or lower F_w (gamma)"},
    {DSG_STATUS_ANALYSIS,
     "the linear modes were not found (stage: analysis): model J; K and G must "
     "give a positive-definite mass and stiffness"},
    {DSG_STATUS_RESONANCE,
     "the resonance curve failed (stage: resonance): analysis.resonance.points "
     "0 turns it off"},
    {DSG_STATUS_FLOQUET, "the Floquet multipliers failed (stage: floquet): analysis.floquet false "
                         "turns them off"},
    {DSG_STATUS_IO, "a file could not be written: check the output directory (--out) and its free "
                    "space"},
    {DSG_STATUS_WORKER_CRASHED,
     "a worker process ended before its gait did: run again with --jobs 1 to see "
     "why"},
};

static void track_hint(const dsg_row *r, char *h, size_t n)
{
    const char *t = r->track_status;
    const char *scenario = r->track_code == DSG_STATUS_PUSH       ? "the push scenario"
                           : r->track_code == DSG_STATUS_MISMATCH ? "the mismatched-plant scenario"
                                                                  : "the start scenario";
    snprintf(h, n,
             "the entrainment controller did not hold the gait in %s (%s; stage: tracking): "
             "tune control.kp; control.kd; control.k_phase and control.k_freq",
             scenario, t);
}

void dsg_row_hint(const dsg_config *cfg, int gi, const dsg_need *need, dsg_row *row)
{
    char *h = row->hint;
    size_t n = sizeof row->hint;
    h[0] = '\0';
    dsg_status s = row->code;
    if (s == DSG_STATUS_OK) {
        if (!dsg_status_tracked(row->track_code))
            track_hint(row, h, n);
        return;
    }
    if (s == DSG_STATUS_OCP_PERIOD_AT_BOUND)
        period_hint(cfg, row, h, n);
    else if (s == DSG_STATUS_IPOPT_MAX_ITER)
        snprintf(h, n,
                 "Ipopt stopped at its iteration limit (%d per stage; stage: optimum): raise the "
                 "gait's max_iter (or ocp.max_iter)",
                 cfg->gaits[gi].max_iter);
    else if (s == DSG_STATUS_IPOPT)
        torque_hint(cfg, gi, need, row, h, n);
    else
        for (size_t k = 0; k < sizeof fixed_hints / sizeof fixed_hints[0]; k++)
            if (s == fixed_hints[k].code) {
                snprintf(h, n, "%s", fixed_hints[k].hint);
                break;
            }
    /* A hint is one CSV field. */
    for (char *p = h; *p; p++)
        if (*p == ',' || *p == '\n' || *p == '"')
            *p = *p == ',' ? ';' : ' ';
}
