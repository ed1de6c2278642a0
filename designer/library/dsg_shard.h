/* Shards of a library (SPEC 9.6). `run --shard K/N` runs part K of N (whole warm-start
 * chains, dsg_shard_of_gaits) and leaves its rows in DIR/shards/K-of-N/rows.bin next to its
 * config.yaml, run.yaml and the part's per-gait files (under the part's lock). The merge reads
 * the parts back into the rows of the whole library. */
#ifndef DSG_SHARD_H
#define DSG_SHARD_H

#include <signal.h>
#include <stddef.h>
#include <stdio.h>

#include "dsg_config.h"
#include "dsg_summary.h"

/* The largest N of --shard K/N and of a part directory a merge reads. */
#define DSG_SHARD_MAX 100000

/* Parses "K/N" (0 <= K < N <= DSG_SHARD_MAX). Returns 0, or -1. */
int dsg_shard_parse(const char *text, int *k, int *n);

/* DIR/shards/K-of-N into buf. */
void dsg_shard_dir(char *buf, size_t len, const char *dir, int k, int n);

/* Locks part k of n for this process: DIR's lock shared (no merge or whole run beside it;
 * its descriptor in *dir_fd) and the part's own exclusive. wait, say, stop: as dsg_lock_dir.
 * Returns the part lock's descriptor, or -2 / -1 as dsg_lock_dir (nothing held then). */
int dsg_shard_lock(const char *dir, int k, int n, int wait, FILE *say,
                   const volatile sig_atomic_t *stop, int *dir_fd, char *err, size_t errlen);

/* Creates the part's directory and drops its old rows (and the temporaries a killed shard
 * left), so that a part that does not finish is seen as such. Returns 0, or -1 with a
 * message. */
int dsg_shard_begin(const char *dir, int k, int n, char *err, size_t errlen);

/* Writes the part's rows: those with done[i] set, with failed[i]. Returns 0, or -1. */
int dsg_shard_save(const char *dir, int k, int n, const dsg_config *cfg, const dsg_row *rows,
                   const int *done, const int *failed, char *err, size_t errlen);

/* The parts found in DIR/shards: their count N (all parts must agree on it), and the text
 * of their config (all identical), malloc'ed into *text. Returns 0, or -1 with a message. */
int dsg_shard_find(const char *dir, int *n, char **text, size_t *len, char *path, size_t pathlen,
                   char *err, size_t errlen);

/* Reads part k of n (shard_of: the part of each gait, dsg_shard_of_gaits) into rows, done
 * and failed (entries of its gaits only). Returns 0; 1 when the part has no rows (reason in
 * err: never started, or did not finish); -1 when its rows are damaged or do not belong to
 * cfg, to this part or to this build (err names the file and the record). */
int dsg_shard_load(const char *dir, int k, int n, const dsg_config *cfg, const int *shard_of,
                   dsg_row *rows, int *done, int *failed, char *err, size_t errlen);

/* The checks of dsg_shard_load on the bytes of a part (name: for the messages; commit: the
 * build whose parts are taken, NULL for any): the format version, the header's and every
 * record's checksum, the config's hash, the part, the count of rows, each record's gait
 * (one of the part's, once) and text fields (NUL inside, one CSV field). All rows are taken
 * or none. Returns 0, or -1 with a message. */
int dsg_shard_parse_part(const void *data, size_t len, const char *name, int k, int n,
                         const dsg_config *cfg, const int *shard_of, const char *commit,
                         dsg_row *rows, int *done, int *failed, char *err, size_t errlen);

#endif
