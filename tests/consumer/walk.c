/* The paper's walking gait (F_w = 100 N, alpha = 0.4 rad) solved from code. */
#include <gaitdesign.h>
#include <stdio.h>

int main(void)
{
    char err[1024];
    gd_model robot = gd_model_nominal();
    gd_gait walk = gd_gait_walking("walk_F100", 0.4, 100.0);
    gd_config *cfg;
    if (gd_config_from_gait(&robot, &walk, &cfg, err, sizeof err) != GD_OK) {
        fprintf(stderr, "%s\n", err);
        return 2;
    }
    gd_results *res;
    int st = gd_run(cfg, NULL, &res, err, sizeof err); /* NULL: no file, jobs per CPU */
    gd_config_free(cfg);
    if (st != GD_OK) {
        fprintf(stderr, "%s: %s\n", gd_code_text(st), err);
        return 1;
    }
    int w = gd_results_column_index(res, "omega_opt");
    int e = gd_results_column_index(res, "effort_rms");
    printf("omega_opt %.17g %s\n", gd_results_number(res, 0, w), gd_results_column_unit(res, w));
    printf("effort_rms %.17g %s\n", gd_results_number(res, 0, e), gd_results_column_unit(res, e));
    gd_table cycle;
    if (gd_results_table(res, 0, "cycle", &cycle, err, sizeof err) == GD_OK)
        printf("cycle: %d samples of %s ... %s\n", cycle.n_rows, cycle.columns[0],
               cycle.columns[cycle.n_cols - 1]);
    gd_results_free(res);
    return 0;
}
