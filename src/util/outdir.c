/* outdir.c: atomic output folder (temp beside DIR, swapped into place), checked file writes. */
#define _GNU_SOURCE /* renameat2, statx, getdents64 for the signal-safe tree removal */
#include "stv/outdir.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <time.h>
#include <unistd.h>
#ifdef __linux__
#include <sys/syscall.h>
#endif

enum { TREE_DEPTH = 64 }; /* deeper than any report; bounds the stack in a handler */

/* ---- Recursive removal without allocation ------------------------------
 * Only openat/unlinkat/getdents64/close, so it may run in a signal handler.
 * Directories are opened with O_NOFOLLOW: a symlink in the tree is removed,
 * never followed. */

static int remove_entry(int parent, const char *name, int depth);

#ifdef __linux__
struct dent64 {
    uint64_t d_ino;
    int64_t d_off;
    unsigned short d_reclen;
    unsigned char d_type;
    char d_name[];
};

static void empty_dir(int fd, int depth)
{
    union {
        char b[2048];
        uint64_t align;
    } buf;
    /* Deleting while reading may skip entries, so rescan until a pass finds
     * nothing or removes nothing (a stubborn entry must not loop forever). */
    for (;;) {
        int seen = 0, removed = 0;
        if (lseek(fd, 0, SEEK_SET) < 0) return;
        long got;
        while ((got = syscall(SYS_getdents64, fd, buf.b, sizeof buf.b)) > 0) {
            for (long off = 0; off < got;) {
                const struct dent64 *d = (const struct dent64 *)(buf.b + off);
                off += d->d_reclen;
                if (strcmp(d->d_name, ".") == 0 || strcmp(d->d_name, "..") == 0) continue;
                seen++;
                removed += remove_entry(fd, d->d_name, depth) == 0;
            }
        }
        if (!seen || !removed) return;
    }
}
#else
static void empty_dir(int fd, int depth) /* portable, but not async-signal-safe */
{
    int dup_fd = dup(fd);
    DIR *d = dup_fd >= 0 ? fdopendir(dup_fd) : NULL;
    if (!d) {
        if (dup_fd >= 0) close(dup_fd);
        return;
    }
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0) continue;
        remove_entry(fd, e->d_name, depth);
    }
    closedir(d);
}
#endif

