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

/* The number n of a name <prefix><n> (decimal digits only, 1 <= n <= DSG_GENERATION_MAX);
 * 0 when the name is not of that form, -1 when its number is beyond the bound. */
static long name_number(const char *s, const char *prefix)
{
    if (!starts(s, prefix))
        return 0;
    s += strlen(prefix);
    size_t n = strspn(s, "0123456789");
    if (n == 0 || s[n] != '\0')
        return 0;
    if (n > 15)
        return -1;
    long v = strtol(s, NULL, 10);
    return v > DSG_GENERATION_MAX ? -1 : v;
}

/* A file inside each generation (and staging directory) of the tool: what it did not mark
 * it never removes. */
static const char owner_mark[] = ".gaitdesign-generation";

/* 1 when DIR/name is a real directory (not a link) holding the mark, or an empty one. */
static int is_our_tree(const char *dir, const char *name)
{
    char p[1400];
    struct stat sb;
    snprintf(p, sizeof p, "%s/%s", dir, name);
    if (lstat(p, &sb) != 0 || !S_ISDIR(sb.st_mode))
        return 0;
    snprintf(p, sizeof p, "%s/%s/%s", dir, name, owner_mark);
    if (lstat(p, &sb) == 0 && S_ISREG(sb.st_mode))
        return 1;
    snprintf(p, sizeof p, "%s/%s", dir, name);
    DIR *d = opendir(p);
    int n = 0;
    for (struct dirent *e; d && (e = readdir(d)) != NULL;)
        n += strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0;
    if (d)
        closedir(d);
    return d && n == 0;
}

