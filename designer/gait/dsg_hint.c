#include "dsg_hint.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static int starts(const char *s, const char *prefix)
{
    return strncmp(s, prefix, strlen(prefix)) == 0;
}

int dsg_hint_wants_torque(const dsg_row *row)
{
    return starts(row->status, "ipopt:") &&
           strcmp(row->status, "ipopt:Maximum_Iterations_Exceeded") != 0;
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
             r->status + strlen("ipopt:"));
}

typedef struct {
    const char *prefix; /* of the status */
    const char *hint;
} status_hint;

/* The failures whose hint needs no number. */
static const status_hint fixed_hints[] = {
    {"ocp:time_budget", "the solve ran past ocp.time_budget (stage: optimum): raise it (s of "
                        "solving per gait)"},
    {"ocp:stopped", "the run was interrupted: run it again"},
    {"ocp:setup_failed", "the optimiser could not be set up (stage: optimum): out of memory; "
                         "or ocp.intervals too large"},
    {"design:invalid_robot", "the designed values make no valid robot (stage: design): narrow "
                             "the bounds under design.free"},
    {"design:", "the co-design solve failed (stage: design): widen the bounds under "
                "design.free; or change design.period (design.omega)"},
    {"sliding", "the legs slide in the natural oscillation (stage: natural oscillation): "
                "stiffer springs (model.leg_stiffness; model.hip_stiffness) or a smaller alpha"},
    {"sim:", "the simulation failed (stage: natural oscillation): try another sim.integrator "
             "or a looser sim.rtol"},
    {"analysis:contact_gain_exceeds_stiffness",
     "the contact's stiffness (N_df) exceeds the springs' (stage: analysis): raise "
     "model.leg_stiffness or lower F_w (gamma)"},
    {"analysis:", "the linear modes were not found (stage: analysis): model J; K and G must "
                  "give a positive-definite mass and stiffness"},
    {"resonance:", "the resonance curve failed (stage: resonance): analysis.resonance.points "
                   "0 turns it off"},
    {"floquet:", "the Floquet multipliers failed (stage: floquet): analysis.floquet false "
                 "turns them off"},
    {"io:", "a file could not be written: check the output directory (--out) and its free "
            "space"},
    {"worker:", "a worker process ended before its gait did: run again with --jobs 1 to see "
                "why"},
};

static void track_hint(const dsg_row *r, char *h, size_t n)
{
    const char *t = r->track_status;
    const char *scenario = starts(t, "push:")       ? "the push scenario"
                           : starts(t, "mismatch:") ? "the mismatched-plant scenario"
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
    const char *s = row->status;
    if (strcmp(s, "ok") == 0) {
        int tracked =
            strcmp(row->track_status, "ok") == 0 || strcmp(row->track_status, "not_run") == 0;
        if (!tracked)
            track_hint(row, h, n);
        return;
    }
    if (strcmp(s, "ocp:period_at_bound") == 0)
        period_hint(cfg, row, h, n);
    else if (strcmp(s, "ipopt:Maximum_Iterations_Exceeded") == 0)
        snprintf(h, n,
                 "Ipopt stopped at its iteration limit (%d per stage; stage: optimum): raise the "
                 "gait's max_iter (or ocp.max_iter)",
                 cfg->gaits[gi].max_iter);
    else if (starts(s, "ipopt:"))
        torque_hint(cfg, gi, need, row, h, n);
    else
        for (size_t k = 0; k < sizeof fixed_hints / sizeof fixed_hints[0]; k++)
            if (starts(s, fixed_hints[k].prefix)) {
                snprintf(h, n, "%s", fixed_hints[k].hint);
                break;
            }
    /* A hint is one CSV field. */
    for (char *p = h; *p; p++)
        if (*p == ',' || *p == '\n' || *p == '"')
            *p = *p == ',' ? ';' : ' ';
}
