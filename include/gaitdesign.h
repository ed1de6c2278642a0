/* gaitdesign: natural gaits for a biped robot with compliant feet, as a library.
 *
 * A config (a gait library, as `gaitdesign run` reads it) is loaded into a handle; a run of
 * it returns a results handle that holds the summary (one row per gait, the columns of
 * summary.csv by name, with their units) and each gait's tables (its cycle, tracking runs,
 * resonance curve, multipliers), in memory. With an output directory the run also writes
 * and publishes what the command line writes there, and the command line is this API's
 * first user.
 *
 * Conventions, as in sqlite3.h and cvode.h: opaque handles, made by a function that returns
 * a code and freed by gd_*_free (NULL is a no-op; freeing a handle twice is undefined, like
 * free(3)); every call that can fail returns a gd_code and writes its message into the
 * caller's err buffer (err may be NULL). Messages are the command line's: a bad config names
 * its file, line and key.
 *
 * Threads: there is no global state the caller sees. A config is only read by a run, so one
 * config may serve runs in several threads at once; any other handle is used from one thread
 * at a time. Ipopt's linear solver (MUMPS as Debian builds it) is not reentrant, so the
 * solves of concurrent runs in one process take turns (everything else runs side by side);
 * a fork() of the host while another thread solves waits for that solve. Runs with
 * jobs > 1 solve in worker processes of their own (they end with the run, at its SIGTERM).
 *
 * Process-wide effects, once: the first solve sets glibc's heap to keep 32 MB free between
 * factorisations (mallopt M_TRIM_THRESHOLD, M_TOP_PAD: page faults cost 10 to 20 % of a
 * solve otherwise). The library installs no signal handler; while a run's worker processes
 * work, SIGPIPE is blocked in the calling thread. */
#ifndef GAITDESIGN_H
#define GAITDESIGN_H

#include <signal.h>
#include <stddef.h>
#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

#if defined(GD_BUILDING_LIBRARY) && defined(__GNUC__)
#define GD_API __attribute__((visibility("default")))
#else
#define GD_API
#endif

#define GD_VERSION_MAJOR 0
#define GD_VERSION_MINOR 1

/* What a call returns. The numbers are stable. */
typedef enum {
    GD_OK = 0,       /* done; every gait that ran solved */
    GD_FAILED = 1,   /* done; at least one gait failed (its row's status says why) */
    GD_EINPUT = 2,   /* a bad config, option or output directory (the message says which) */
    GD_EIO = 3,      /* a file could not be written or read: nothing was published */
    GD_EBUSY = 4,    /* the output directory is in use by another run */
    GD_ESTOPPED = 5, /* the stop flag was set: nothing published, nothing returned */
    GD_ENOMEM = 6,   /* out of memory */
    GD_EMISUSE = 7   /* a NULL handle or argument, an index out of range */
} gd_code;

/* A short text for a code ("ok", "gait failed", ...). */
GD_API const char *gd_code_text(int code);

/* The library's version, "MAJOR.MINOR.PATCH", and the git commit it was built from. */
GD_API const char *gd_version(void);
GD_API const char *gd_commit(void);

/* ---- Configs ---- */

typedef struct gd_config gd_config;

/* Loads a config file (SPEC 7). */
GD_API int gd_config_from_file(const char *path, gd_config **cfg, char *err, size_t errlen);

/* The same, saying on progress (NULL: nothing) how far the expansion of a large library
 * has come. */
GD_API int gd_config_from_file_progress(const char *path, FILE *progress, gd_config **cfg,
                                        char *err, size_t errlen);

/* Loads a config from YAML text of len bytes; `source` names it in messages (NULL:
 * "<text>"). */
GD_API int gd_config_from_text(const char *yaml, size_t len, const char *source, gd_config **cfg,
                               char *err, size_t errlen);

/* The built-in library (configs/paper.yaml, the paper's Figure 1(c)). */
GD_API int gd_config_builtin(gd_config **cfg, char *err, size_t errlen);

GD_API void gd_config_free(gd_config *cfg);

/* The library's name; its gaits after sweep expansion, in order. */
GD_API const char *gd_config_library(const gd_config *cfg);
GD_API int gd_config_n_gaits(const gd_config *cfg);
GD_API const char *gd_config_gait_name(const gd_config *cfg, int gait);

/* ---- One gait from code ---- */

/* The robot (SPEC 2): two legs on a hip; units SI. */
typedef struct {
    double leg_mass;      /* kg */
    double leg_length;    /* m */
    double gravity;       /* m/s^2 */
    double leg_stiffness; /* N m/rad, each leg to the vertical */
    double hip_stiffness; /* N m/rad, between the legs */
    double damping;       /* 1/s */
} gd_model;

typedef enum { GD_WALKING, GD_JOGGING, GD_FREE } gd_gait_type;

/* One gait (SPEC 7's gait keys). A value left NaN takes the config's default. */
typedef struct {
    const char *name; /* 1 to 60 of A-Za-z0-9_-. */
    gd_gait_type type;
    double alpha; /* rad, the step's half angle */
    double F_w;   /* N, walking: the foot's force */
    double delta; /* jogging: the share of alpha in contact */
    double gamma; /* N/m, the foot's stiffness (NaN: the default walking_gamma) */
    double u_max; /* N m, the torque bound (NaN: unbounded) */
} gd_gait;

/* The nominal robot of the paper (10 kg, 1 m, 9.81, 100, 100, 0.2). */
GD_API gd_model gd_model_nominal(void);

/* A walking gait of the given name, alpha and F_w, every other value NaN. */
GD_API gd_gait gd_gait_walking(const char *name, double alpha, double F_w);

