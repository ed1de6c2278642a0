#include "dsg_shard.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "dsg_generation.h"
#include "dsg_io.h"
#include "dsg_provenance.h"

/* rows.bin: this header and its checksum, then n_rows records of (gait, failed, dsg_row),
 * each followed by its checksum. The rows are the bytes the run computed, so the merged
 * summary is that of one run to the last digit; the header ties them to one format, one
 * build (its commit and row layout), one config text and one part. */
typedef struct {
    char magic[8];
    int32_t version;
    char commit[64];
    uint64_t config_hash;
    int32_t row_size, n_gaits, shard, n_shards, n_rows;
} part_header;

typedef struct {
    int32_t gait, failed;
    dsg_row row;
} part_record;

static const char part_magic[8] = "gdrows";
enum { part_version = 2 };

/* FNV-1a 64: tells one config text from another, and a record from a damaged copy. */
static uint64_t text_hash(const void *data, size_t n)
{
    const unsigned char *s = data;
    uint64_t h = 14695981039346656037ull; /* the FNV offset basis */
    for (size_t i = 0; i < n; i++)
        h = (h ^ s[i]) * 1099511628211ull;
    return h;
}

int dsg_shard_parse(const char *text, int *k, int *n)
{
    char *end;
    long a = strtol(text, &end, 10);
    if (end == text || *end != '/')
        return -1;
    const char *b_text = end + 1;
    long b = strtol(b_text, &end, 10);
    if (end == b_text || *end || b < 1 || b > DSG_SHARD_MAX || a < 0 || a >= b)
        return -1;
    *k = (int)a;
    *n = (int)b;
    return 0;
}

void dsg_shard_dir(char *buf, size_t len, const char *dir, int k, int n)
{
    snprintf(buf, len, "%s/shards/%d-of-%d", dir, k, n);
}

int dsg_shard_lock(const char *dir, int k, int n, int wait, FILE *say,
                   const volatile sig_atomic_t *stop, int *dir_fd, char *err, size_t errlen)
{
    char part[1024];
    dsg_shard_dir(part, sizeof part, dir, k, n);
    *dir_fd = dsg_lock_dir_shared(dir, DSG_LOCK_FILE, wait, say, stop, err, errlen);
    if (*dir_fd < 0)
        return *dir_fd;
    int fd = dsg_lock_dir(part, DSG_LOCK_FILE, wait, say, stop, err, errlen);
    if (fd < 0) {
        close(*dir_fd);
        *dir_fd = -1;
    }
    return fd;
}

int dsg_shard_begin(const char *dir, int k, int n, char *err, size_t errlen)
{
    char part[1024], rows[1100];
    dsg_shard_dir(part, sizeof part, dir, k, n);
    if (dsg_prepare_dir(part, err, errlen))
        return -1;
    snprintf(rows, sizeof rows, "%s/rows.bin", part);
    /* What a shard killed here left half-written goes with its rows. */
    if (dsg_remove_temporaries(part) != 0 || (unlink(rows) != 0 && errno != ENOENT)) {
        snprintf(err, errlen, "%s: cannot remove the old rows: %s", rows, strerror(errno));
        return -1;
    }
    return 0;
}

int dsg_shard_save(const char *dir, int k, int n, const dsg_config *cfg, const dsg_row *rows,
                   const int *done, const int *failed, char *err, size_t errlen)
{
    char part[1024];
    dsg_shard_dir(part, sizeof part, dir, k, n);
    part_header h;
    memset(&h, 0, sizeof h); /* the padding too: the checksum covers every byte */
    memcpy(h.magic, part_magic, sizeof h.magic);
    h.version = part_version;
    snprintf(h.commit, sizeof h.commit, "%s", dsg_tool_commit);
    h.config_hash = text_hash(cfg->text, cfg->text_len);
    h.row_size = (int32_t)sizeof(dsg_row);
    h.n_gaits = cfg->n_gaits;
    h.shard = k;
    h.n_shards = n;
    for (int i = 0; i < cfg->n_gaits; i++)
        h.n_rows += done[i] != 0;
    dsg_afile af = {0};
    if (dsg_afile_open(&af, part, "rows.bin", err, errlen))
        return -1;
    uint64_t sum = text_hash(&h, sizeof h);
    fwrite(&h, sizeof h, 1, af.f);
    fwrite(&sum, sizeof sum, 1, af.f);
    part_record *r = calloc(1, sizeof *r);
    for (int i = 0; r && i < cfg->n_gaits; i++) {
        if (!done[i])
            continue;
        memset(r, 0, sizeof *r);
        r->gait = i;
        r->failed = failed[i] != 0;
        r->row = rows[i];
        sum = text_hash(r, sizeof *r);
        fwrite(r, sizeof *r, 1, af.f);
        fwrite(&sum, sizeof sum, 1, af.f);
    }
    if (!r) {
        dsg_afile_abort(&af);
        snprintf(err, errlen, "%s/rows.bin: out of memory", part);
        return -1;
    }
    free(r);
    return dsg_afile_commit(&af, err, errlen);
}

