/* nftw(3) is an X/Open function, flock(2) a BSD one. */
#define _GNU_SOURCE
#include "dsg_generation.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <ftw.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "dsg_io.h"

static const char stage_mark[] = ".stage-", gen_mark[] = "gen-", current[] = "current";
static const char tmp_mark[] = ".gd-tmp-";

static int starts(const char *s, const char *prefix)
{
    return strncmp(s, prefix, strlen(prefix)) == 0;
}

/* The pid written in a lock file, or 0. */
static long lock_holder(int fd)
{
    char buf[32] = "";
    ssize_t n = pread(fd, buf, sizeof buf - 1, 0);
    buf[n > 0 ? n : 0] = '\0';
    return strtol(buf, NULL, 10);
}

/* DIR/name opened relative to DIR's descriptor, never through a link (O_NOFOLLOW), and
 * only when it is a regular file of one name (a FIFO would block, a device or a hard link
 * to a file elsewhere is not ours): else -1 with *foreign set. */
static int open_lock(const char *dir, const char *name, int *foreign)
{
    *foreign = 0;
    int dfd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd < 0)
        return -1;
    int fd = openat(dfd, name, O_RDWR | O_CREAT | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC, 0644);
    int e = errno;
    close(dfd);
    struct stat sb;
    if (fd < 0 && e == ELOOP)
        *foreign = 1;
    if (fd >= 0 && (fstat(fd, &sb) != 0 || !S_ISREG(sb.st_mode) || sb.st_nlink != 1)) {
        close(fd);
        fd = -1;
        *foreign = 1;
    }
    errno = e;
    return fd;
}

/* The lock in either mode: exclusive (a whole run, a merge: the holder's pid written in
 * the file) or shared (the shards of one library, side by side). */
static int lock_dir(const char *dir, const char *name, int shared, int wait,
                    const volatile sig_atomic_t *stop, char *err, size_t errlen)
{
    if (dsg_prepare_dir(dir, err, errlen))
        return -1;
    char path[1400];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    int foreign;
    int fd = open_lock(dir, name, &foreign);
    if (fd < 0) {
        if (foreign)
            snprintf(err, errlen,
                     "the lock %s is not a plain file of its own (a symbolic link, a hard link "
                     "or a special file): refused, nothing written through it",
                     path);
        else
            snprintf(err, errlen, "cannot open the lock %s: %s", path, strerror(errno));
        return foreign ? -2 : -1;
    }
    for (;;) {
        if (flock(fd, (shared ? LOCK_SH : LOCK_EX) | LOCK_NB) == 0)
            break;
        if (errno != EWOULDBLOCK && errno != EINTR) {
            snprintf(err, errlen, "cannot lock %s: %s", path, strerror(errno));
            close(fd);
            return -1;
        }
        if (!wait || (stop && *stop)) {
            /* Held shared (it can be taken so): shards are running, no pid to name. */
            if (!shared && flock(fd, LOCK_SH | LOCK_NB) == 0)
                snprintf(err, errlen,
                         "%s is in use by the shards running there (lock %s); wait for them to "
                         "end, or give --wait",
                         dir, path);
            else
                snprintf(err, errlen,
                         "%s is in use by another run (pid %ld, lock %s); wait for it to end, "
                         "or give --wait",
                         dir, lock_holder(fd), path);
            close(fd);
            return -2;
        }
        struct timespec ts = {.tv_sec = 0, .tv_nsec = 100000000L};
        nanosleep(&ts, NULL);
    }
    if (shared)
        return fd;
    char pid[32];
    int n = snprintf(pid, sizeof pid, "%ld\n", (long)getpid());
    if (ftruncate(fd, 0) != 0 || pwrite(fd, pid, (size_t)n, 0) != n) {
        snprintf(err, errlen, "cannot write %s: %s", path, strerror(errno));
        close(fd);
        return -1;
    }
    return fd;
}

int dsg_lock_dir(const char *dir, const char *name, int wait, const volatile sig_atomic_t *stop,
                 char *err, size_t errlen)
{
    return lock_dir(dir, name, 0, wait, stop, err, errlen);
}

int dsg_lock_dir_shared(const char *dir, const char *name, int wait,
                        const volatile sig_atomic_t *stop, char *err, size_t errlen)
{
    return lock_dir(dir, name, 1, wait, stop, err, errlen);
}

static int remove_entry(const char *path, const struct stat *sb, int type, struct FTW *ftw)
{
    (void)sb;
    (void)ftw;
    return (type == FTW_DP ? rmdir(path) : unlink(path)) == 0 || errno == ENOENT ? 0 : -1;
}

int dsg_remove_tree(const char *path)
{
    struct stat sb;
    if (lstat(path, &sb) != 0)
        return errno == ENOENT ? 0 : -1;
    if (!S_ISDIR(sb.st_mode))
        return unlink(path);
    return nftw(path, remove_entry, 16, FTW_DEPTH | FTW_PHYS);
}

/* The number of DIR/current's generation, or 0 when there is none. */
static long current_number(const char *dir)
{
    char link[1100], target[256];
    snprintf(link, sizeof link, "%s/%s", dir, current);
    ssize_t n = readlink(link, target, sizeof target - 1);
    if (n <= 0)
        return 0;
    target[n] = '\0';
    return starts(target, gen_mark) ? strtol(target + strlen(gen_mark), NULL, 10) : 0;
}

/* 1 when DIR/name is a link to current/name (one of the links this module makes). */
static int is_our_link(const char *dir, const char *name)
{
    char p[1400], target[1400], want[1400];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    ssize_t n = readlink(p, target, sizeof target - 1);
    if (n <= 0)
        return 0;
    target[n] = '\0';
    snprintf(want, sizeof want, "%s/%s", current, name);
    return strcmp(target, want) == 0;
}

