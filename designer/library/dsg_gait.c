#include "dsg_gait.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "dsg_design.h"
#include "dsg_energy.h"
#include "dsg_floquet.h"
#include "dsg_freq.h"
#include "dsg_hint.h"
#include "dsg_optimise.h"
#include "dsg_outputs.h"
#include "dsg_resonance.h"
#include "dsg_track.h"

/* The line a long solve prints (ocp_options.progress): gait, stage, iteration, time. */
typedef struct {
    FILE *f;
    const char *gait;
} solve_news;

static void say_still_solving(void *ctx, int stage, int n_stages, int iteration, double elapsed_ms)
{
    const solve_news *n = ctx;
    fprintf(n->f, "  %s: still solving: optimum, stage %d of %d, iteration %d, %.1f s\n", n->gait,
            stage + 1, n_stages, iteration, 1e-3 * elapsed_ms);
    fflush(n->f);
}

int dsg_run_gait(const dsg_config *cfg_in, int gi, const char *dir, const ocp_warm *warm,
                 dsg_row *row, ocp_warm *warm_out)
{
    /* The gait's solves share one time budget and stop with the run. */
    dsg_config gait_cfg = *cfg_in;
    const dsg_config *cfg = &gait_cfg;
    gait_cfg.ocp.stop = cfg_in->stop;
    gait_cfg.ocp.deadline_ms =
        cfg_in->ocp.time_budget > 0.0 ? ocp_clock_ms() + 1e3 * cfg_in->ocp.time_budget : 0.0;
    solve_news news = {.f = cfg_in->progress, .gait = cfg_in->gaits[gi].name};
    if (news.f && cfg_in->progress_ms > 0.0) {
        gait_cfg.ocp.progress = say_still_solving;
        gait_cfg.ocp.progress_ctx = &news;
        gait_cfg.ocp.progress_ms = cfg_in->progress_ms;
    }
    const int gi_config = gi; /* gi of cfg_in: a design's view calls its gait 0 */
    if (row->code != DSG_STATUS_OK) {
        dsg_row_hint(cfg_in, gi, NULL, row);
        dsg_remove_gait_outputs(dir, row->gait);
        return 1;
    }
    ocp_result res;
    int failed;
    dsg_designed designed;
    if (cfg->gaits[gi].design.active) {
        /* Co-design: the rest of the pipeline runs on the designed robot (gait 0 of its view). */
        failed = dsg_design_gait(cfg, gi, warm, row, &res, &designed);
        cfg = &designed.cfg;
        gi = 0;
    } else {
        failed = dsg_optimise_gait(cfg, gi, warm, row, &res);
    }
    if (failed && warm && !cfg->gaits[gi].design.active && !ocp_halted(&cfg->ocp)) {
        /* A neighbour's solution can be a poor start (far from this gait, or infeasible
         * for it): the gait gets a second chance from its natural oscillation. */
        ocp_result_free(&res);
        int it = row->iterations;
        double ms = row->solve_ms;
        dsg_row_set_status(row, DSG_STATUS_OK, NULL);
        failed = dsg_optimise_gait(cfg, gi, NULL, row, &res);
        row->iterations += it;
        row->solve_ms += ms;
    }
    /* A bound that makes the problem infeasible: the hint says what the gait needs. */
    dsg_need need = {NAN, NAN};
    if (failed && !cfg->gaits[gi].design.active && dsg_hint_wants_torque(row) &&
        !ocp_halted(&cfg->ocp))
        dsg_torque_needed(cfg, gi, row, &need.peak, &need.rms);
    /* A failed solve keeps its status; the simulation still reports. */
    char keep[sizeof row->status];
    snprintf(keep, sizeof keep, "%s", row->status);
    dsg_status keep_code = row->code;
    int solved = keep_code == DSG_STATUS_OK;
    if (solved)
        dsg_energy_optimal(&cfg->gaits[gi], &res, row);
    failed |= dsg_natural_gait(cfg, gi, row);
    dyn_track_run start = {0};
    dsg_margins margins = {0};
    int tracked = 0;
    if (solved && isfinite(res.T_opt)) {
        failed |= dsg_track_gait(cfg, gi, &res, row, &start, &margins);
        tracked = start.samples != NULL;
    }
    dsg_resonance_curve curve = {0};
    dsg_floquet fl = {0}; /* the loops' setups point into it: it stays here */
    int have_floquet = 0;
    if (solved && isfinite(res.T_opt)) {
        failed |= dsg_resonance_gait(cfg, gi, &res, row, &curve);
        if (cfg->floquet && !ocp_halted(&cfg->ocp)) {
            have_floquet = dsg_floquet_gait(cfg, gi, &res, row, &fl) == 0;
            failed |= !have_floquet;
        }
    }
    if (solved) {
        dsg_gait_result r = {.cfg = cfg,
                             .gi = gi,
                             .row = row,
                             .opt = &res,
                             .track = tracked ? &start : NULL,
                             .resonance = &curve,
                             .floquet = have_floquet ? &fl : NULL,
                             .margins = margins.n ? &margins : NULL};
        if (dsg_write_gait_outputs(&r, dir, row)) {
            dsg_remove_gait_outputs(dir, row->gait);
            row->outputs = 0;
            failed = 1;
        }
    } else {
        snprintf(row->status, sizeof row->status, "%s", keep);
        row->code = keep_code;
        dsg_remove_gait_outputs(dir, row->gait);
    }
    dsg_row_hint(cfg_in, gi_config, &need, row);
    if (!solved)
        dsg_row_blank_failed_solve(row);
    dyn_track_run_free(&start);
    dsg_resonance_curve_free(&curve);
    dsg_floquet_free(&fl);
    if (warm_out && solved)
        ocp_warm_copy(warm_out, &res.warm);
    ocp_result_free(&res);
    return failed;
}
