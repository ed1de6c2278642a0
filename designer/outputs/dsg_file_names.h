/* The names of the files a run writes into its output directory: the library's own
 * (dsg_library_outputs, sweep_<entry>.csv/.png among them once per swept entry) and
 * <gait><suffix> per gait output (dsg_gait_outputs). Two gaits, or a gait and the library, must
 * never write the same name: the config loader refuses such names. */
#ifndef DSG_FILE_NAMES_H
#define DSG_FILE_NAMES_H

#include <stddef.h>

#include "dsg_config.h"

/* Looks for two files of cfg's run with one name. Returns 0 when there are none, 1 with
 * *gi the gait whose file collides, *other the other gait (-1: a file of the library) and
 * the name in file, -1 out of memory. */
int dsg_file_names_collision(const dsg_config *cfg, int *gi, int *other, char *file, size_t len);

/* No two files of cfg's run share a name: 0, else -1 with "FILE:LINE: key 'gaits[i].name':
 * ..." in err, as the config loader words its errors. */
int dsg_file_names_check(const dsg_config *cfg, char *err, size_t errlen);

/* The length of the longest file name cfg's run writes. */
size_t dsg_file_names_longest(const dsg_config *cfg);

#endif
