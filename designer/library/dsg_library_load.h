/* A gait library's config, loaded for a run: the config's own checks (dsg_config.h), then
 * the library's (no two files of the run with one name). */
#ifndef DSG_LIBRARY_LOAD_H
#define DSG_LIBRARY_LOAD_H

#include <stddef.h>
#include <stdio.h>

#include "dsg_config.h"

/* Loads and checks a config file. Returns 0, or -1 with "FILE:LINE: key: reason" in err. */
int dsg_library_load_file(const char *path, dsg_config *cfg, char *err, size_t errlen);

/* The same, saying on progress (NULL: nothing) how far the expansion of a large library
 * has come. */
int dsg_library_load_file_progress(const char *path, FILE *progress, dsg_config *cfg, char *err,
                                   size_t errlen);

/* Same from a string in memory; `source` names it in messages. */
int dsg_library_load_data(const char *yaml, size_t len, const char *source, dsg_config *cfg,
                          char *err, size_t errlen);

#endif
