#include "dsg_gait.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "dsg_design.h"
#include "dsg_energy.h"
#include "dsg_floquet.h"
#include "dsg_freq.h"
#include "dsg_hint.h"
#include "dsg_job.h"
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

/* The job of gait gi: its solves share one time budget, stop with the run and, when the
 * run asks, say they are still solving on news (which must outlive the job). */
static dsg_job gait_job(const dsg_config *cfg, int gi, solve_news *news)
{
    dsg_job job = dsg_job_of(cfg, gi);
    job.ocp.deadline_ms =
        cfg->ocp.time_budget > 0.0 ? ocp_clock_ms() + 1e3 * cfg->ocp.time_budget : 0.0;
    *news = (solve_news){.f = cfg->progress, .gait = cfg->gaits[gi].name};
    if (news->f && cfg->progress_ms > 0.0) {
        job.ocp.progress = say_still_solving;
        job.ocp.progress_ctx = news;
        job.ocp.progress_ms = cfg->progress_ms;
    }
    return job;
}

/* The optimum of the job's gait into res and row; of a co-design on its designed robot,
 * which the job's gait then is (designed holds it). */
static dsg_status optimum(dsg_job *job, const ocp_warm *warm, dsg_row *row, ocp_result *res,
                          dsg_designed *designed)
{
    if (!job->gait->design.active)
        return dsg_optimise_gait(job, warm, row, res);
    dsg_status st = dsg_design_gait(job, warm, row, res, designed);
    job->gait = &designed->gait;
    return st;
}

/* What the stages after the optimum hand on to the gait's files. */
typedef struct {
    dyn_track_run start;
    dsg_margins margins;
    dsg_resonance_curve curve;
    dsg_floquet fl; /* the loops' setups point into it: it stays where it is */
    int tracked, have_floquet;
} gait_runs;

/* The stages on the solved gait res: controller, resonance curve, Floquet multipliers.
 * Returns 1 when one of them failed. */
static int solved_stages(const dsg_job *job, const ocp_result *res, dsg_row *row, gait_runs *r)
{
    int failed = dsg_track_gait(job, res, row, &r->start, &r->margins) != DSG_STATUS_OK;
    r->tracked = r->start.samples != NULL;
    failed |= dsg_resonance_gait(job, res, row, &r->curve) != DSG_STATUS_OK;
    if (job->floquet && !ocp_halted(&job->ocp)) {
        r->have_floquet = dsg_floquet_gait(job, res, row, &r->fl) == DSG_STATUS_OK;
        failed |= !r->have_floquet;
    }
    return failed;
}

/* A failed gait leaves nothing behind: no file of an earlier run in dir, no table. */
static void drop_outputs(const char *dir, dsg_sink *sink, const char *gait)
{
    if (sink)
        dsg_sink_free(sink);
    else
        dsg_remove_gait_outputs(dir, gait);
}

/* The gait's files in dir, or in sink (none left of a gait whose files could not all be
 * written). Returns 1 when one could not. */
static int gait_files(const dsg_config *cfg, const dsg_job *job, const char *dir, dsg_sink *sink,
                      const ocp_result *res, const gait_runs *r, dsg_row *row)
{
    dsg_gait_result out = {.cfg = cfg,
                           .gait = job->gait,
                           .row = row,
                           .opt = res,
                           .track = r->tracked ? &r->start : NULL,
                           .resonance = &r->curve,
                           .floquet = r->have_floquet ? &r->fl : NULL,
                           .margins = r->margins.n ? &r->margins : NULL,
                           .sink = sink};
    if (dsg_write_gait_outputs(&out, dir, row) == 0)
        return 0;
    drop_outputs(dir, sink, row->gait);
    row->outputs = 0;
    return 1;
}

int dsg_run_gait(const dsg_config *cfg, int gi, const char *dir, dsg_sink *sink,
                 const ocp_warm *warm, dsg_row *row, ocp_warm *warm_out)
{
    solve_news news;
    dsg_job job = gait_job(cfg, gi, &news);
    if (row->code != DSG_STATUS_OK) {
        dsg_row_hint(cfg, gi, NULL, row);
        drop_outputs(dir, sink, row->gait);
        return 1;
    }
    ocp_result res;
    dsg_designed designed;
    int failed = optimum(&job, warm, row, &res, &designed) != DSG_STATUS_OK;
    /* A bound that makes the problem infeasible: the hint says what the gait needs. */
    dsg_need need = {NAN, NAN};
    if (failed && !job.gait->design.active && dsg_hint_wants_torque(row) && !ocp_halted(&job.ocp))
        dsg_torque_needed(&job, row, &need.peak, &need.rms);
    /* A failed solve keeps its status; the simulation still reports. */
    char keep[sizeof row->status];
    snprintf(keep, sizeof keep, "%s", row->status);
    dsg_status keep_code = row->code;
    int solved = keep_code == DSG_STATUS_OK;
    if (solved)
        dsg_energy_optimal(&job, &res, row);
    failed |= dsg_natural_gait(&job, row) != DSG_STATUS_OK;
    gait_runs runs = {0};
    if (solved && isfinite(res.T_opt))
        failed |= solved_stages(&job, &res, row, &runs);
    if (solved) {
        failed |= gait_files(cfg, &job, dir, sink, &res, &runs, row);
    } else {
        snprintf(row->status, sizeof row->status, "%s", keep);
        row->code = keep_code;
        drop_outputs(dir, sink, row->gait);
    }
    dsg_row_hint(cfg, gi, &need, row);
    if (!solved)
        dsg_row_blank_failed_solve(row);
    dyn_track_run_free(&runs.start);
    dsg_resonance_curve_free(&runs.curve);
    dsg_floquet_free(&runs.fl);
    if (warm_out && solved)
        ocp_warm_copy(warm_out, &res.warm);
    ocp_result_free(&res);
    return failed;
}
