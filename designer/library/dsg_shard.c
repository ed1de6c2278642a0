#include "dsg_shard.h"

#include <dirent.h>
#include <errno.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "dsg_generation.h"
#include "dsg_io.h"
#include "dsg_provenance.h"

/* rows.bin: this header, then n_rows records of (gait, failed, dsg_row). The rows are the
 * bytes the run computed, so the merged summary is that of one run to the last digit; the
 * header ties them to one build (row layout) and one config text. */
typedef struct {
    char magic[8];
    char commit[64];
    uint64_t config_hash;
    int32_t row_size, n_gaits, shard, n_shards, n_rows;
} part_header;

typedef struct {
    int32_t gait, failed;
    dsg_row row;
} part_record;

static const char part_magic[8] = "gdrows1";

/* FNV-1a: enough to tell one config text from another. */
static uint64_t text_hash(const char *s, size_t n)
{
    uint64_t h = 1469598103934665603ull;
    for (size_t i = 0; i < n; i++)
        h = (h ^ (unsigned char)s[i]) * 1099511628211ull;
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
    if (end == b_text || *end || b < 1 || b > 100000 || a < 0 || a >= b)
        return -1;
    *k = (int)a;
    *n = (int)b;
    return 0;
}

void dsg_shard_dir(char *buf, size_t len, const char *dir, int k, int n)
{
    snprintf(buf, len, "%s/shards/%d-of-%d", dir, k, n);
}

int dsg_shard_lock(const char *dir, int k, int n, int wait, const volatile sig_atomic_t *stop,
                   int *dir_fd, char *err, size_t errlen)
{
    char part[1024];
    dsg_shard_dir(part, sizeof part, dir, k, n);
    *dir_fd = dsg_lock_dir_shared(dir, DSG_LOCK_FILE, wait, stop, err, errlen);
    if (*dir_fd < 0)
        return *dir_fd;
    int fd = dsg_lock_dir(part, DSG_LOCK_FILE, wait, stop, err, errlen);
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
    if (unlink(rows) != 0 && errno != ENOENT) {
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
    part_header h = {.config_hash = text_hash(cfg->text, cfg->text_len),
                     .row_size = (int32_t)sizeof(dsg_row),
                     .n_gaits = cfg->n_gaits,
                     .shard = k,
                     .n_shards = n};
    memcpy(h.magic, part_magic, sizeof h.magic);
    snprintf(h.commit, sizeof h.commit, "%s", dsg_tool_commit);
    for (int i = 0; i < cfg->n_gaits; i++)
        h.n_rows += done[i] != 0;
    dsg_afile af = {0};
    if (dsg_afile_open(&af, part, "rows.bin", err, errlen))
        return -1;
    fwrite(&h, sizeof h, 1, af.f);
    for (int i = 0; i < cfg->n_gaits; i++) {
        if (!done[i])
            continue;
        part_record r = {.gait = i, .failed = failed[i] != 0, .row = rows[i]};
        fwrite(&r, sizeof r, 1, af.f);
    }
    return dsg_afile_commit(&af, err, errlen);
}

static int read_file(const char *path, char **text, size_t *len)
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
        char *nb = cap < (16u << 20) ? realloc(buf, 2 * cap + 1) : NULL;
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
        int k, m, used = 0;
        if (sscanf(e->d_name, "%d-of-%d%n", &k, &m, &used) != 2 || e->d_name[used] || m < 1 ||
            k < 0 || k >= m)
            continue;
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
        if (read_file(cpath, &t, &tl))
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

int dsg_shard_load(const char *dir, int k, int n, const dsg_config *cfg, dsg_row *rows, int *done,
                   int *failed, char *err, size_t errlen)
{
    char part[1024], path[1100];
    dsg_shard_dir(part, sizeof part, dir, k, n);
    snprintf(path, sizeof path, "%s/rows.bin", part);
    FILE *f = fopen(path, "rb");
    if (!f) {
        struct stat sb;
        snprintf(path, sizeof path, "%s/run.yaml", part);
        if (stat(path, &sb) == 0)
            snprintf(err, errlen, "shard %d/%d started but did not finish (%s has no rows.bin)", k,
                     n, part);
        else
            snprintf(err, errlen, "shard %d/%d is missing (no %s)", k, n, part);
        return 1;
    }
    part_header h;
    int status = 0;
    if (fread(&h, sizeof h, 1, f) != 1 || memcmp(h.magic, part_magic, sizeof h.magic) != 0) {
        snprintf(err, errlen, "%s: not the rows of a shard", path);
        status = -1;
    } else if (h.row_size != (int32_t)sizeof(dsg_row) ||
               strncmp(h.commit, dsg_tool_commit, sizeof h.commit) != 0) {
        snprintf(err, errlen, "%s: written by build %.64s, this is %s: re-run the shard", path,
                 h.commit, dsg_tool_commit);
        status = -1;
    } else if (h.config_hash != text_hash(cfg->text, cfg->text_len) || h.n_gaits != cfg->n_gaits ||
               h.shard != k || h.n_shards != n) {
        snprintf(err, errlen, "%s: rows of another config or shard", path);
        status = -1;
    }
    for (int r = 0; status == 0 && r < h.n_rows; r++) {
        part_record rec;
        if (fread(&rec, sizeof rec, 1, f) != 1 || rec.gait < 0 || rec.gait >= cfg->n_gaits ||
            strcmp(rec.row.gait, cfg->gaits[rec.gait].name) != 0) {
            snprintf(err, errlen, "%s: truncated or damaged at row %d", path, r);
            status = -1;
            break;
        }
        rows[rec.gait] = rec.row;
        done[rec.gait] = 1;
        failed[rec.gait] = rec.failed;
    }
    fclose(f);
    return status;
}
