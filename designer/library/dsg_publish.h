/* Publishing a run's results (SPEC 9.7): the one step a whole run and a merge end with. */
#ifndef DSG_PUBLISH_H
#define DSG_PUBLISH_H

#include <stdio.h>

#include "dsg_config.h"
#include "dsg_generation.h"
#include "dsg_provenance.h"

/* With every file of the results in gen's staging directory (bad 0), writes config.yaml and
 * run.yaml (rec) there and publishes it as DIR's generation, saying so on msg (may be NULL).
 * When a file was not written (bad 1) or one of these steps fails, nothing is published: the
 * staging directory is removed and errs (may be NULL) says why and that DIR holds the
 * previous results. Returns 0 published, 1 nothing published (the run failed), 2 nothing
 * published because a name in DIR is not the tool's (bad input). */
int dsg_publish(dsg_generation *gen, const dsg_config *cfg, const dsg_run_record *rec, int bad,
                FILE *errs, FILE *msg);

#endif
