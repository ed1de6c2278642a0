/* The controller's margins (SPEC 10.3): DIR/<gait>_margins.csv, every rung of the loop-rate
 * and delay ladders as it ran, and its plot <gait>_margins.png (how far the periods stray
 * from T_opt against the rate and against the delay, the settling limit marked). */
#include <stdio.h>

#include "dsg_io.h"
#include "dsg_outputs.h"

static void put_rung(FILE *f, int k, const void *margins)
{
    const dsg_margin_rung *r = &((const dsg_margins *)margins)->rung[k];
    fprintf(f, "%s,", r->delay ? "delay" : "rate");
    const double v[1] = {r->value};
    dsg_put_nums(f, v, 1);
    fprintf(f, ",%d,", r->settled);
    const double w[2] = {r->worst_period, r->err_rms};
    dsg_put_nums(f, w, 2);
}

static int write_margins(const dsg_gait_result *r, const char *dir, const char *file, char *err,
                         size_t errlen)
{
    const dsg_margins *m = r->margins;
    if (!m || m->n == 0)
        return 1;
    return dsg_write_rows(r->sink, dir, file, "ladder,value,settled,worst_period,err_rms", m->n,
                          put_rung, m, err, errlen);
}

const dsg_gait_output dsg_output_margins_csv = {
    .suffix = "_margins.csv",
    .caption = "the sampled controller's loop-rate and delay ladders, rung by rung",
    .write = write_margins};

/* One panel: both settling figures of one ladder as shares of their limits (a rung settles
 * when both are under 1). */
static void plot_ladder(FILE *f, const char *csv, const char *ladder, const char *x, double alpha)
{
    fputs("plot ", f);
    dsg_gp_quoted(f, csv);
    fprintf(f,
            " using (strcol(1) eq '%s' ? %s : 1/0):($4 / 0.002) with linespoints lw 2 pt 7 lc 1 "
            "title 'worst period from the 10th cycle / 0.2 %% of T_opt', \\\n     ",
            ladder, x);
    dsg_gp_quoted(f, csv);
    fprintf(f,
            " using (strcol(1) eq '%s' ? %s : 1/0):($5 / %.10g) with linespoints lw 2 pt 5 lc 2 "
            "title 'tracking error / 2 %% of alpha', \\\n     1 with lines dt 2 lc 8 "
            "title 'settled below'\n",
            ladder, x, 0.02 * alpha);
}

static void plot_margins(dsg_gp_script *s, const char *png, const char *csv, const dsg_row *r)
{
    FILE *f = s->f;
    fprintf(f, "\n# %s: the sampled controller's margins\n", r->gait);
    dsg_gp_multiplot(s, png, 2, r->gait);
    fputs("set logscale y\nset format y '%g'\nset yrange [*:3]\n"
          "set ylabel 'share of the settling limit (1: the limit)'\n"
          "set key inside left top\n"
          "set logscale x 2\nset xlabel 'loop rate (Hz), no delay'\n",
          f);
    plot_ladder(f, csv, "rate", "$2", r->alpha);
    fputs("unset logscale x\nset xlabel 'measurement delay (ms) at 1 kHz'\n", f);
    plot_ladder(f, csv, "delay", "1e3 * $2", r->alpha);
    fputs("unset multiplot\nunset logscale\nset autoscale y\nset format y\n", f);
}

const dsg_gait_output dsg_output_margins_png = {.suffix = "_margins.png",
                                                .caption = "the sampled controller's margins: "
                                                           "how near the start scenario comes "
                                                           "to not settling, against loop rate "
                                                           "and delay",
                                                .from = "_margins.csv",
                                                .plot = plot_margins};
