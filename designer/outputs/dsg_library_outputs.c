#include "dsg_library_outputs.h"

#include <stdio.h>

/* The finish step's data: dsg_summary.c names the files itself. */
static int write_summary(const dsg_library_result *r, int head, const char *dir, const char *file,
                         char *err, size_t errlen)
{
    (void)head;
    (void)file;
    return dsg_write_summary(dir, r->rows, r->cfg->n_gaits, err, errlen);
}

static int write_analysis(const dsg_library_result *r, int head, const char *dir, const char *file,
                          char *err, size_t errlen)
{
    (void)head;
    (void)file;
    return dsg_write_analysis(dir, r->rows, r->cfg->n_gaits, err, errlen);
}

const dsg_library_output dsg_lib_summary_csv = {
    .name = "summary.csv", .stage = DSG_LIB_FINISH, .write = write_summary};
const dsg_library_output dsg_lib_analysis_csv = {
    .name = "analysis.csv", .stage = DSG_LIB_FINISH, .write = write_analysis};

static int has_shared_design(const dsg_library_result *r, int head)
{
    (void)head;
    return r->cfg->shared_design.n_gaits > 0;
}

/* Written by the plot stage and the report, and by rooms before this one (config.yaml and
 * run.yaml: dsg_provenance.c; the design: dsg_design.c), which name them themselves. */
const dsg_library_output dsg_lib_plots_gp = {.name = "plots.gp", .stage = DSG_LIB_SCRIPT};
static const dsg_library_output config_copy = {.name = "config.yaml", .stage = DSG_LIB_RECORD};
static const dsg_library_output run_record = {.name = "run.yaml", .stage = DSG_LIB_RECORD};
const dsg_library_output dsg_lib_index_html = {.name = "index.html", .stage = DSG_LIB_PAGE};
static const dsg_library_output design_csv = {.name = "design.csv",
                                              .stage = DSG_LIB_DESIGN,
                                              .has = has_shared_design,
                                              .needs = "a shared design (design:)"};
static const dsg_library_output design_gaits_csv = {.name = "design_gaits.csv",
                                                    .stage = DSG_LIB_DESIGN,
                                                    .has = has_shared_design,
                                                    .needs = "a shared design (design:)"};

/* Each stage writes and the plot script draws in this order; the report shows the images
 * and lists the library's files (then each sweep's) in it. */
const dsg_library_output *const dsg_library_outputs[] = {
    &dsg_lib_summary_csv,     /* summary.csv */
    &dsg_lib_analysis_csv,    /* analysis.csv */
    &dsg_lib_frequencies_csv, /* frequencies.csv */
    &dsg_lib_forces_csv,      /* contact_forces.csv */
    &dsg_lib_sweep_csv,       /* sweep_<entry>.csv */
    &dsg_lib_plots_gp,        /* plots.gp */
    &dsg_lib_fig1a_png,       /* fig1a_angle.png */
    &dsg_lib_fig1b_png,       /* fig1b_force.png */
    &dsg_lib_fig1c_png,       /* fig1c_frequencies.png */
    &dsg_lib_sweep_png,       /* sweep_<entry>.png */
    &dsg_lib_resonance_png,   /* resonance.png */
    &config_copy,             /* config.yaml */
    &run_record,              /* run.yaml */
    &dsg_lib_index_html,      /* index.html */
    &design_csv,              /* design.csv */
    &design_gaits_csv,        /* design_gaits.csv */
};
const int dsg_n_library_outputs = (int)(sizeof dsg_library_outputs / sizeof dsg_library_outputs[0]);

/* The first sweep head from gait i on, or DSG_LIB_END. */
static int head_from(const dsg_config *cfg, int i)
{
    for (; i < cfg->n_gaits; i++)
        if (dsg_sweep_head(cfg, i))
            return i;
    return DSG_LIB_END;
}

int dsg_library_first(const dsg_config *cfg, int k)
{
    return dsg_library_outputs[k]->suffix ? head_from(cfg, 0) : DSG_LIB_ONCE;
}

int dsg_library_next(const dsg_config *cfg, int k, int head)
{
    return dsg_library_outputs[k]->suffix ? head_from(cfg, head + 1) : DSG_LIB_END;
}

void dsg_library_file(char *buf, size_t len, const dsg_config *cfg, int k, int head)
{
    const dsg_library_output *o = dsg_library_outputs[k];
    if (o->suffix)
        snprintf(buf, len, "%s%s%s", o->name, cfg->gaits[head].base, o->suffix);
    else
        snprintf(buf, len, "%s", o->name);
}

int dsg_library_has(const dsg_library_result *r, int k, int head)
{
    const dsg_library_output *o = dsg_library_outputs[k];
    return !o->has || o->has(r, head);
}

int dsg_library_is_image(int k)
{
    return dsg_library_outputs[k]->stage == DSG_LIB_IMAGE;
}

void dsg_library_caption(char *buf, size_t len, const dsg_config *cfg, int k, int head)
{
    const dsg_library_output *o = dsg_library_outputs[k];
    if (o->caption_of)
        o->caption_of(buf, len, cfg, head);
    else
        snprintf(buf, len, "%s", o->caption ? o->caption : o->name);
}

int dsg_write_library_outputs(const dsg_library_result *r, dsg_library_stage stage, const char *dir,
                              char *err, size_t errlen)
{
    for (int k = 0; k < dsg_n_library_outputs; k++) {
        const dsg_library_output *o = dsg_library_outputs[k];
        if (o->stage != stage || !o->write)
            continue;
        for (int h = dsg_library_first(r->cfg, k); h != DSG_LIB_END;
             h = dsg_library_next(r->cfg, k, h)) {
            char file[DSG_NAME_MAX + 64];
            dsg_library_file(file, sizeof file, r->cfg, k, h);
            if (dsg_library_has(r, k, h) && o->write(r, h, dir, file, err, errlen) < 0)
                return -1;
        }
    }
    return 0;
}