/* Removes staging directories, temporaries and every generation but keep (0: all but the
 * current one) and links that lead nowhere. */
static int sweep_dir(const char *dir, long keep)
{
    long cur = current_number(dir);
    DIR *d = opendir(dir);
    if (!d)
        return -1;
    struct dirent *e;
    int st = 0;
    while ((e = readdir(d)) != NULL) {
        const char *s = e->d_name;
        char p[1400];
        snprintf(p, sizeof p, "%s/%s", dir, s);
        int gen = starts(s, gen_mark);
        long n = gen ? strtol(s + strlen(gen_mark), NULL, 10) : 0;
        if (starts(s, stage_mark) || starts(s, tmp_mark) ||
            (gen && n != cur && n != keep && n > 0)) {
            if (dsg_remove_tree(p) != 0)
                st = -1;
        } else if (is_our_link(dir, s) && access(p, F_OK) != 0) {
            unlink(p);
        }
    }
    closedir(d);
    return st;
}

int dsg_holds_run_results(const char *dir)
{
    char p[1100];
    struct stat sb;
    snprintf(p, sizeof p, "%s/summary.csv", dir);
    return lstat(p, &sb) == 0;
}

int dsg_generation_begin(dsg_generation *g, const char *dir, char *err, size_t errlen)
{
    memset(g, 0, sizeof *g);
    snprintf(g->dir, sizeof g->dir, "%s", dir);
    if (sweep_dir(dir, 0) != 0) {
        snprintf(err, errlen, "cannot remove what an earlier run left in %s: %s", dir,
                 strerror(errno));
        return -1;
    }
    /* Above every generation still present, so that a name is never reused. */
    long top = current_number(dir);
    DIR *d = opendir(dir);
    for (struct dirent *e; d && (e = readdir(d)) != NULL;)
        if (starts(e->d_name, gen_mark)) {
            long n = strtol(e->d_name + strlen(gen_mark), NULL, 10);
            top = n > top ? n : top;
        }
    if (d)
        closedir(d);
    g->number = top + 1;
    snprintf(g->stage, sizeof g->stage, "%s/%s%ld", dir, stage_mark, (long)getpid());
    if (mkdir(g->stage, 0777) != 0) {
        snprintf(err, errlen, "cannot create %s: %s", g->stage, strerror(errno));
        return -1;
    }
    return 0;
}

static int sync_dir(const char *path)
{
    int fd = open(path, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0)
        return -1;
    int st = fsync(fd);
    close(fd);
    return st;
}

/* DIR/name -> current/name, replacing a plain file of an earlier layout (atomically). */
static int link_name(const char *dir, const char *name, char *err, size_t errlen)
{
    if (is_our_link(dir, name))
        return 0;
    char p[1400], tmp[1400], target[1400];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    snprintf(tmp, sizeof tmp, "%s/%slink-%ld", dir, tmp_mark, (long)getpid());
    snprintf(target, sizeof target, "%s/%s", current, name);
    struct stat sb;
    if (lstat(p, &sb) == 0 && S_ISDIR(sb.st_mode)) {
        snprintf(err, errlen, "cannot publish %s: a directory of that name is in the way", p);
        return -1;
    }
    unlink(tmp);
    if (symlink(target, tmp) != 0 || rename(tmp, p) != 0) {
        snprintf(err, errlen, "cannot link %s: %s", p, strerror(errno));
        unlink(tmp);
        return -1;
    }
    return 0;
}

/* Links every file of the generation directory gen at its SPEC path in dir. */
static int link_all(const char *dir, const char *gen, char *err, size_t errlen)
{
    DIR *d = opendir(gen);
    if (!d) {
        snprintf(err, errlen, "cannot read %s: %s", gen, strerror(errno));
        return -1;
    }
    int st = 0;
    for (struct dirent *e; st == 0 && (e = readdir(d)) != NULL;)
        if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0)
            st = link_name(dir, e->d_name, err, errlen);
    closedir(d);
    return st;
}

int dsg_generation_publish(dsg_generation *g, char *err, size_t errlen)
{
    char gen[1400], name[64], link[1400], tmp[1400];
    snprintf(name, sizeof name, "%s%ld", gen_mark, g->number);
    snprintf(gen, sizeof gen, "%s/%s", g->dir, name);
    snprintf(link, sizeof link, "%s/%s", g->dir, current);
    snprintf(tmp, sizeof tmp, "%s/%scurrent-%ld", g->dir, tmp_mark, (long)getpid());
    if (sync_dir(g->stage) != 0 || rename(g->stage, gen) != 0) {
        snprintf(err, errlen, "cannot publish %s as %s: %s", g->stage, gen, strerror(errno));
        return -1;
    }
    snprintf(g->stage, sizeof g->stage, "%s", gen);
    int first = current_number(g->dir) == 0;
    /* Links of new names dangle until the swap; plain files of an earlier layout are
     * replaced after it (before it they would point into the old generation). */
    if (!first && link_all(g->dir, gen, err, errlen))
        return -1;
    unlink(tmp);
    if (symlink(name, tmp) != 0 || rename(tmp, link) != 0) {
        snprintf(err, errlen, "cannot point %s to %s: %s", link, name, strerror(errno));
        unlink(tmp);
        return -1;
    }
    if (first && link_all(g->dir, gen, err, errlen))
        return -1;
    sync_dir(g->dir);
    sweep_dir(g->dir, g->number);
    return 0;
}

void dsg_generation_abandon(dsg_generation *g)
{
    if (g->stage[0] && current_number(g->dir) != g->number)
        dsg_remove_tree(g->stage);
    g->stage[0] = '\0';
}