static int remove_entry(int parent, const char *name, int depth)
{
    if (unlinkat(parent, name, 0) == 0) return 0;
    if (errno != EISDIR && errno != EPERM) return -1; /* EPERM: POSIX's "is a dir" */
    if (depth <= 0) return -1;
    int fd = openat(parent, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    if (fd < 0) return -1;
    empty_dir(fd, depth - 1);
    close(fd);
    return unlinkat(parent, name, AT_REMOVEDIR);
}

static int remove_tree(const char *path)
{
    return remove_entry(AT_FDCWD, path, TREE_DEPTH);
}

/* ---- Messages and error codes ------------------------------------------ */

/* A long path shortened to its head and tail, so the reason after it still
 * fits the error record. buf holds at least 160 bytes. */
static const char *brief(const char *path, char *buf)
{
    size_t n = strlen(path);
    if (n < 150) return path;
    snprintf(buf, 160, "%.60s...%s", path, path + n - 80);
    return buf;
}

/* Errors the user's spelling of a path causes are bad input (exit 2); the
 * rest (permissions, a full or read-only disk, I/O) are I/O errors (exit 1). */
static int path_code(int e)
{
    return e == ENOTDIR || e == ENAMETOOLONG || e == ELOOP || e == EEXIST ? STV_ERR_INPUT
                                                                          : STV_ERR_IO;
}

/* ---- Files and folders ------------------------------------------------- */

int stv_write_file(const char *path, const void *data, size_t n, stv_error *err)
{
    char b[160];
    FILE *f = fopen(path, "wb");
    if (!f) return stv_error_set(err, STV_ERR_IO, "%s: %s", brief(path, b), strerror(errno));
    if (n && fwrite(data, 1, n, f) != n) {
        int e = errno;
        fclose(f);
        return stv_error_set(err, STV_ERR_IO, "%s: write failed: %s", brief(path, b), strerror(e));
    }
    /* stdio buffers: a full disk often shows up only when the buffer is flushed here */
    if (fclose(f) != 0)
        return stv_error_set(err, STV_ERR_IO, "%s: write failed: %s", brief(path, b),
                             strerror(errno));
    return 0;
}

/* Writes n bytes to the new file fd (shown names it in messages), checking
 * every write, fsyncs it when sync is set, and closes it. A report's files
 * are not synced one by one (~1.5 ms each on a VM's disk, 100 of them, in
 * the rendering threads): the commit syncs their file system once. */
static int write_fd(int fd, const void *data, size_t n, const char *shown, int sync, stv_error *err)
{
    char b[160];
    const char *p = data;
    int e = 0;
    for (size_t left = n; left && !e;) {
        ssize_t w = write(fd, p, left);
        if (w < 0 && errno == EINTR) continue;
        if (w <= 0)
            e = w < 0 ? errno : ENOSPC;
        else {
            p += w;
            left -= (size_t)w;
        }
    }
    /* On disk before the old report is deleted; EINVAL: a file that cannot
     * be synced (some FUSE) has nothing more to give. */
    if (!e && sync && fsync(fd) != 0 && errno != EINVAL && errno != EROFS) e = errno;
    if (close(fd) != 0 && !e) e = errno;
    if (e)
        return stv_error_set(err, STV_ERR_IO, "%s: write failed: %s", brief(shown, b), strerror(e));
    return 0;
}

int stv_write_fd(int fd, const void *data, size_t n, const char *shown, stv_error *err)
{
    return write_fd(fd, data, n, shown, 0, err);
}

/* Creates name in folder dirfd: never follows or reuses what is there
 * (O_EXCL|O_NOFOLLOW), checked writes, fsync when sync is set. */
static int write_at(int dirfd, const char *name, const void *data, size_t n, const char *shown,
                    int sync, stv_error *err)
{
    char b[160];
    int fd = openat(dirfd, name, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd < 0) return stv_error_set(err, STV_ERR_IO, "%s: %s", brief(shown, b), strerror(errno));
    return write_fd(fd, data, n, shown, sync, err);
}

static void sync_dir_at(int dirfd, const char *name)
{
    int fd = openat(dirfd, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    if (fd < 0) return;
    fsync(fd);
    close(fd);
}

static int make_one_dir(const char *path, stv_error *err)
{
    char b[160];
    struct stat st;
    if (mkdir(path, 0777) == 0) return 0;
    int e = errno;
    if (e == EEXIST && stat(path, &st) == 0) {
        if (S_ISDIR(st.st_mode)) return 0;
        return stv_error_set(err, STV_ERR_INPUT, "%s: exists and is not a folder", brief(path, b));
    }
    return stv_error_set(err, path_code(e), "%s: cannot create folder: %s", brief(path, b),
                         strerror(e));
}

int stv_mkdir_p(const char *path, stv_error *err)
{
    char p[STV_PATH_MAX], b[160];
    size_t n = strlen(path);
    if (n == 0) return stv_error_set(err, STV_ERR_INPUT, "empty folder name");
    if (n >= sizeof p)
        return stv_error_set(err, STV_ERR_INPUT, "%s: path too long", brief(path, b));
    memcpy(p, path, n + 1);
    for (size_t i = 1; i < n; i++) {
        if (p[i] != '/' || p[i - 1] == '/') continue;
        p[i] = '\0';
        int rc = make_one_dir(p, err);
        p[i] = '/';
        if (rc) return rc;
    }
    return make_one_dir(p, err);
}

/* ---- What stv writes, and nothing else --------------------------------- */

static const char marker_note[] =
    STV_OUTDIR_MARKER_TEXT " each `stv report -o` run replaces it whole.\n";

static int ends_with(const char *s, const char *suffix)
{
    size_t n = strlen(s), k = strlen(suffix);
    return n > k && strcmp(s + n - k, suffix) == 0;
}

/* The names stv writes: at the top of a report folder (sub NULL), or in its
 * figures/ and data/ folders. `.results.json.tmp-*` is `stv results`' own
 * temporary file, left only by a kill. */
static int stv_file(const char *sub, const char *name)
{
    if (!sub)
        return !strcmp(name, STV_OUTDIR_MARKER) || !strcmp(name, "report.html") ||
               !strcmp(name, "results.json") || !strcmp(name, "drift.json") ||
               !strcmp(name, "compare.html") || !strcmp(name, "compare.json") ||
               !strncmp(name, ".results.json.tmp-", 18);
    if (strcmp(sub, "figures") != 0) return ends_with(name, ".csv");
    return ends_with(name, ".png") || ends_with(name, ".svg") || ends_with(name, ".pdf");
}

/* 1: the marker in folder fd is a regular file with stv's text (its pid
 * line, if any, in *pid); 0: no marker; -1: something else by that name. */
static int read_marker(int fd, long *pid)
{
    *pid = 0;
    /* O_NONBLOCK: a FIFO planted as the marker must not hang the open */
    int m = openat(fd, STV_OUTDIR_MARKER, O_RDONLY | O_NOFOLLOW | O_CLOEXEC | O_NONBLOCK);
    if (m < 0) return errno == ENOENT ? 0 : -1;
    struct stat st;
    char buf[256];
    ssize_t got = -1;
    if (fstat(m, &st) == 0 && S_ISREG(st.st_mode)) got = read(m, buf, sizeof buf - 1);
    close(m);
    if (got < 0) return -1;
    buf[got] = '\0';
    if (strncmp(buf, STV_OUTDIR_MARKER_TEXT, sizeof STV_OUTDIR_MARKER_TEXT - 1) != 0) return -1;
    const char *p = strstr(buf, "\npid ");
    if (p) *pid = strtol(p + 5, NULL, 10);
    return 1;
}

/* A folder on another file system than its parent (or a bind mount). */
static int mount_root(int parent_fd, const char *name, const struct stat *st, dev_t parent_dev)
{
    if (st->st_dev != parent_dev) return 1;
#ifdef STATX_ATTR_MOUNT_ROOT
    struct statx sx;
    if (statx(parent_fd, name, AT_SYMLINK_NOFOLLOW, 0, &sx) == 0 &&
        (sx.stx_attributes_mask & STATX_ATTR_MOUNT_ROOT))
        return (sx.stx_attributes & STATX_ATTR_MOUNT_ROOT) != 0;
#endif
    return 0;
}

/* A stream over folder fd's entries from the first, on a copy of fd (a dup
 * shares the offset, hence the rewind); NULL with errno set on failure. */
static DIR *read_dir(int fd)
{
    int dfd = dup(fd);
    DIR *d = dfd >= 0 ? fdopendir(dfd) : NULL;
    if (!d) {
        int e = errno;
        if (dfd >= 0) close(dfd);
        errno = e;
        return NULL;
    }
    rewinddir(d);
    return d;
}

/* Checks the entries of folder fd (sub: NULL at the top, else "figures" or
 * "data"); here names it in messages, top the folder being replaced. */
static int check_entries(int fd, const char *sub, const char *here, const char *top, dev_t dev,
                         int marker, stv_error *err)
{
    char b[160], b2[160];
    DIR *d = read_dir(fd);
    if (!d)
        return stv_error_set(err, STV_ERR_IO, "%s: cannot read: %s", brief(here, b),
                             strerror(errno));
    int rc = 0;
    struct dirent *e;
    while (!rc && (e = readdir(d)) != NULL) {
        const char *n = e->d_name;
        if (!strcmp(n, ".") || !strcmp(n, "..")) continue;
        if (marker == 0) {
            rc = stv_error_set(err, STV_ERR_INPUT,
                               "%s: exists, is not empty and was not written by stv (no %s in "
                               "it); not replacing it",
                               brief(top, b), STV_OUTDIR_MARKER);
            break;
        }
        if (marker < 0) {
            rc = stv_error_set(err, STV_ERR_INPUT,
                               "%s/%s: not stv's marker (a regular file starting \"%s\"); not "
                               "replacing %s",
                               brief(top, b), STV_OUTDIR_MARKER, STV_OUTDIR_MARKER_TEXT,
                               brief(top, b2));
            break;
        }
        struct stat st;
        if (fstatat(fd, n, &st, AT_SYMLINK_NOFOLLOW) != 0) {
            if (errno == ENOENT) continue; /* gone meanwhile */
            rc = stv_error_set(err, STV_ERR_IO, "%s/%s: %s", brief(here, b), n, strerror(errno));
            break;
        }
        if (!sub && S_ISDIR(st.st_mode) && (!strcmp(n, "figures") || !strcmp(n, "data"))) {
            char sub_here[STV_PATH_MAX];
            snprintf(sub_here, sizeof sub_here, "%s/%s", brief(here, b), n);
            if (mount_root(fd, n, &st, dev)) {
                rc = stv_error_set(err, STV_ERR_INPUT, "%s: is a mount point; not replacing %s",
                                   sub_here, brief(top, b2));
                break;
            }
            int sfd = openat(fd, n, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
            if (sfd < 0) {
                rc = stv_error_set(err, STV_ERR_IO, "%s: %s", sub_here, strerror(errno));
                break;
            }
            rc = check_entries(sfd, n, sub_here, top, dev, 1, err);
            close(sfd);
            continue;
        }
        if (!S_ISREG(st.st_mode) || !stv_file(sub, n))
            rc = stv_error_set(err, STV_ERR_INPUT,
                               "%s/%s: not a file stv writes; not replacing %s (move it, or "
                               "choose another -o)",
                               brief(here, b), n, brief(top, b2));
    }
    closedir(d);
    return rc;
}

/* Checks parent_fd/name (shown as top): see stv_outdir_check. */
static int check_tree(int parent_fd, const char *name, const char *top, stv_error *err)
{
    char b[160];
    struct stat pst, st;
    if (fstat(parent_fd, &pst) != 0 || fstatat(parent_fd, name, &st, AT_SYMLINK_NOFOLLOW) != 0)
        return stv_error_set(err, STV_ERR_IO, "%s: %s", brief(top, b), strerror(errno));
    if (!S_ISDIR(st.st_mode))
        return stv_error_set(err, STV_ERR_INPUT, "%s: exists and is not a folder; not replacing it",
                             brief(top, b));
    if (mount_root(parent_fd, name, &st, pst.st_dev))
        return stv_error_set(err, STV_ERR_INPUT, "%s: is a mount point; not replacing it",
                             brief(top, b));
    int fd = openat(parent_fd, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    if (fd < 0) return stv_error_set(err, STV_ERR_IO, "%s: %s", brief(top, b), strerror(errno));
    long pid;
    int rc = check_entries(fd, NULL, top, top, st.st_dev, read_marker(fd, &pid), err);
    close(fd);
    return rc;
}

int stv_outdir_check(const char *path, stv_error *err)
{
    int rc = check_tree(AT_FDCWD, path, path, err);
    return rc;
}

/* Files to unlink, from one or more folders. */
typedef struct doomed {
    struct {
        int dirfd;
        char *name;
    } * e;
    size_t n, cap;
    atomic_size_t next;    /* the next to take (unlink_all's threads share it) */
    atomic_size_t removed; /* how many were */
} doomed;

/* Adds the regular files stv writes in folder fd (the marker excepted). */
static void add_stv_files(doomed *d, int fd, const char *sub)
{
    DIR *dir = read_dir(fd);
    if (!dir) return;
    struct dirent *e;
    while ((e = readdir(dir)) != NULL) {
        struct stat st;
        if ((!sub && !strcmp(e->d_name, STV_OUTDIR_MARKER)) || !stv_file(sub, e->d_name) ||
            fstatat(fd, e->d_name, &st, AT_SYMLINK_NOFOLLOW) != 0 || !S_ISREG(st.st_mode))
            continue;
        if (d->n == d->cap) {
            size_t cap = d->cap ? 2 * d->cap : 128;
            __typeof__(d->e) ne = realloc(d->e, cap * sizeof *ne);
            if (!ne) break; /* the serial passes after take the rest */
            d->e = ne;
            d->cap = cap;
        }
        char *name = strdup(e->d_name);
        if (!name) break;
        d->e[d->n].dirfd = fd;
        d->e[d->n++].name = name;
    }
    closedir(dir);
}

static void *unlink_some(void *arg)
{
    doomed *d = arg;
    for (size_t i; (i = atomic_fetch_add(&d->next, 1)) < d->n;)
        if (unlinkat(d->e[i].dirfd, d->e[i].name, 0) == 0) atomic_fetch_add(&d->removed, 1);
    return NULL;
}

/* Unlinks them, several at a time: on a file system mounted with discard an
 * unlink waits for the device to discard the file's blocks (~150 us each
 * here), and the waits overlap (a report's 101 files: 15 -> 11 ms with 8
 * threads). The threads get no signal: those go to the caller. Returns how
 * many were unlinked, and empties d. */
static size_t unlink_all(doomed *d)
{
    enum { MAX_THREADS = 8, FILES_A_THREAD = 12 };
    pthread_t th[MAX_THREADS];
    int started = 0;
    sigset_t all, saved;
    sigfillset(&all);
    pthread_sigmask(SIG_BLOCK, &all, &saved);
    while (started < MAX_THREADS && (size_t)(started + 1) * FILES_A_THREAD <= d->n &&
           pthread_create(&th[started], NULL, unlink_some, d) == 0)
        started++;
    pthread_sigmask(SIG_SETMASK, &saved, NULL);
    unlink_some(d); /* the caller takes its share, and all of it without threads */
    while (started) pthread_join(th[--started], NULL);
    for (size_t i = 0; i < d->n; i++) free(d->e[i].name);
    free(d->e);
    const size_t removed = atomic_load(&d->removed);
    *d = (doomed){0};
    return removed;
}

/* Unlinks the regular files stv writes in folder fd, the marker excepted;
 * rescans, since deleting while reading may skip entries. */
static void unlink_stv_files(int fd, const char *sub)
{
    for (int pass = 0; pass < 4; pass++) {
        doomed d = {0};
        add_stv_files(&d, fd, sub);
        if (!unlink_all(&d)) return;
    }
}

/* 1 if folder fd holds nothing but the marker: a copy that could not be
 * emptied keeps it, so the next run still knows it as stv's and retries. */
static int only_marker_left(int fd)
{
    int others = 0;
    DIR *d = read_dir(fd);
    if (!d) return 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL)
        others += strcmp(e->d_name, ".") && strcmp(e->d_name, "..") &&
                  strcmp(e->d_name, STV_OUTDIR_MARKER);
    closedir(d);
    return others == 0;
}

/* Deletes a checked report folder file by file: only what stv writes, the
 * marker last (a half-deleted folder stays reclaimable), never crossing into
 * another file system. Anything that appeared since stays, with its folder. */
static int remove_stv_tree(int parent_fd, const char *name)
{
    int fd = openat(parent_fd, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    if (fd < 0) return -1;
    struct stat top, st;
    static const char *const subs[] = {"figures", "data"};
    int sfd[2] = {-1, -1};
    for (size_t i = 0; i < 2 && fstat(fd, &top) == 0; i++) {
        sfd[i] = openat(fd, subs[i], O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
        if (sfd[i] >= 0 && (fstat(sfd[i], &st) != 0 || mount_root(fd, subs[i], &st, top.st_dev))) {
            close(sfd[i]);
            sfd[i] = -1;
        }
    }
    /* every file at once, then each folder rescanned for what that missed */
    doomed d = {0};
    for (size_t i = 0; i < 2; i++)
        if (sfd[i] >= 0) add_stv_files(&d, sfd[i], subs[i]);
    add_stv_files(&d, fd, NULL);
    unlink_all(&d);
    for (size_t i = 0; i < 2; i++) {
        if (sfd[i] < 0) continue;
        unlink_stv_files(sfd[i], subs[i]);
        unlinkat(fd, subs[i], AT_REMOVEDIR);
        close(sfd[i]);
    }
    unlink_stv_files(fd, NULL);
    if (only_marker_left(fd)) unlinkat(fd, STV_OUTDIR_MARKER, 0);
    close(fd);
    return unlinkat(parent_fd, name, AT_REMOVEDIR);
}

/* ---- The output folder ------------------------------------------------- */

int stv_interrupted(void);

/* Splits dir into parent and base name (copies; parent "." if none). */
static void split_dir(const char *dir, char *parent, char *base)
{
    const char *slash = strrchr(dir, '/');
    if (!slash) {
        strcpy(parent, ".");
        strcpy(base, dir);
    } else {
        size_t pn = slash == dir ? 1 : (size_t)(slash - dir); /* "/x": parent "/" */
        memcpy(parent, dir, pn);
        parent[pn] = '\0';
        strcpy(base, slash + 1);
    }
}

/* Fills o->dir from the user's spelling: trailing slashes dropped, a symlink
 * to a folder replaced by its target (renaming would replace the link). */
static int resolve_dir(stv_outdir *o, const char *dir, stv_error *err)
{
    char b[160];
    size_t n = strlen(dir);
    while (n > 1 && dir[n - 1] == '/') n--;
    if (n == 0) return stv_error_set(err, STV_ERR_INPUT, "output folder name is empty");
    if (n >= sizeof o->dir)
        return stv_error_set(err, STV_ERR_INPUT, "%s: path too long", brief(dir, b));
    memcpy(o->dir, dir, n);
    o->dir[n] = '\0';

    struct stat st;
    if (lstat(o->dir, &st) != 0) {
        /* missing, or a parent is not a folder: stv_mkdir_p names the culprit */
        if (errno == ENOENT || errno == ENOTDIR) return 0;
        return stv_error_set(err, path_code(errno), "%s: %s", brief(o->dir, b), strerror(errno));
    }
    if (S_ISLNK(st.st_mode)) {
        char *real = realpath(o->dir, NULL);
        if (!real)
            return stv_error_set(err, STV_ERR_INPUT, "%s: symbolic link to nowhere (%s)",
                                 brief(o->dir, b), strerror(errno));
        size_t rn = strlen(real);
        if (rn < sizeof o->dir) memcpy(o->dir, real, rn + 1);
        free(real);
        if (rn >= sizeof o->dir)
            return stv_error_set(err, STV_ERR_INPUT, "%s: path too long", brief(dir, b));
        if (stat(o->dir, &st) != 0)
            return stv_error_set(err, STV_ERR_IO, "%s: %s", brief(o->dir, b), strerror(errno));
    }
    if (!S_ISDIR(st.st_mode))
        return stv_error_set(err, STV_ERR_INPUT, "%s: exists and is not a folder; not replacing it",
                             brief(o->dir, b));
    return 0;
}

/* One run per DIR: an exclusive flock on PARENT/.NAME.lock, polled so a
 * signal ends the wait. The file is removed by its holder as it finishes,
 * so a lock taken on a file no longer at that name is dropped and retaken. */
static int take_lock(stv_outdir *o, stv_error *err)
{
    char b[160];
    for (;;) {
        int fd = openat(o->parent_fd, o->lock_name,
                        O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC | O_NONBLOCK, 0666);
        struct stat a, now;
        if (fd < 0 || fstat(fd, &a) != 0 || !S_ISREG(a.st_mode)) {
            int e = fd < 0 ? errno : EEXIST;
            if (fd >= 0) close(fd);
            return stv_error_set(err, path_code(e), "%s: cannot take the lock %s beside it: %s",
                                 brief(o->dir, b), o->lock_name, strerror(e));
        }
        while (flock(fd, LOCK_EX | LOCK_NB) != 0) {
            if (errno != EWOULDBLOCK && errno != EINTR) {
                int e = errno;
                close(fd);
                return stv_error_set(err, STV_ERR_IO, "%s: cannot lock %s: %s", brief(o->dir, b),
                                     o->lock_name, strerror(e));
            }
            if (stv_interrupted()) {
                close(fd);
                return stv_error_set(err, STV_ERR_IO,
                                     "interrupted by signal %d while waiting for another stv "
                                     "run on %s",
                                     stv_interrupted(), brief(o->dir, b));
            }
            nanosleep(&(struct timespec){.tv_nsec = 20000000}, NULL);
        }
        if (fstatat(o->parent_fd, o->lock_name, &now, AT_SYMLINK_NOFOLLOW) == 0 &&
            now.st_ino == a.st_ino && now.st_dev == a.st_dev) {
            o->lock_fd = fd;
            o->locked = 1;
            return 0;
        }
        close(fd);
    }
}

static void release_lock(stv_outdir *o)
{
    if (!o->locked) return;
    unlinkat(o->parent_fd, o->lock_name, 0); /* while still holding it: see take_lock */
    close(o->lock_fd);
    o->locked = 0;
}

/* Leftovers beside DIR of runs that died (we hold the lock, so no live run
 * of this version owns them): a temporary folder whose marker names a dead
 * pid, or none (an old report swapped out by a run killed before it deleted
 * it), and `.NAME.old-*` copies of the rename-aside commit of stv before
 * 0.2 -- which, when DIR is missing, is the previous report: put back. Only
 * folders that pass check_tree are touched. */
static void reclaim(stv_outdir *o)
{
    char pre_tmp[300], pre_old[300], found[16][256];
    int nfound = 0;
    snprintf(pre_tmp, sizeof pre_tmp, ".%s.tmp-", o->base);
    snprintf(pre_old, sizeof pre_old, ".%s.old-", o->base);
    DIR *d = read_dir(o->parent_fd);
    if (!d) return;
    struct dirent *e;
    while (nfound < 16 && (e = readdir(d)) != NULL) {
        size_t n = strlen(e->d_name), k = strlen(pre_tmp); /* both prefixes are as long */
        if (n == k + 6 && (!strncmp(e->d_name, pre_tmp, k) || !strncmp(e->d_name, pre_old, k)))
            memcpy(found[nfound++], e->d_name, n + 1);
    }
    closedir(d);
    for (int i = 0; i < nfound; i++) {
        int fd = openat(o->parent_fd, found[i], O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
        if (fd < 0) continue;
        long pid;
        int mk = read_marker(fd, &pid);
        close(fd);
        if (mk == 0) unlinkat(o->parent_fd, found[i], AT_REMOVEDIR); /* killed before the marker */
        if (mk != 1) continue;
        if (pid > 0 && (kill((pid_t)pid, 0) == 0 || errno == EPERM)) continue; /* alive */
        if (check_tree(o->parent_fd, found[i], found[i], NULL) != 0) continue;
        struct stat st;
        if (!strncmp(found[i], pre_old, strlen(pre_old)) &&
            fstatat(o->parent_fd, o->base, &st, AT_SYMLINK_NOFOLLOW) != 0 && errno == ENOENT &&
            renameat(o->parent_fd, found[i], o->parent_fd, o->base) == 0)
            continue;
        remove_stv_tree(o->parent_fd, found[i]);
    }
}

/* Resolves dir, creates its parent, opens it and takes the lock. */
static int open_beside(stv_outdir *o, const char *dir, stv_error *err)
{
    char b[160];
    memset(o, 0, sizeof *o);
    o->tmp_fd = -1;
    if (!dir) return stv_error_set(err, STV_ERR_INPUT, "no output folder given");
    int rc = resolve_dir(o, dir, err);
    if (rc) return rc;
    char parent[STV_PATH_MAX], base[STV_PATH_MAX];
    split_dir(o->dir, parent, base);
    if (strcmp(base, ".") == 0 || strcmp(base, "..") == 0 || base[0] == '\0')
        return stv_error_set(err, STV_ERR_INPUT,
                             "%s: name the output folder itself, not '.' or '..'", brief(dir, b));
    /* .NAME.tmp-XXXXXX must fit in one path component (255 bytes) */
    if (strlen(base) > 255 - 12)
        return stv_error_set(err, STV_ERR_INPUT,
                             "%s: the folder name is %zu bytes; stv builds it beside as "
                             ".NAME.tmp-XXXXXX (12 more), so at most 243",
                             brief(dir, b), strlen(base));
    memcpy(o->base, base, strlen(base) + 1);
    snprintf(o->lock_name, sizeof o->lock_name, ".%s.lock", base);
    if ((rc = stv_mkdir_p(parent, err)) != 0) {
        stv_error_wrap(err, "output folder %s", brief(o->dir, b));
        return rc;
    }
    o->parent_fd = open(parent, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (o->parent_fd < 0)
        return stv_error_set(err, path_code(errno), "%s: %s", brief(parent, b), strerror(errno));
    o->open_fds = 1;
    if ((rc = take_lock(o, err)) != 0) {
        stv_outdir_abort(o);
        return rc;
    }
    reclaim(o);
    struct stat st;
    if (fstatat(o->parent_fd, o->base, &st, 0) == 0 &&
        (rc = check_tree(o->parent_fd, o->base, o->dir, err)) != 0) {
        stv_outdir_abort(o);
        return rc;
    }
    return 0;
}

/* The marker: stv's text, and while the folder is a temporary one the pid
 * of the run filling it (so a later run can tell a dead run's leftovers). */
static int write_marker(int dirfd, long pid, const char *shown, stv_error *err)
{
    char text[sizeof marker_note + 32];
    int n = snprintf(text, sizeof text, "%s", marker_note);
    if (pid) n += snprintf(text + n, sizeof text - (size_t)n, "pid %ld\n", pid);
    unlinkat(dirfd, STV_OUTDIR_MARKER, 0);
    /* the committed marker is the last write before the swap: synced */
    return write_at(dirfd, STV_OUTDIR_MARKER, text, (size_t)n, shown, pid == 0, err);
}

/* Creates the temporary folder (mkdtemp: 0700) with the marker and subs. */
static int make_tmp(stv_outdir *o, int with_subdirs, stv_error *err)
{
    char b[160], parent[STV_PATH_MAX], base[STV_PATH_MAX];
    split_dir(o->dir, parent, base);
    const char *sep = parent[strlen(parent) - 1] == '/' ? "" : "/"; /* parent "/" */
    int n = snprintf(o->tmp, sizeof o->tmp, "%s%s.%s.tmp-XXXXXX", parent, sep, base);
    if (n < 0 || n >= (int)sizeof o->tmp) {
        o->tmp[0] = '\0';
        return stv_error_set(err, STV_ERR_INPUT, "%s: path too long", brief(o->dir, b));
    }
    if (!mkdtemp(o->tmp)) {
        int e = errno;
        o->tmp[0] = '\0';
        return stv_error_set(err, STV_ERR_IO, "cannot create a temporary folder in %s: %s",
                             brief(parent, b), strerror(e));
    }
    STV_ASSERT(strlen(base) + 12 < sizeof o->tmp_base && n >= (int)strlen(base) + 12);
    memcpy(o->tmp_base, o->tmp + n - (int)strlen(base) - 12, strlen(base) + 13);
    o->tmp_fd = openat(o->parent_fd, o->tmp_base, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    if (o->tmp_fd < 0)
        return stv_error_set(err, STV_ERR_IO, "%s: %s", brief(o->tmp, b), strerror(errno));
    char shown[STV_PATH_MAX];
    snprintf(shown, sizeof shown, "%s/%s", brief(o->tmp, b), STV_OUTDIR_MARKER);
    int rc = write_marker(o->tmp_fd, (long)getpid(), shown, err);
    static const char *const subdirs[] = {"figures", "data"};
    for (size_t i = 0; !rc && with_subdirs && i < 2; i++)
        if (mkdirat(o->tmp_fd, subdirs[i], 0777) != 0)
            rc = stv_error_set(err, STV_ERR_IO, "%s/%s: cannot create folder: %s", brief(o->tmp, b),
                               subdirs[i], strerror(errno));
    return rc;
}

int stv_outdir_begin(stv_outdir *o, const char *dir, stv_error *err)
{
    int rc = open_beside(o, dir, err);
    if (!rc && (rc = make_tmp(o, 1, err)) != 0) stv_outdir_abort(o);
    return rc;
}

const char *stv_outdir_tmp(const stv_outdir *o)
{
    return o->tmp;
}

int stv_outdir_path(const stv_outdir *o, const char *rel, char *path, size_t cap, stv_error *err)
{
    char b[160];
    if (!o->tmp[0]) return stv_error_set(err, STV_ERR_INPUT, "output folder not begun");
    int n = snprintf(path, cap, "%s/%s", o->tmp, rel);
    if (n < 0 || (size_t)n >= cap)
        return stv_error_set(err, STV_ERR_INPUT, "%s/%.64s: path too long", brief(o->tmp, b), rel);
    return 0;
}

int stv_outdir_write(const stv_outdir *o, const char *rel, const void *data, size_t n,
                     stv_error *err)
{
    char shown[STV_PATH_MAX], b[160];
    int rc = stv_outdir_path(o, rel, shown, sizeof shown, err);
    if (rc) return rc;
    const char *slash = strchr(rel, '/');
    if (!slash) return write_at(o->tmp_fd, rel, data, n, shown, 0, err);
    char sub[64];
    if (strchr(slash + 1, '/') || (size_t)(slash - rel) >= sizeof sub)
        return stv_error_set(err, STV_ERR_INPUT, "%s: one folder level at most", rel);
    memcpy(sub, rel, (size_t)(slash - rel));
    sub[slash - rel] = '\0';
    int dfd = openat(o->tmp_fd, sub, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    if (dfd < 0) return stv_error_set(err, STV_ERR_IO, "%s: %s", brief(shown, b), strerror(errno));
    rc = write_at(dfd, slash + 1, data, n, shown, 0, err);
    close(dfd);
    return rc;
}

/* renameat2 with flags; the wrapper exists since glibc 2.28. */
static int rename2(int fd, const char *from, const char *to, unsigned flags)
{
    return renameat2(fd, from, fd, to, flags);
}

/* The swap, with every signal that would remove the temporary folder held
 * off by the caller. On success o->tmp names nothing of ours any more. */
static int commit_swap(stv_outdir *o, stv_error *err)
{
    char b[160], b2[160];
    int rc = write_marker(o->tmp_fd, 0, o->tmp, err); /* the committed marker has no pid */
    if (rc) return rc;
    sync_dir_at(o->tmp_fd, "figures");
    sync_dir_at(o->tmp_fd, "data");
    fsync(o->tmp_fd);
    mode_t mask = umask(0);
    umask(mask);
    fchmod(o->tmp_fd, 0777 & ~mask); /* readable as the folder it replaces, only now */

    int swapped = 0;
    if (rename2(o->parent_fd, o->tmp_base, o->base, RENAME_NOREPLACE) != 0) {
        int e = errno;
        if (e == EEXIST || e == ENOTEMPTY) {
            if (rename2(o->parent_fd, o->tmp_base, o->base, RENAME_EXCHANGE) == 0)
                swapped = 1;
            else
                e = errno;
        }
        if (!swapped) {
            fchmod(o->tmp_fd, 0700);
            return stv_error_set(err, STV_ERR_IO, "cannot move %s to %s: %s%s", brief(o->tmp, b),
                                 brief(o->dir, b2), strerror(e),
                                 e == EINVAL ? " (the file system cannot swap folders)" : "");
        }
    }
    if (swapped) {
        /* What was swapped out is what gets deleted: check that, not what was
         * at DIR when the run began (a folder may have appeared since). */
        if ((rc = check_tree(o->parent_fd, o->tmp_base, o->dir, err)) != 0) {
            if (rename2(o->parent_fd, o->tmp_base, o->base, RENAME_EXCHANGE) != 0) {
                o->tmp[0] = '\0'; /* it holds the user's folder now: abort must not touch it */
                return stv_error_set(err, STV_ERR_IO,
                                     "%s changed while stv ran and could not be put back (%s); "
                                     "it is now in %s",
                                     brief(o->dir, b), strerror(errno), o->tmp_base);
            }
            fchmod(o->tmp_fd, 0700);
            return rc;
        }
    }
    fsync(o->parent_fd); /* the new name is durable before the old report goes */
    /* A copy that cannot be deleted (files of another user, an immutable
     * file) is not an error, but said: the caller shows stv_outdir_left_behind. */
    if (swapped && remove_stv_tree(o->parent_fd, o->tmp_base) != 0)
        snprintf(o->left_behind, sizeof o->left_behind, "%s", o->tmp);
    o->tmp[0] = '\0';
    return 0;
}

void stv_outdir_sync_early(const stv_outdir *o)
{
    if (o->tmp[0] && o->tmp_fd >= 0) (void)syncfs(o->tmp_fd);
}

int stv_outdir_commit(stv_outdir *o, stv_error *err)
{
    if (!o->tmp[0]) return stv_error_set(err, STV_ERR_INPUT, "output folder not begun");
    /* Every file and folder written so far on disk, in one call, before the
     * old report can go; signals still end the run here (a disk that never
     * answers). EINVAL, EROFS: nothing to sync. */
    char b[160];
    if (syncfs(o->tmp_fd) != 0 && errno != EINVAL && errno != EROFS)
        return stv_error_set(err, STV_ERR_IO, "%s: cannot write it to disk: %s", brief(o->tmp, b),
                             strerror(errno));
    /* No signal during the swap: a handler removing "the temporary folder"
     * then would remove whichever folder is at that name. Delivered after. */
    sigset_t saved;
    stv_outdir_block_signals(&saved);
    int rc = commit_swap(o, err);
    if (!rc) stv_outdir_abort(o); /* nothing left to remove: releases the lock and the fds */
    pthread_sigmask(SIG_SETMASK, &saved, NULL);
    return rc;
}

void stv_outdir_abort(stv_outdir *o)
{
    if (!o) return;
    /* Every descriptor first: the removal needs one per level, and a run
     * that failed for want of descriptors (ulimit -n) must still clean up.
     * The lock may go before: no other run touches a live run's folder. */
    if (o->open_fds) {
        release_lock(o);
        if (o->tmp_fd >= 0) close(o->tmp_fd);
        close(o->parent_fd);
        o->tmp_fd = -1;
        o->open_fds = 0;
    }
    if (o->tmp[0]) {
        remove_tree(o->tmp);
        o->tmp[0] = '\0';
    }
}

const char *stv_outdir_left_behind(const stv_outdir *o)
{
    return o->left_behind;
}

void stv_outdir_remove_tmp_now(const stv_outdir *o)
{
    if (o && o->tmp[0]) remove_tree(o->tmp);
}

/* ---- One file: `stv results -o DIR` ------------------------------------ */

/* A fresh file `.NAME.tmp-XXXXXX` in folder fd, random suffix, O_EXCL: a
 * name planted in advance is never opened. */
static int open_temp_file(int fd, const char *name, char *tmp_name, size_t cap)
{
    static const char chars[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789";
    for (int attempt = 0; attempt < 100; attempt++) {
        unsigned char r[6];
        if (getrandom(r, sizeof r, GRND_NONBLOCK) != (ssize_t)sizeof r) {
            struct timespec ts;
            clock_gettime(CLOCK_REALTIME, &ts);
            unsigned long v = (unsigned long)ts.tv_nsec ^ (unsigned long)getpid() << 16 ^
                              (unsigned long)attempt * 2654435761u;
            for (int i = 0; i < 6; i++) r[i] = (unsigned char)(v >> (i * 5));
        }
        int n = snprintf(tmp_name, cap, ".%s.tmp-", name);
        for (int i = 0; i < 6; i++) tmp_name[n + i] = chars[r[i] % (sizeof chars - 1)];
        tmp_name[n + 6] = '\0';
        int f = openat(fd, tmp_name, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
        if (f >= 0 || errno != EEXIST) return f;
    }
    return -1;
}

/* Replaces name in the existing, checked folder fd. */
static int put_in_place(int fd, const char *name, const void *data, size_t n, const char *shown,
                        stv_error *err)
{
    char tmp_name[300], b[160];
    int f = open_temp_file(fd, name, tmp_name, sizeof tmp_name);
    if (f < 0)
        return stv_error_set(err, STV_ERR_IO, "%s: cannot create a temporary file: %s",
                             brief(shown, b), strerror(errno));
    int rc = write_fd(f, data, n, shown, 1, err);
    if (!rc && renameat(fd, tmp_name, fd, name) != 0)
        rc = stv_error_set(err, STV_ERR_IO, "%s: cannot rename into place: %s", brief(shown, b),
                           strerror(errno));
    if (rc)
        unlinkat(fd, tmp_name, 0); /* a failed write leaves no half file behind */
    else
        fsync(fd);
    return rc;
}

int stv_outdir_put_file(const char *dir, const char *name, const void *data, size_t n,
                        stv_error *err)
{
    char b[160], shown[STV_PATH_MAX];
    stv_outdir o;
    int rc = open_beside(&o, dir, err);
    if (rc) return rc;
    snprintf(shown, sizeof shown, "%s/%s", brief(o.dir, b), name);
    struct stat st;
    if (fstatat(o.parent_fd, o.base, &st, 0) != 0) { /* a new folder: built whole, swapped in */
        if (!(rc = make_tmp(&o, 0, err)) &&
            !(rc = write_at(o.tmp_fd, name, data, n, shown, 0, err)))
            rc = stv_outdir_commit(&o, err);
        stv_outdir_abort(&o);
        return rc;
    }
    int fd = openat(o.parent_fd, o.base, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    if (fd < 0) {
        rc = stv_error_set(err, STV_ERR_IO, "%s: %s", brief(o.dir, b), strerror(errno));
    } else {
        long pid;
        if (read_marker(fd, &pid) == 0) rc = write_marker(fd, 0, o.dir, err); /* empty: ours now */
        if (!rc) rc = put_in_place(fd, name, data, n, shown, err);
        close(fd);
    }
    stv_outdir_abort(&o);
    return rc;
}

/* ---- Signals: the only globals, because a handler can reach nothing else */

static const stv_outdir *volatile watched_;
static volatile sig_atomic_t interrupted_;
static const int watched_signals_[] = {SIGINT, SIGTERM, SIGHUP, SIGALRM};
static struct sigaction saved_[4];
static int watching_;

static void on_signal(int sig)
{
    /* A second signal, or the grace alarm after the first: the pipeline did
     * not stop in time (a stuck worker), so clean up and leave now. */
    if (interrupted_ || sig == SIGALRM) {
        const stv_outdir *o = watched_;
        stv_outdir_remove_tmp_now(o);
        if (o && o->locked) unlinkat(o->parent_fd, o->lock_name, 0);
        _exit(128 + (sig == SIGALRM && interrupted_ ? interrupted_ : sig));
    }
    interrupted_ = sig;
    alarm(STV_OUTDIR_GRACE_S);
}

int stv_outdir_watch_signals(const stv_outdir *o, stv_error *err)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART; /* writes in progress finish; the pipeline polls the flag */
    watched_ = o;
    interrupted_ = 0;
    for (int i = 0; i < 4; i++)
        if (sigaction(watched_signals_[i], &sa, watching_ ? NULL : &saved_[i]) != 0)
            return stv_error_set(err, STV_ERR_IO, "cannot install signal handlers: %s",
                                 strerror(errno));
    watching_ = 1;
    return 0;
}

void stv_outdir_block_signals(sigset_t *saved)
{
    sigset_t block;
    sigemptyset(&block);
    sigaddset(&block, SIGINT);
    sigaddset(&block, SIGTERM);
    sigaddset(&block, SIGHUP);
    sigaddset(&block, SIGALRM);
    pthread_sigmask(SIG_BLOCK, &block, saved);
}

void stv_outdir_unwatch_signals(void)
{
    if (!watching_) return;
    alarm(0);
    for (int i = 0; i < 4; i++) sigaction(watched_signals_[i], &saved_[i], NULL);
    watched_ = NULL;
    watching_ = 0;
}

int stv_interrupted(void)
{
    return interrupted_;
}
