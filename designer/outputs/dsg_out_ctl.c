/* The gait's controller for the robot: DIR/<gait>_ctl.h (SPEC 10.4), the reference splines
 * and gains of the entrainment controller as a struct gaitctl_gait for runtime/gaitctl.c. */
#include <stdio.h>

#include "dsg_io.h"
#include "dsg_outputs.h"
#include "dsg_provenance.h"
#include "dsg_reference.h"
#include "dsg_track.h"

void dsg_ctl_id(char *buf, size_t len, const char *gait)
{
    size_t i = 0;
    for (; gait[i] && i + 1 < len; i++) {
        char ch = gait[i];
        int ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9');
        buf[i] = ok ? ch : '_';
    }
    if (len)
        buf[i] = '\0';
}

static void put_coef(FILE *f, const struct gaitctl_gait *g)
{
    for (int j = 0; j < g->n; j++) {
        fputs("    {", f);
        for (int r = 0; r < GAITCTL_CHANNELS; r++) {
            const double *c = g->coef[j][r];
            fprintf(f, "%s{%.17g, %.17g, %.17g, %.17g}", r ? ", " : "", c[0], c[1], c[2], c[3]);
        }
        fputs(j + 1 < g->n ? "},\n" : "}\n", f);
    }
}

static void put_gait(FILE *f, const char *id, const struct gaitctl_gait *g)
{
    fprintf(f, "static const struct gaitctl_gait gaitctl_%s = {\n", id);
    fprintf(f, "    .n = %d,\n    .coef = gaitctl_%s_coef,\n", g->n, id);
    fprintf(f, "    .omega_ref = %.17g,\n", g->omega_ref);
    fprintf(f, "    .Jz = {%.17g, %.17g},\n    .zJz = %.17g,\n", g->Jz[0], g->Jz[1], g->zJz);
    fprintf(f, "    .J = {{%.17g, %.17g}, {%.17g, %.17g}},\n", g->J[0][0], g->J[0][1], g->J[1][0],
            g->J[1][1]);
    fprintf(f, "    .mu = %.17g,\n    .kp = %.17g,\n    .kd = %.17g,\n", g->mu, g->kp, g->kd);
    fprintf(f, "    .k_phase = %.17g,\n    .k_freq = %.17g,\n    .k_effort = %.17g,\n", g->k_phase,
            g->k_freq, g->k_effort);
    fprintf(f, "    .effort_norm = %.17g,\n    .freq_rate_max = %.17g,\n", g->effort_norm,
            g->freq_rate_max);
    fprintf(f, "    .amp_floor = %.17g,\n", g->amp_floor);
    fprintf(f, "    .actuation = %s,\n",
            g->actuation == GAITCTL_HIP ? "GAITCTL_HIP" : "GAITCTL_LEGS");
    fprintf(f, "    .u_max = %.17g\n};\n", g->u_max);
}

static int write_ctl(const dsg_gait_result *r, const char *dir, const char *file, char *err,
                     size_t errlen)
{
    if (!r->track)
        return 1; /* the controller did not run on this gait: nothing to take to a robot */
    const dsg_gait *gait = r->gait;
    dsg_reference ref;
    if (dsg_reference_init(&ref, r->opt, err, errlen))
        return -1;
    dyn_tracker tr;
    dsg_tracker(gait, &r->cfg->control, r->row, &ref, &tr);
    struct gaitctl_gait g;
    dsg_track_runtime_gait(&tr, &ref, &g);
    char id[DSG_NAME_MAX];
    dsg_ctl_id(id, sizeof id, gait->name);
    dsg_afile af = {0};
    if (dsg_afile_open_to(&af, r->sink, dir, file, err, errlen)) {
        dsg_reference_free(&ref);
        return -1;
    }
    FILE *f = af.f;
    fprintf(f,
            "/* The entrainment controller of gait %s (library %s), exported by gaitdesign %s\n"
            " * (commit %s): omega_opt %.9g rad/s, T_opt %.9g s, alpha %.9g rad.\n"
            " * Include it in one C file, with runtime/gaitctl.h on the include path, and run\n"
            " * gaitctl_init(&c, &gaitctl_%s), then gaitctl_step at every sample. */\n",
            gait->name, r->cfg->library, dsg_tool_version, dsg_tool_commit, r->opt->omega_opt,
            r->opt->T_opt, gait->contact.alpha, id);
    fprintf(f, "#ifndef GAITCTL_GAIT_%s_H\n#define GAITCTL_GAIT_%s_H\n\n#include \"gaitctl.h\"\n\n",
            id, id);
    fprintf(f, "static const double gaitctl_%s_coef[%d][GAITCTL_CHANNELS][4] = {\n", id, g.n);
    put_coef(f, &g);
    fputs("};\n\n", f);
    put_gait(f, id, &g);
    fputs("\n#endif\n", f);
    dsg_reference_free(&ref);
    return dsg_afile_commit(&af, err, errlen);
}

const dsg_gait_output dsg_output_ctl_h = {
    .suffix = "_ctl.h",
    .caption = "the controller for the robot: a C header for runtime/gaitctl.c",
    .write = write_ctl};