/* A one-gait config of the robot and gait, checked as a config file is (a bad value names
 * its key). */
GD_API int gd_config_from_gait(const gd_model *model, const gd_gait *gait, gd_config **cfg,
                               char *err, size_t errlen);

/* ---- Runs ---- */

/* Called in the caller's thread after each gait: its index, the gaits finished so far and
 * in all, its status ("ok" or why it failed), its wall time (ms). */
typedef void gd_progress_fn(void *ctx, int gait, int n_done, int n_total, const char *status,
                            double wall_ms);

typedef struct {
    int jobs;                 /* worker processes; 0 or less: one per CPU */
    const char *out;          /* output directory, published whole (SPEC 9.7), or NULL: no file */
    int wait;                 /* with out: wait for the directory's lock instead of GD_EBUSY */
    int shard, n_shards;      /* with out: run part shard of n_shards (SPEC 9.6); n_shards 0: all */
    gd_progress_fn *progress; /* NULL: no call */
    void *progress_ctx;
    FILE *messages; /* progress lines and notes as the command line prints them, or NULL */
    FILE *errors;   /* every error as the command line prints it, or NULL (err has the first) */
    FILE *table;    /* the results table as the command line prints it, or NULL */
    /* Set to nonzero (from any thread or a signal handler) to stop: the solve in progress
     * ends at its next iteration, a simulation at its next step. */
    volatile sig_atomic_t *stop;
    int argc; /* the command line, for DIR/run.yaml (0: "gd_run") */
    char *const *argv;
} gd_run_options;

/* Parses "K/N", a part of a sharded run (0 <= K < N <= 100000). Returns 0, or -1. */
GD_API int gd_shard_parse(const char *text, int *shard, int *n_shards);

/* Defaults: one job per CPU, no directory, no callbacks, nothing printed. */
GD_API void gd_run_options_init(gd_run_options *o);

typedef struct gd_results gd_results;

/* Runs every gait of cfg (the whole pipeline) and returns its results in *res (res may be
 * NULL: none kept). GD_OK and GD_FAILED return results (a failed gait's row says why, its
 * tables are absent), except for a shard, which returns none (its rows are in its part of
 * the directory, for gd_merge); every other code sets *res NULL. o may be NULL (the
 * defaults). */
GD_API int gd_run(const gd_config *cfg, const gd_run_options *o, gd_results **res, char *err,
                  size_t errlen);

/* The natural frequencies alone (`gaitdesign analyze`): rows with the analysis columns
 * (res may be NULL: the rows are not kept, as the command line streams a large library). */
GD_API int gd_analyze(const gd_config *cfg, const gd_run_options *o, gd_results **res, char *err,
                      size_t errlen);

/* Joins the parts of a sharded run in dir (`gaitdesign merge`). cfg: the config the parts
 * ran, or NULL to take theirs. */
GD_API int gd_merge(const char *dir, const gd_config *cfg, const gd_run_options *o, char *err,
                    size_t errlen);

GD_API void gd_results_free(gd_results *res);

/* ---- The summary: one row per gait, the columns of summary.csv ---- */

GD_API int gd_results_n_gaits(const gd_results *res);
/* 1 when the gait ran to its end in this run, else 0. */
GD_API int gd_results_ran(const gd_results *res, int gait);
GD_API int gd_results_n_columns(const gd_results *res);
GD_API const char *gd_results_column_name(const gd_results *res, int col);
/* The column's unit ("rad/s", "N m"; "" for none). */
GD_API const char *gd_results_column_unit(const gd_results *res, int col);
/* 1 when the column holds numbers, 0 text. */
GD_API int gd_results_column_is_number(const gd_results *res, int col);
/* The index of a column by name, or -1. */
GD_API int gd_results_column_index(const gd_results *res, const char *name);
/* A cell as a number (NaN where the stage did not run or the column is text). */
GD_API double gd_results_number(const gd_results *res, int gait, int col);
/* A cell as summary.csv writes it (the pointer lives as long as res). */
GD_API const char *gd_results_text(const gd_results *res, int gait, int col);

/* ---- A gait's tables: its data files, in memory ---- */

/* One table of a gait, named for its file's suffix: "cycle" (<gait>.csv: t s, q1 q2 rad,
 * dq1 dq2 rad/s, u1 u2 N m, phi1 phi2 N), "track", "track_cycles", "frames",
 * "track_frames", "resonance", "floquet", "margins" (their columns as in the user guide).
 * Numbers are those of the file, digit for digit; a text cell is NaN in data and its text
 * in gd_table_text. */
typedef struct {
    int n_rows, n_cols;
    const char *const *columns; /* n_cols names */
    const double *data;         /* n_rows x n_cols, row-major */
    const char *const *cells;   /* n_rows x n_cols texts, row-major */
} gd_table;

/* Fills t with gait's table `name` (pointers into res, valid until gd_results_free). The
 * table is parsed on its first call: res is used from one thread at a time. GD_EINPUT when
 * the gait has no such table (it failed, or the stage was off), with a message. */
GD_API int gd_results_table(const gd_results *res, int gait, const char *name, gd_table *t,
                            char *err, size_t errlen);

/* The names of the tables gait has, in order: index k < count, or NULL past the end. */
GD_API const char *gd_results_table_name(const gd_results *res, int gait, int k);

/* The text of the gait's exported controller header (<gait>_ctl.h, SPEC 10.4), or NULL. */
GD_API const char *gd_results_controller(const gd_results *res, int gait);

#ifdef __cplusplus
}
#endif

#endif
