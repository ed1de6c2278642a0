/* The resonance curve (SPEC 9.2): DIR/<gait>_resonance.csv and its plot
 * <gait>_resonance.png (effort against omega, the four frequencies marked). */
#include <math.h>
#include <stdio.h>

#include "dsg_io.h"
#include "dsg_outputs.h"
#include "dsg_resonance.h"

static void put_point(FILE *f, int k, const void *curve)
{
    const dsg_resonance_point *p = &((const dsg_resonance_curve *)curve)->pts[k];
    const double v[3] = {p->omega, p->T, p->effort_rms};
    dsg_put_nums(f, v, 3);
    fprintf(f, ",%s,%d,", p->status_text, p->iterations);
    const double e[2] = {p->work_pos, p->cot};
    dsg_put_nums(f, e, 2);
}

static int write_resonance(const dsg_gait_result *r, const char *dir, const char *file, char *err,
                           size_t errlen)
{
    const dsg_resonance_curve *c = r->resonance;
    if (!c || c->n == 0)
        return 1;
    return dsg_write_rows(r->sink, dir, file, "omega,T,effort_rms,status,iterations,work_pos,cot",
                          c->n, put_point, c, err, errlen);
}

const dsg_gait_output dsg_output_resonance_csv = {
    .suffix = "_resonance.csv",
    .caption = "minimum effort with the period fixed, over a band around omega_opt",
    .write = write_resonance};

static void plot_resonance(dsg_gp_script *s, const char *png, const char *csv, const dsg_row *r)
{
    FILE *f = s->f;
    fprintf(f, "\n# %s: minimum effort at a fixed period against its frequency\n", r->gait);
    dsg_gp_output(s, png);
    fputs("set title ", f);
    dsg_gp_quoted(f, r->gait);
    fputs("\nset xlabel 'omega = 2 pi / T (rad/s)'\nset ylabel 'minimum RMS torque (N m)'\n"
          "set key outside right\n",
          f);
    static const char *const name[4] = {"omega_lin", "omega_ql", "omega_nl", "omega_opt"};
    const double w[4] = {r->omega_lin, r->omega_ql, r->omega_nl, r->omega_opt};
    for (int k = 0; k < 4; k++)
        if (isfinite(w[k]))
            fprintf(f,
                    "set arrow %d from %.10g, graph 0 to %.10g, graph 1 nohead lw 1.5 dt %d lc %d\n"
                    "set label %d '%s' at %.10g, graph %.2f offset 0.5,0 tc lt %d\n",
                    k + 1, w[k], w[k], k + 2, k + 2, k + 1, name[k], w[k], 0.95 - 0.06 * k, k + 2);
    fputs("plot ", f);
    dsg_gp_quoted(f, csv);
    fputs(" using 1:3 with linespoints lw 2 pt 7 ps 0.5 lc 1 title 'effort_rms'\n"
          "unset title\nunset arrow\nunset label\n",
          f);
}

const dsg_gait_output dsg_output_resonance_png = {.suffix = "_resonance.png",
                                                  .caption = "the resonance curve, with "
                                                             "omega_lin, omega_ql, omega_nl and "
                                                             "omega_opt",
                                                  .from = "_resonance.csv",
                                                  .plot = plot_resonance};
