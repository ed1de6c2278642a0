#include "dsg_finish.h"

#include "dsg_library_outputs.h"
#include "dsg_plot.h"
#include "dsg_report.h"

int dsg_finish_library(const char *dir, const dsg_config *cfg, const dsg_row *rows, const int *done,
                       dsg_plotter *live, int jobs, FILE *msg, FILE *errs, char *err, size_t errlen)
{
    const dsg_library_result r = {cfg, rows, done};
    if (dsg_write_library_outputs(&r, DSG_LIB_FINISH, dir, err, errlen)) {
        if (live)
            dsg_plot_abort(live);
        return -1;
    }
    int n_files = 0;
    for (int i = 0; i < cfg->n_gaits; i++)
        n_files += (rows[i].outputs & 1u) != 0;
    if (msg)
        fprintf(msg, "wrote summary.csv and the files of %d gait%s\n", n_files,
                n_files == 1 ? "" : "s");
    /* Plots are a view of the results: a failure is reported, not fatal. */
    char perr[1024] = "";
    int ps = dsg_plot_library(dir, cfg, rows, done, live, jobs, msg, perr, sizeof perr);
    if (ps < 0 && errs)
        fprintf(errs, "gaitdesign: plots not drawn: %s\n", perr);
    else if (ps == 0 && msg)
        fprintf(msg, "drew the plots%s (*.png%s, script plots.gp)\n",
                cfg->animation_cycles > 0 ? " and animations" : "",
                cfg->animation_cycles > 0 ? ", *.gif" : "");
    dsg_report_input in = {.config_text = cfg->text,
                           .config_len = cfg->text_len,
                           .plots = ps == 0   ? DSG_PLOTS_DRAWN
                                    : ps == 1 ? DSG_PLOTS_NO_GNUPLOT
                                              : DSG_PLOTS_FAILED,
                           .plots_error = perr};
    if (dsg_write_report(dir, cfg, rows, done, &in, err, errlen))
        return -1;
    if (msg)
        fprintf(msg, "wrote the report index.html\n");
    return 0;
}