/* The largest file of a part (its rows, its config) that is read. */
enum { SHARD_FILE_MAX = 16 << 20 };

/* A part directory's name K-of-N (decimal digits): 0 with K and N when they are those of
 * --shard K/N, -1 when they are not (out of range), 1 when it is not such a name. */
static int part_name(const char *name, int *k, int *n)
{
    const char *of = strstr(name, "-of-");
    size_t lk = of ? (size_t)(of - name) : 0, ln = of ? strlen(of + 4) : 0;
    if (!of || lk == 0 || ln == 0 || strspn(name, "0123456789") != lk ||
        strspn(of + 4, "0123456789") != ln)
        return 1;
    if (lk > 9 || ln > 9)
        return -1;
    char text[32];
    snprintf(text, sizeof text, "%.*s/%s", (int)lk, name, of + 4);
    return dsg_shard_parse(text, k, n) == 0 ? 0 : -1;
}

int dsg_shard_find(const char *dir, int *n, char **text, size_t *len, char *path, size_t pathlen,
                   char *err, size_t errlen)
{
    char sdir[1100];
    snprintf(sdir, sizeof sdir, "%s/shards", dir);
    DIR *d = opendir(sdir);
    if (!d) {
        snprintf(err, errlen, "%s: no shards to merge (%s)", dir, strerror(errno));
        return -1;
    }
    *n = 0;
    *text = NULL;
    int status = 0;
    struct dirent *e;
    while (status == 0 && (e = readdir(d)) != NULL) {
        int k, m, pn = part_name(e->d_name, &k, &m);
        if (pn == 1)
            continue; /* not a part's name: not the merge's */
        if (pn < 0) {
            snprintf(err, errlen,
                     "%s/%s: not a part of --shard K/N (0 <= K < N <= %d): remove it, or run "
                     "the shards with such an N",
                     sdir, e->d_name, DSG_SHARD_MAX);
            status = -1;
            break;
        }
        if (*n && m != *n) {
            snprintf(err, errlen,
                     "%s holds parts of %d and of %d shards: remove the stale ones (run "
                     "every shard with the same N)",
                     sdir, *n, m);
            status = -1;
            break;
        }
        *n = m;
        char cpath[1400];
        snprintf(cpath, sizeof cpath, "%s/%s/config.yaml", sdir, e->d_name);
        char *t;
        size_t tl;
        if (dsg_read_file(cpath, SHARD_FILE_MAX, &t, &tl))
            continue; /* a part that never got going: the merge names it */
        if (!*text) {
            *text = t;
            *len = tl;
            snprintf(path, pathlen, "%s", cpath);
        } else if (tl != *len || memcmp(t, *text, tl) != 0) {
            snprintf(err, errlen, "%s differs from %s: the parts ran different configs", cpath,
                     path);
            status = -1;
            free(t);
        } else {
            free(t);
        }
    }
    closedir(d);
    if (status == 0 && !*text) {
        snprintf(err, errlen, "%s: no shard with a config.yaml to merge", sdir);
        status = -1;
    }
    if (status) {
        free(*text);
        *text = NULL;
    }
    return status;
}

/* "" when every text field of the row ends inside its array and is one CSV field (no
 * comma, quote or control character), else the column that is not. */
static const char *bad_text(const dsg_row *row)
{
    for (int c = 0; c < dsg_n_summary_columns; c++) {
        const dsg_summary_column *col = &dsg_summary_columns[c];
        if (col->type != DSG_COL_TEXT)
            continue;
        const char *f = (const char *)row + col->field;
        const char *nul = memchr(f, '\0', col->size);
        if (!nul)
            return col->name;
        for (const char *q = f; q < nul; q++)
            if ((unsigned char)*q < 0x20 || *q == ',' || *q == '"' || *q == 0x7f)
                return col->name;
    }
    return "";
}

