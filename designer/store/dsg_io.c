#include "dsg_io.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static const char tmp_mark[] = ".gd-tmp-";

/* Creates DIR/NAME's temporary relative to DIR's descriptor, never through a link (a
 * planted one is removed as itself, then the name created anew: O_EXCL). */
static int open_tmp(dsg_afile *af, const char *dir, const char *tmp_name)
{
    int dfd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd < 0)
        return -1;
    int fd = -1;
    for (int attempt = 0; fd < 0 && attempt < 2; attempt++) {
        fd = openat(dfd, tmp_name, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
        if (fd < 0 && (errno != EEXIST || unlinkat(dfd, tmp_name, 0) != 0))
            break;
    }
    int e = errno;
    close(dfd);
    errno = e;
    if (fd < 0)
        return -1;
    af->f = fdopen(fd, "w");
    if (!af->f) {
        e = errno;
        close(fd);
        unlink(af->tmp);
        errno = e;
        return -1;
    }
    return 0;
}

int dsg_afile_open(dsg_afile *af, const char *dir, const char *name, char *err, size_t errlen)
{
    char tmp_name[sizeof af->tmp];
    snprintf(af->path, sizeof af->path, "%s/%s", dir, name);
    snprintf(tmp_name, sizeof tmp_name, "%s%ld-%s", tmp_mark, (long)getpid(), name);
    snprintf(af->tmp, sizeof af->tmp, "%s/%s", dir, tmp_name);
    af->f = NULL;
    af->sink = NULL;
    if (open_tmp(af, dir, tmp_name)) {
        snprintf(err, errlen, "cannot write %s: %s", af->tmp, strerror(errno));
        return -1;
    }
    return 0;
}

int dsg_afile_open_to(dsg_afile *af, dsg_sink *sink, const char *dir, const char *name, char *err,
                      size_t errlen)
{
    if (!sink)
        return dsg_afile_open(af, dir, name, err, errlen);
    snprintf(af->path, sizeof af->path, "%s", name);
    af->tmp[0] = '\0';
    af->sink = sink;
    af->mem = NULL;
    af->mem_len = 0;
    af->f = open_memstream(&af->mem, &af->mem_len);
    if (!af->f) {
        snprintf(err, errlen, "cannot keep %s in memory: %s", name, strerror(errno));
        return -1;
    }
    return 0;
}

/* A file kept in memory goes to its sink whole, or not at all. */
static int commit_mem(dsg_afile *af, char *err, size_t errlen)
{
    int bad = ferror(af->f);
    if (fclose(af->f) != 0)
        bad = 1;
    af->f = NULL;
    char *mem = af->mem;
    af->mem = NULL;
    if (bad || dsg_sink_take(af->sink, af->path, mem, af->mem_len)) {
        if (bad)
            free(mem);
        snprintf(err, errlen, "cannot keep %s in memory", af->path);
        return -1;
    }
    return 0;
}

int dsg_afile_commit(dsg_afile *af, char *err, size_t errlen)
{
    if (af->sink)
        return commit_mem(af, err, errlen);
    int bad = ferror(af->f);
    if (fflush(af->f) != 0 || fsync(fileno(af->f)) != 0)
        bad = 1;
    if (fclose(af->f) != 0)
        bad = 1;
    af->f = NULL;
    /* rename(2) replaces a link at the final name itself, never what it points to. */
    if (bad || rename(af->tmp, af->path) != 0) {
        snprintf(err, errlen, "cannot write %s: %s", af->path, strerror(errno));
        unlink(af->tmp);
        return -1;
    }
    return 0;
}

void dsg_afile_abort(dsg_afile *af)
{
    if (af->f)
        fclose(af->f);
    af->f = NULL;
    if (af->sink) {
        free(af->mem);
        af->mem = NULL;
        return;
    }
    unlink(af->tmp);
}

int dsg_read_file(const char *path, size_t max, char **text, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return -1;
    size_t cap = 4096, n = 0;
    char *buf = malloc(cap + 1);
    while (buf) {
        n += fread(buf + n, 1, cap - n, f);
        if (n < cap)
            break;
        char *nb = 2 * cap <= max ? realloc(buf, 2 * cap + 1) : NULL;
        if (!nb)
            free(buf);
        buf = nb;
        cap *= 2;
    }
    int bad = ferror(f);
    fclose(f);
    if (!buf || bad) {
        free(buf);
        return -1;
    }
    buf[n] = '\0';
    *text = buf;
    *len = n;
    return 0;
}

int dsg_prepare_dir(const char *dir, char *err, size_t errlen)
{
    char p[1024];
    snprintf(p, sizeof p, "%s", dir);
    for (char *s = p + 1; *s; s++) {
        if (*s != '/')
            continue;
        *s = '\0';
        if (mkdir(p, 0777) != 0 && errno != EEXIST) {
            snprintf(err, errlen, "cannot create the output directory %s: %s", p, strerror(errno));
            return -1;
        }
        *s = '/';
    }
    if (mkdir(p, 0777) != 0 && errno != EEXIST) {
        snprintf(err, errlen, "cannot create the output directory %s: %s", p, strerror(errno));
        return -1;
    }
    dsg_afile probe = {0};
    if (dsg_afile_open(&probe, dir, "probe", err, errlen)) {
        snprintf(err, errlen, "the output directory %s is not writable: %s", dir, strerror(errno));
        return -1;
    }
    dsg_afile_abort(&probe);
    return 0;
}

void dsg_put_num(FILE *f, double v)
{
    if (isnan(v))
        fputs("nan", f);
    else if (isinf(v))
        fputs(v > 0 ? "inf" : "-inf", f);
    else
        fprintf(f, "%.10g", v);
}

void dsg_put_exact(FILE *f, double v)
{
    if (!isfinite(v)) {
        dsg_put_num(f, v);
        return;
    }
    char buf[32];
    for (int digits = 10; digits <= 17; digits++) {
        snprintf(buf, sizeof buf, "%.*g", digits, v);
        if (digits == 17 || strtod(buf, NULL) == v)
            break;
    }
    fputs(buf, f);
}

void dsg_put_nums(FILE *f, const double *v, int n)
{
    for (int j = 0; j < n; j++) {
        if (j)
            fputc(',', f);
        dsg_put_num(f, v[j]);
    }
}

int dsg_write_rows(dsg_sink *sink, const char *dir, const char *file, const char *header,
                   int n_rows, dsg_put_row *put_row, const void *data, char *err, size_t errlen)
{
    dsg_afile af = {0};
    if (dsg_afile_open_to(&af, sink, dir, file, err, errlen))
        return -1;
    fprintf(af.f, "%s\n", header);
    for (int k = 0; k < n_rows; k++) {
        put_row(af.f, k, data);
        fputc('\n', af.f);
    }
    return dsg_afile_commit(&af, err, errlen);
}

typedef struct {
    const double *rows; /* row-major */
    int n_cols;
} number_table;

static void put_number_row(FILE *f, int k, const void *data)
{
    const number_table *t = data;
    dsg_put_nums(f, t->rows + (size_t)k * t->n_cols, t->n_cols);
}

int dsg_write_table(dsg_sink *sink, const char *dir, const char *file, const char *header,
                    const double *rows, int n_rows, int n_cols, char *err, size_t errlen)
{
    const number_table t = {rows, n_cols};
    return dsg_write_rows(sink, dir, file, header, n_rows, put_number_row, &t, err, errlen);
}
