/* The controller's start scenario: DIR/<gait>_track.csv (the samples),
 * <gait>_track_cycles.csv (cycle by cycle) and the settling plot <gait>_track.png. */
#include <stdio.h>

#include "dsg_io.h"
#include "dsg_outputs.h"

static int write_track(const dsg_gait_result *r, const char *dir, const char *file, char *err,
                       size_t errlen)
{
    const dyn_track_run *run = r->track;
    if (!run)
        return 1;
    return dsg_write_table(r->sink, dir, file, "t,q1,q2,dq1,dq2,u1,u2,phi1,phi2,psi,omega_c",
                           run->samples, run->n_samples, DYN_TRACK_COLS, err, errlen);
}

const dsg_gait_output dsg_output_track_csv = {
    .suffix = "_track.csv",
    .caption = "the controller's start scenario, 100 samples per cycle",
    .write = write_track};

static void put_cycle(FILE *f, int k, const void *track_run)
{
    const dyn_track_run *run = track_run;
    const double v[5] = {k, run->cycle_start[k], run->period[k], run->err_rms[k],
                         run->effort_rms[k]};
    dsg_put_nums(f, v, 5);
}

static int write_cycles(const dsg_gait_result *r, const char *dir, const char *file, char *err,
                        size_t errlen)
{
    const dyn_track_run *run = r->track;
    if (!run || run->n_cycles == 0)
        return 1;
    return dsg_write_rows(r->sink, dir, file, "cycle,t_start,period,err_rms,effort_rms",
                          run->n_cycles, put_cycle, run, err, errlen);
}

const dsg_gait_output dsg_output_track_cycles_csv = {
    .suffix = "_track_cycles.csv",
    .caption = "the start scenario cycle by cycle: period, tracking error, effort",
    .write = write_cycles};

static void plot_track(dsg_gp_script *s, const char *png, const char *csv, const dsg_row *r)
{
    FILE *f = s->f;
    fprintf(f, "\n# %s: the entrainment controller settling from q = (0.1, -0.1)\n", r->gait);
    dsg_gp_multiplot(s, png, 2, r->gait);
    fprintf(
        f,
        "set xlabel ''\nset ylabel 'period (s)'\nplot %.10g with lines dt 2 lw 1 title 'T_opt', ",
        r->T_opt);
    dsg_gp_quoted(f, csv);
    fprintf(f,
            " using 1:3 with linespoints lw 2 title 'cycle period'\n"
            "set xlabel 'cycle (count)'\nset ylabel 'RMS |q - q_ref| (rad)'\nset logscale y\n"
            "set format y '%%g'\n"
            "plot %.10g with lines dt 2 lw 1 title '2%% of alpha', ",
            0.02 * r->alpha);
    dsg_gp_quoted(f, csv);
    fputs(" using 1:4 with linespoints lw 2 title 'tracking error'\nunset logscale y\n"
          "set format y '% h'\n"
          "unset multiplot\n",
          f);
}

const dsg_gait_output dsg_output_track_png = {.suffix = "_track.png",
                                              .caption = "the controller settling: period and "
                                                         "tracking error per cycle",
                                              .from = "_track_cycles.csv",
                                              .plot = plot_track};
