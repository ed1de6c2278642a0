#include "dsg_publish.h"

int dsg_publish(dsg_generation *gen, const dsg_config *cfg, const dsg_run_record *rec, int bad,
                FILE *errs, FILE *msg)
{
    char err[1400];
    int pst = 0;
    if (!bad && (dsg_write_config_copy(gen->stage, cfg, err, sizeof err) ||
                 dsg_write_run_record(gen->stage, cfg, rec, err, sizeof err) ||
                 (pst = dsg_generation_publish(gen, err, sizeof err)) != 0)) {
        if (errs)
            fprintf(errs, "gaitdesign: %s\n", err);
        bad = 1;
    }
    if (bad) {
        dsg_generation_abandon(gen);
        if (errs)
            fprintf(errs, "gaitdesign: nothing was published; %s holds the previous results\n",
                    gen->dir);
        return pst == -2 ? 2 : 1;
    }
    if (msg)
        fprintf(msg, "published %s (generation %ld)\n", gen->dir, gen->number);
    return 0;
}
