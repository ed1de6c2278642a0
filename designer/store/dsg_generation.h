/* Output generations (SPEC 9.7) and the lock of an output directory.
 *
 * A run writes its files into a staging directory DIR/.stage-<pid> and publishes them in
 * one step: the staging directory becomes DIR/gen-<n>, and the link DIR/current is swapped
 * to it by rename(2). Every published file is also reached at its SPEC path through a
 * link DIR/<file> -> current/<file>, so a reader of DIR/summary.csv, DIR/<gait>.csv, ...
 * always sees one complete generation; the previous one stays readable until the swap.
 * What a killed run leaves (its staging directory, older generations, temporaries) is
 * removed by the next run into DIR. Only the holder of the directory's lock does any of
 * this. */
#ifndef DSG_GENERATION_H
#define DSG_GENERATION_H

#include <signal.h>
#include <stddef.h>
#include <stdio.h>

/* The lock file of an output directory (or of a shard's part). */
#define DSG_LOCK_FILE ".gaitdesign.lock"

/* Takes the exclusive lock DIR/<name> (flock; the file holds the holder's pid), creating
 * DIR and its parents first. wait: poll until the lock is free or *stop is set, saying once
 * on say (NULL: nothing) whom it waits for. Returns the lock's descriptor (closed on exec;
 * the lock ends with the process), -2 when another process holds it (err names its pid)
 * or the lock is not a plain file of its own, -1 with a message on any other failure. */
int dsg_lock_dir(const char *dir, const char *name, int wait, FILE *say,
                 const volatile sig_atomic_t *stop, char *err, size_t errlen);

/* The same lock taken shared: the shards of a library hold DIR's lock so while they run
 * (side by side), so that a merge or a whole run (exclusive) never runs beside one. */
int dsg_lock_dir_shared(const char *dir, const char *name, int wait, FILE *say,
                        const volatile sig_atomic_t *stop, char *err, size_t errlen);

/* Removes the temporaries (.gd-tmp-<pid>-...) a killed process left in dir (a shard's part,
 * under its lock). Returns 0 or -1. */
int dsg_remove_temporaries(const char *dir);

/* The largest generation number: DIR/gen-<n> beyond it, or DIR/current pointing there, is
 * not the tool's (exit 2), never an overflow. */
#define DSG_GENERATION_MAX 1000000000L

/* Where `analyze` publishes when its DIR holds a run's results: DIR/analyze. */
#define DSG_ANALYZE_DIR "analyze"

/* 1 when DIR holds the results of a run or a merge (DIR/summary.csv, a link or a file). */
int dsg_holds_run_results(const char *dir);

typedef struct {
    char dir[1024];   /* the output directory */
    char stage[1100]; /* where this run writes: DIR/.stage-<pid> */
    long number;      /* of the generation it publishes: DIR/gen-<number> */
} dsg_generation;

/* With DIR locked: removes what earlier runs left unfinished (only what the tool marked as
 * its own) and creates the staging directory. Returns 0, -2 when DIR/current or the
 * generation number is not the tool's (bad input: exit 2), or -1 with a message. */
int dsg_generation_begin(dsg_generation *g, const char *dir, char *err, size_t errlen);

/* Publishes the staging directory as the current generation and removes the previous one
 * and the links of files it alone had. Returns 0; -2 when a name the generation needs in
 * DIR is taken by a file that is not the tool's (nothing published); or -1 with a message
 * (the previous generation is then still the current one, unless the swap itself was
 * done). */
int dsg_generation_publish(dsg_generation *g, char *err, size_t errlen);

/* Removes the staging directory: nothing of the run is published. */
void dsg_generation_abandon(dsg_generation *g);

/* Removes a directory and everything in it (not following links). Returns 0 or -1. */
int dsg_remove_tree(const char *path);

#endif
