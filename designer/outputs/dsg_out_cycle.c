/* The optimal gait's cycle: DIR/<gait>.csv (SPEC 6) and its plot <gait>_cycle.png. */
#include <stdio.h>

#include "dsg_io.h"
#include "dsg_outputs.h"

static int write_cycle(const dsg_gait_result *r, const char *dir, const char *file, char *err,
                       size_t errlen)
{
    const dsg_gait *g = r->gait;
    const ocp_result *res = r->opt;
    dsg_afile af = {0};
    if (dsg_afile_open_to(&af, r->sink, dir, file, err, errlen))
        return -1;
    fputs("t,q1,q2,dq1,dq2,u1,u2,phi1,phi2\n", af.f);
    /* One full cycle, both ends included, several samples per mesh interval. */
    int n = 8 * res->intervals > 400 ? 8 * res->intervals : 400;
    for (int k = 0; k <= n; k++) {
        double t = res->T_opt * k / n, x[4], u[2];
        ocp_sample(res, k == n ? res->T_opt * (1.0 - 1e-15) : t, x, u);
        if (k == n) {
            /* The cycle closes on its start. */
            x[0] = g->contact.alpha;
            x[1] = -g->contact.alpha;
            x[2] = x[3] = 0.0;
        }
        /* phi of the exact model (SPEC 6): no leg of the cycle sticks (it rests only at its
         * turning points, out of contact), so its switch is c(v). */
        fprintf(af.f, "%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g\n", t, x[0], x[1],
                x[2], x[3], u[0], u[1],
                dyn_contact_leg_force(&g->contact, x[0], dyn_contact_switch(x[2])),
                dyn_contact_leg_force(&g->contact, x[1], dyn_contact_switch(x[3])));
    }
    return dsg_afile_commit(&af, err, errlen);
}

const dsg_gait_output dsg_output_cycle_csv = {
    .suffix = ".csv", .caption = "one cycle of the optimal gait", .write = write_cycle};

/* Angles, velocities, torques: columns 2-3, 4-5, 6-7 of the gait's file. */
static void plot_cycle(dsg_gp_script *s, const char *png, const char *csv, const dsg_row *row)
{
    FILE *f = s->f;
    fprintf(f, "\n# %s: one cycle of the optimal gait\n", row->gait);
    dsg_gp_multiplot(s, png, 3, row->gait);
    static const struct {
        const char *ylabel, *name;
    } panel[3] = {{"q (rad)", "q"}, {"dq/dt (rad/s)", "dq"}, {"u (N m)", "u"}};
    for (int k = 0; k < 3; k++) {
        fprintf(f, "set xlabel '%s'\nset ylabel '%s'\nplot ", k == 2 ? "t (s)" : "",
                panel[k].ylabel);
        dsg_gp_quoted(f, csv);
        fprintf(f,
                " using 1:%d with lines lw 2 title '%s1', '' using 1:%d with lines lw 2 title "
                "'%s2'\n",
                2 + 2 * k, panel[k].name, 3 + 2 * k, panel[k].name);
    }
    fputs("unset multiplot\n", f);
}

const dsg_gait_output dsg_output_cycle_png = {.suffix = "_cycle.png",
                                              .caption = "angles, velocities and torques over "
                                                         "one cycle",
                                              .from = ".csv",
                                              .plot = plot_cycle};
