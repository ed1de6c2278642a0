/* Files kept in memory: what a gait's writers would put in its directory, as named texts,
 * when a run writes no files (the library's API, gd_run without an output directory). */
#ifndef DSG_SINK_H
#define DSG_SINK_H

#include <stddef.h>

typedef struct {
    char *name; /* the file's name in its directory */
    char *data; /* its bytes, NUL-terminated (len excludes the NUL) */
    size_t len;
} dsg_blob;

typedef struct {
    dsg_blob *blobs;
    int n, cap;
} dsg_sink;

/* Adds a copy of name and takes data (malloc'ed, len bytes plus a NUL); a blob of that name
 * is replaced. Returns 0, or -1 when out of memory (data is freed). */
int dsg_sink_take(dsg_sink *s, const char *name, char *data, size_t len);

/* The blob of that name, or NULL. */
const dsg_blob *dsg_sink_find(const dsg_sink *s, const char *name);

/* Drops the blob of that name, if any. */
void dsg_sink_drop(dsg_sink *s, const char *name);

void dsg_sink_free(dsg_sink *s);

#endif