/* 1 when text ends inside its n bytes and is printable ASCII. */
static int readable(const char *text, size_t n)
{
    const char *nul = memchr(text, '\0', n);
    for (const char *q = text; nul && q < nul; q++)
        if ((unsigned char)*q < 0x20 || (unsigned char)*q > 0x7e)
            return 0;
    return nul != NULL;
}

/* The header of part k of n, checked against cfg and the build. Returns 0, or -1. */
static int check_header(const part_header *h, uint64_t sum, const char *name, int k, int n,
                        const dsg_config *cfg, int expected, const char *commit, char *err,
                        size_t errlen)
{
    if (memcmp(h->magic, part_magic, sizeof h->magic) != 0)
        snprintf(err, errlen, "%s: not the rows of a shard", name);
    else if (h->version != part_version)
        snprintf(err, errlen, "%s: part format %d, this build reads %d", name, (int)h->version,
                 part_version);
    else if (sum != text_hash(h, sizeof *h))
        snprintf(err, errlen, "%s: the header's checksum does not match: damaged", name);
    else if (!readable(h->commit, sizeof h->commit))
        snprintf(err, errlen, "%s: written by a build of no readable name", name);
    else if (h->row_size != (int32_t)sizeof(dsg_row) || (commit && strcmp(h->commit, commit) != 0))
        snprintf(err, errlen, "%s: written by build %s, this is %s", name, h->commit,
                 commit ? commit : "any");
    else if (h->config_hash != text_hash(cfg->text, cfg->text_len) || h->n_gaits != cfg->n_gaits)
        snprintf(err, errlen, "%s: rows of another config", name);
    else if (h->shard != k || h->n_shards != n)
        snprintf(err, errlen, "%s: the rows of shard %d/%d, not of %d/%d", name, (int)h->shard,
                 (int)h->n_shards, k, n);
    else if (h->n_rows != expected)
        snprintf(err, errlen, "%s: %d rows, the part has %d gaits", name, (int)h->n_rows, expected);
    else
        return 0;
    return -1;
}

/* Record r of a part, checked: its checksum, a gait of this part not seen before, its
 * name, its text fields. Returns 0, or -1. */
static int check_record(const part_record *rec, uint64_t sum, const char *name, int r, int k,
                        const dsg_config *cfg, const int *shard_of, const int *done, char *err,
                        size_t errlen)
{
    const char *bad;
    if (sum != text_hash(rec, sizeof *rec))
        snprintf(err, errlen, "%s: record %d: its checksum does not match: damaged", name, r);
    else if (rec->gait < 0 || rec->gait >= cfg->n_gaits || shard_of[rec->gait] != k)
        snprintf(err, errlen, "%s: record %d: gait %d is not one of this part's", name, r,
                 (int)rec->gait);
    else if (done[rec->gait])
        snprintf(err, errlen, "%s: record %d: gait %s a second time", name, r,
                 cfg->gaits[rec->gait].name);
    else if ((rec->failed != 0 && rec->failed != 1) || *(bad = bad_text(&rec->row)))
        snprintf(err, errlen, "%s: record %d: the field %s is not one line of text", name, r,
                 rec->failed != 0 && rec->failed != 1 ? "failed" : bad);
    else if (strcmp(rec->row.gait, cfg->gaits[rec->gait].name) != 0)
        snprintf(err, errlen, "%s: record %d: names gait %s, gait %d is %s", name, r, rec->row.gait,
                 (int)rec->gait, cfg->gaits[rec->gait].name);
    else
        return 0;
    return -1;
}

static size_t part_size(int n_rows)
{
    return sizeof(part_header) + sizeof(uint64_t) +
           (size_t)n_rows * (sizeof(part_record) + sizeof(uint64_t));
}