/* 1 when DIR/name is one of the tool's temporaries: .gd-tmp-<pid>-..., a file or a link. */
static int is_our_tmp(const char *dir, const char *name)
{
    if (!starts(name, tmp_mark))
        return 0;
    const char *s = name + strlen(tmp_mark);
    size_t n = strspn(s, "0123456789");
    char p[1400];
    struct stat sb;
    snprintf(p, sizeof p, "%s/%s", dir, name);
    return n > 0 && s[n] == '-' && lstat(p, &sb) == 0 &&
           (S_ISREG(sb.st_mode) || S_ISLNK(sb.st_mode));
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
static int lock_dir(const char *dir, const char *name, int shared, int wait, FILE *say,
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
    int said = 0;
    for (;;) {
        if (flock(fd, (shared ? LOCK_SH : LOCK_EX) | LOCK_NB) == 0)
            break;
        if (errno != EWOULDBLOCK && errno != EINTR) {
            snprintf(err, errlen, "cannot lock %s: %s", path, strerror(errno));
            close(fd);
            return -1;
        }
        char who[1600];
        /* Held shared (it can be taken so): shards are running, no pid to name. */
        if (!shared && flock(fd, LOCK_SH | LOCK_NB) == 0) {
            snprintf(who, sizeof who, "in use by the shards running there (lock %s)", path);
            flock(fd, LOCK_UN);
        } else {
            snprintf(who, sizeof who, "in use by another run (pid %ld, lock %s)", lock_holder(fd),
                     path);
        }
        if (!wait || (stop && *stop)) {
            snprintf(err, errlen, "%s is %s; wait for it to end, or give --wait", dir, who);
            close(fd);
            return -2;
        }
        if (say && !said++) {
            fprintf(say, "waiting for %s: %s\n", dir, who);
            fflush(say);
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

int dsg_lock_dir(const char *dir, const char *name, int wait, FILE *say,
                 const volatile sig_atomic_t *stop, char *err, size_t errlen)
{
    return lock_dir(dir, name, 0, wait, say, stop, err, errlen);
}

int dsg_lock_dir_shared(const char *dir, const char *name, int wait, FILE *say,
                        const volatile sig_atomic_t *stop, char *err, size_t errlen)
{
    return lock_dir(dir, name, 1, wait, say, stop, err, errlen);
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

/* The number of DIR/current's generation, 0 when there is none, -1 when DIR/current is
 * not the tool's (not a link to gen-<n>, 1 <= n <= DSG_GENERATION_MAX). */
static long current_number(const char *dir)
{
    char link[1100], target[256];
    struct stat sb;
    snprintf(link, sizeof link, "%s/%s", dir, current);
    if (lstat(link, &sb) != 0)
        return 0;
    ssize_t n = readlink(link, target, sizeof target - 1);
    if (n <= 0)
        return -1;
    target[n] = '\0';
    long v = name_number(target, gen_mark);
    return v > 0 ? v : -1;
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

/* Removes the tool's staging directories and temporaries, every generation of its own but
 * the current one and keep (0: none), and its links that lead nowhere. Names it did not
 * write (a gen-7-notes, a .stage-notes, a gen-<n> without its mark) stay. */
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
        long n = name_number(s, gen_mark);
        if ((name_number(s, stage_mark) > 0 && is_our_tree(dir, s)) || is_our_tmp(dir, s) ||
            (n > 0 && n != cur && n != keep && is_our_tree(dir, s))) {
            if (dsg_remove_tree(p) != 0)
                st = -1;
        } else if (is_our_link(dir, s) && access(p, F_OK) != 0) {
            unlink(p);
        }
    }
    closedir(d);
    return st;
}

int dsg_remove_temporaries(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d)
        return errno == ENOENT ? 0 : -1;
    int st = 0;
    for (struct dirent *e; (e = readdir(d)) != NULL;) {
        char p[1400];
        snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
        if (is_our_tmp(dir, e->d_name) && unlink(p) != 0 && errno != ENOENT)
            st = -1;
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
    long top = current_number(dir);
    if (top < 0) {
        snprintf(err, errlen,
                 "%s/%s is not gaitdesign's (a link to gen-<n>, n at most %ld): move it, or "
                 "choose another --out",
                 dir, current, (long)DSG_GENERATION_MAX);
        return -2;
    }
    if (sweep_dir(dir, 0) != 0) {
        snprintf(err, errlen, "cannot remove what an earlier run left in %s: %s", dir,
                 strerror(errno));
        return -1;
    }
    /* Above every generation still present, so that a name is never reused. */
    DIR *d = opendir(dir);
    for (struct dirent *e; d && (e = readdir(d)) != NULL;) {
        long n = name_number(e->d_name, gen_mark);
        top = n > top ? n : top;
    }
    if (d)
        closedir(d);
    if (top >= DSG_GENERATION_MAX) {
        snprintf(err, errlen, "%s: generation %ld is the last one (at most %ld): move it", dir, top,
                 (long)DSG_GENERATION_MAX);
        return -2;
    }
    g->number = top + 1;
    snprintf(g->stage, sizeof g->stage, "%s/%s%ld", dir, stage_mark, (long)getpid());
    char mark[1200];
    snprintf(mark, sizeof mark, "%s/%s", g->stage, owner_mark);
    FILE *f = NULL;
    if (mkdir(g->stage, 0777) != 0 || (f = fopen(mark, "wx")) == NULL || fclose(f) != 0) {
        snprintf(err, errlen, "cannot create %s: %s", f ? g->stage : mark, strerror(errno));
        dsg_remove_tree(g->stage);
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

/* DIR/name -> current/name, where the name is free or already that link. */
static int link_name(const char *dir, const char *name, char *err, size_t errlen)
{
    if (is_our_link(dir, name))
        return 0;
    char p[1400], tmp[1400], target[1400];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    snprintf(tmp, sizeof tmp, "%s/%slink-%ld", dir, tmp_mark, (long)getpid());
    snprintf(target, sizeof target, "%s/%s", current, name);
    struct stat sb;
    if (lstat(p, &sb) == 0) {
        snprintf(err, errlen,
                 "cannot publish %s: a file of that name that is not gaitdesign's is in the way "
                 "(move it, or choose another --out)",
                 p);
        return -2;
    }
    unlink(tmp);
    if (symlink(target, tmp) != 0 || rename(tmp, p) != 0) {
        snprintf(err, errlen, "cannot link %s: %s", p, strerror(errno));
        unlink(tmp);
        return -1;
    }
    return 0;
}

/* 0 when DIR/name is free or the tool's link, else -2 with a message naming it. */
static int free_name(const char *dir, const char *name, char *err, size_t errlen)
{
    char p[1400];
    struct stat sb;
    snprintf(p, sizeof p, "%s/%s", dir, name);
    if (is_our_link(dir, name) || lstat(p, &sb) != 0)
        return 0;
    snprintf(err, errlen,
             "cannot publish %s: a file of that name that is not gaitdesign's is in the way "
             "(move it, or choose another --out)",
             p);
    return -2;
}

/* Links every file of the generation directory gen at its SPEC path in dir (check_only:
 * checks that every such name is free or the tool's, and links nothing). */
static int link_all(const char *dir, const char *gen, int check_only, char *err, size_t errlen)
{
    DIR *d = opendir(gen);
    if (!d) {
        snprintf(err, errlen, "cannot read %s: %s", gen, strerror(errno));
        return -1;
    }
    int st = 0;
    for (struct dirent *e; st == 0 && (e = readdir(d)) != NULL;)
        if (e->d_name[0] != '.')
            st = check_only ? free_name(dir, e->d_name, err, errlen)
                            : link_name(dir, e->d_name, err, errlen);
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
    /* Every name checked before anything is published: a foreign one is refused whole. */
    int st = link_all(g->dir, g->stage, 1, err, errlen);
    if (st)
        return st;
    struct stat sb;
    if (lstat(gen, &sb) == 0) {
        snprintf(err, errlen, "cannot publish %s: a file of that name is in the way", gen);
        return -2;
    }
    if (sync_dir(g->stage) != 0 || rename(g->stage, gen) != 0) {
        snprintf(err, errlen, "cannot publish %s as %s: %s", g->stage, gen, strerror(errno));
        return -1;
    }
    snprintf(g->stage, sizeof g->stage, "%s", gen);
    int first = current_number(g->dir) == 0;
    /* Links of new names dangle until the swap; plain files of an earlier layout are
     * replaced after it (before it they would point into the old generation). */
    if (!first && link_all(g->dir, gen, 0, err, errlen))
        return -1;
    unlink(tmp);
    if (symlink(name, tmp) != 0 || rename(tmp, link) != 0) {
        snprintf(err, errlen, "cannot point %s to %s: %s", link, name, strerror(errno));
        unlink(tmp);
        return -1;
    }
    if (first && link_all(g->dir, gen, 0, err, errlen))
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
