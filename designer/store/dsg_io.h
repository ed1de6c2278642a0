/* Output files written whole or not at all: a temporary name in the same directory, then
 * rename(2). */
#ifndef DSG_IO_H
#define DSG_IO_H

#include <stddef.h>
#include <stdio.h>

#include "dsg_sink.h"

typedef struct {
    FILE *f;
    char tmp[1024];
    char path[1024];
    dsg_sink *sink; /* not NULL: the file goes to memory (dsg_afile_open_to) */
    char *mem;
    size_t mem_len;
} dsg_afile;

/* Opens DIR/NAME for writing under a temporary name. Returns 0, or -1 with a message. */
int dsg_afile_open(dsg_afile *af, const char *dir, const char *name, char *err, size_t errlen);

/* The same into sink when it is not NULL: the file's text is added to it at the commit
 * (named NAME), and nothing is written on disk. */
int dsg_afile_open_to(dsg_afile *af, dsg_sink *sink, const char *dir, const char *name, char *err,
                      size_t errlen);

/* Flushes, closes and renames into place. Returns 0, or -1 (the old file stays). */
int dsg_afile_commit(dsg_afile *af, char *err, size_t errlen);

/* Drops a file that will not be committed. */
void dsg_afile_abort(dsg_afile *af);

/* A number in a CSV file: full precision, "nan", "inf" and "-inf" spelled out. */
void dsg_put_num(FILE *f, double v);

/* A number that reads back as itself: the fewest digits from 10 to 17 that do (the
 * summary's cells, which callers compare to the library's results). */
void dsg_put_exact(FILE *f, double v);

/* n numbers (dsg_put_num) separated by commas, with no line end. */
void dsg_put_nums(FILE *f, const double *v, int n);

/* Writes row k of a table (its cells, without the line end) from the writer's data. */
typedef void dsg_put_row(FILE *f, int k, const void *data);

/* Writes DIR/FILE atomically (into sink instead when it is not NULL, dsg_afile_open_to): the
 * header line, then n_rows rows, each by put_row and a line end. Returns 0, or -1 with a
 * message. */
int dsg_write_rows(dsg_sink *sink, const char *dir, const char *file, const char *header,
                   int n_rows, dsg_put_row *put_row, const void *data, char *err, size_t errlen);

/* The same with n_rows rows of n_cols numbers (row-major). */
int dsg_write_table(dsg_sink *sink, const char *dir, const char *file, const char *header,
                    const double *rows, int n_rows, int n_cols, char *err, size_t errlen);

/* The whole of a file under max bytes, NUL-terminated (malloc'ed into *text, its length in
 * *len). Returns 0, or -1 (errno says why; a file of max bytes or more is refused). */
int dsg_read_file(const char *path, size_t max, char **text, size_t *len);

/* Creates DIR and its parents, and checks that a file can be written in it. */
int dsg_prepare_dir(const char *dir, char *err, size_t errlen);

#endif