int dsg_shard_parse_part(const void *data, size_t len, const char *name, int k, int n,
                         const dsg_config *cfg, const int *shard_of, const char *commit,
                         dsg_row *rows, int *done, int *failed, char *err, size_t errlen)
{
    int expected = 0;
    for (int i = 0; i < cfg->n_gaits; i++)
        expected += shard_of[i] == k;
    part_header h;
    uint64_t sum;
    if (len < part_size(0)) {
        snprintf(err, errlen, "%s: %zu bytes, shorter than a header: not the rows of a shard", name,
                 len);
        return -1;
    }
    memcpy(&h, data, sizeof h);
    memcpy(&sum, (const char *)data + sizeof h, sizeof sum);
    if (check_header(&h, sum, name, k, n, cfg, expected, commit, err, errlen))
        return -1;
    if (len != part_size(expected)) {
        snprintf(err, errlen, "%s: %zu bytes, %d records take %zu: truncated or damaged", name, len,
                 expected, part_size(expected));
        return -1;
    }
    part_record *rec = malloc(sizeof *rec);
    int *seen = calloc((size_t)(cfg->n_gaits ? cfg->n_gaits : 1), sizeof *seen);
    int status = rec && seen ? 0 : -1;
    if (status)
        snprintf(err, errlen, "%s: out of memory", name);
    const char *p = (const char *)data + part_size(0);
    for (int r = 0; status == 0 && r < expected; r++, p += sizeof *rec + sizeof sum) {
        memcpy(rec, p, sizeof *rec);
        memcpy(&sum, p + sizeof *rec, sizeof sum);
        status = check_record(rec, sum, name, r, k, cfg, shard_of, seen, err, errlen);
        seen[status == 0 ? rec->gait : 0] |= status == 0;
    }
    /* All or nothing: the rows are taken only when every record passed. */
    p = (const char *)data + part_size(0);
    for (int r = 0; status == 0 && r < expected; r++, p += sizeof *rec + sizeof sum) {
        memcpy(rec, p, sizeof *rec);
        rows[rec->gait] = rec->row;
        dsg_row_recode(&rows[rec->gait]);
        done[rec->gait] = 1;
        failed[rec->gait] = rec->failed;
    }
    free(rec);
    free(seen);
    return status;
}

/* The bytes of path into a malloc'ed buffer, when it is a regular file of at most max bytes
 * (never read further). Returns 0, 1 when it is absent, -1 with a message. */
static int read_part(const char *path, size_t max, char **data, size_t *len, char *err,
                     size_t errlen)
{
    int fd = open(path, O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0 && errno == ENOENT)
        return 1;
    struct stat sb;
    if (fd < 0 || fstat(fd, &sb) != 0 || !S_ISREG(sb.st_mode) || (size_t)sb.st_size > max) {
        snprintf(err, errlen, "%s: not a plain file of at most %zu bytes (the rows of its gaits)",
                 path, max);
        if (fd >= 0)
            close(fd);
        return -1;
    }
    *len = (size_t)sb.st_size;
    *data = malloc(*len ? *len : 1);
    size_t got = 0;
    while (*data && got < *len) {
        ssize_t r = read(fd, *data + got, *len - got);
        if (r < 0 && errno == EINTR)
            continue;
        if (r <= 0)
            break;
        got += (size_t)r;
    }
    close(fd);
    if (!*data || got != *len) {
        free(*data);
        snprintf(err, errlen, "%s: cannot read it", path);
        return -1;
    }
    return 0;
}

int dsg_shard_load(const char *dir, int k, int n, const dsg_config *cfg, const int *shard_of,
                   dsg_row *rows, int *done, int *failed, char *err, size_t errlen)
{
    char part[1024], path[1100];
    dsg_shard_dir(part, sizeof part, dir, k, n);
    snprintf(path, sizeof path, "%s/rows.bin", part);
    int expected = 0;
    for (int i = 0; i < cfg->n_gaits; i++)
        expected += shard_of[i] == k;
    char *data = NULL;
    size_t len = 0;
    int st = read_part(path, part_size(expected), &data, &len, err, errlen);
    if (st == 1) {
        struct stat sb;
        snprintf(path, sizeof path, "%s/run.yaml", part);
        if (stat(path, &sb) == 0)
            snprintf(err, errlen, "shard %d/%d started but did not finish (%s has no rows.bin)", k,
                     n, part);
        else
            snprintf(err, errlen, "shard %d/%d is missing (no %s)", k, n, part);
        return 1;
    }
    if (st == 0) {
        st = dsg_shard_parse_part(data, len, path, k, n, cfg, shard_of, dsg_tool_commit, rows, done,
                                  failed, err, errlen);
        free(data);
    }
    return st;
}
