/* The handles of the public API (include/gaitdesign.h) and what its files share. */
#ifndef GD_API_IMPL_H
#define GD_API_IMPL_H

#include "dsg_config.h"
#include "dsg_sink.h"
#include "dsg_summary.h"
#include "gaitdesign.h"

struct gd_config {
    dsg_config cfg;
};

/* One gait's table, parsed from its file's text on first use. */
typedef struct {
    char *name; /* the table's name ("cycle", "track", ...), NULL: the file is no table */
    int parsed; /* 0 not yet, 1 done, -1 the text is not a table */
    char **columns;
    double *data;
    char **cells;
    int n_rows, n_cols;
} gd_parsed;

struct gd_results {
    int n_gaits;
    int analysis; /* 1: analysis.csv's columns, 0: summary.csv's */
    dsg_row *rows;
    int *ran;
    dsg_sink *sinks;    /* per gait: its data files */
    gd_parsed **parsed; /* per gait, per blob of its sink */
    int *col;           /* n_cols indices into dsg_summary_columns */
    int n_cols;
    char **text; /* n_gaits x n_cols cells as summary.csv writes them */
};

/* Results over rows (taken: freed with them), ran and sinks (taken; sinks may be NULL). */
int gd_results_make(int n_gaits, int analysis, dsg_row *rows, int *ran, dsg_sink *sinks,
                    gd_results **res, char *err, size_t errlen);

/* Names each gait's tables (res->parsed, one entry per file of its sink). Returns 0, or -1
 * when out of memory. */
int gd_results_name_tables(gd_results *res);

/* Loads the data files the row records from dir into sink (a published run's files, for the
 * tables of its results). Returns 0, or -1 with a message. */
int gd_results_read_files(const char *dir, const dsg_row *row, dsg_sink *sink, char *err,
                          size_t errlen);

/* Writes msg into err (may be NULL) and returns code. */
int gd_fail(int code, char *err, size_t errlen, const char *msg);

#endif
