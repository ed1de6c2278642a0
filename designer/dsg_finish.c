#include "dsg_finish.h"

#include "dsg_plot.h"
#include "dsg_report.h"

int dsg_finish_library(const char *dir, const dsg_config *cfg, const dsg_row *rows, const int *done,
                       int jobs, FILE *msg, char *err, size_t errlen)
{
    if (dsg_write_analysis(dir, rows, cfg->n_gaits, err, errlen) ||
        dsg_write_summary(dir, rows, cfg->n_gaits, err, errlen))
        return -1;
    if (msg)
        fprintf(msg, "wrote %s/summary.csv and %d gait files\n", dir, cfg->n_gaits);
    /* Plots are a view of the results: a failure is reported, not fatal. */
    char perr[1024] = "";
    int ps = dsg_plot_library(dir, cfg, rows, done, jobs, msg, perr, sizeof perr);
    if (ps < 0)
        fprintf(stderr, "gaitdesign: plots not drawn: %s\n", perr);
    else if (ps == 0 && msg)
        fprintf(msg, "drew the plots and animations (%s/*.png, *.gif, script %s/plots.gp)\n", dir,
                dir);
    dsg_report_input in = {.config_text = cfg->text,
                           .config_len = cfg->text_len,
                           .plots = ps == 0   ? DSG_PLOTS_DRAWN
                                    : ps == 1 ? DSG_PLOTS_NO_GNUPLOT
                                              : DSG_PLOTS_FAILED,
                           .plots_error = perr};
    if (dsg_write_report(dir, cfg, rows, done, &in, err, errlen))
        return -1;
    if (msg)
        fprintf(msg, "wrote the report %s/index.html\n", dir);
    return 0;
}
