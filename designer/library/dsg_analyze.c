#include "dsg_analyze.h"

#include "dsg_freq.h"
#include "dsg_io.h"
#include "dsg_summary.h"

int dsg_analyze_library(const dsg_config *cfg, const char *dir, FILE *out, dsg_row *keep, char *err,
                        size_t errlen)
{
    /* The table is printed whole even when the file cannot be written. */
    dsg_afile af = {0};
    int bad_file = dir && dsg_afile_open(&af, dir, "analysis.csv", err, errlen) != 0;
    if (dir && !bad_file)
        dsg_put_csv_line(af.f, 1, NULL);
    int failed = 0;
    for (int i = 0; i < cfg->n_gaits; i++) {
        dsg_row row;
        failed |= dsg_analyze_gait(cfg, i, &row) != 0;
        if (out && i == 0)
            dsg_print_analysis_head(out, cfg, &row);
        if (out)
            dsg_print_analysis_row(out, cfg, i, &row);
        if (dir && !bad_file)
            dsg_put_csv_line(af.f, 1, &row);
        if (keep)
            keep[i] = row;
    }
    if (out && cfg->n_gaits == 0)
        dsg_print_analysis_head(out, cfg, NULL);
    if (bad_file || (dir && dsg_afile_commit(&af, err, errlen)))
        return -1;
    return failed;
}
