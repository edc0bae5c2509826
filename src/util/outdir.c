/* outdir.c: atomic output folder (temp beside DIR, renamed into place), checked file writes. */
#define _GNU_SOURCE /* syscall(SYS_getdents64) for the signal-safe tree removal */
#include "stv/outdir.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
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

/* ---- Files and folders ------------------------------------------------- */

int stv_write_file(const char *path, const void *data, size_t n, stv_error *err)
{
    FILE *f = fopen(path, "wb");
    if (!f) return stv_error_set(err, STV_ERR_IO, "%s: %s", path, strerror(errno));
    if (n && fwrite(data, 1, n, f) != n) {
        int e = errno;
        fclose(f);
        return stv_error_set(err, STV_ERR_IO, "%s: write failed: %s", path, strerror(e));
    }
    /* stdio buffers: a full disk often shows up only when the buffer is flushed here */
    if (fclose(f) != 0)
        return stv_error_set(err, STV_ERR_IO, "%s: write failed: %s", path, strerror(errno));
    return 0;
}

static int make_one_dir(const char *path, stv_error *err)
{
    struct stat st;
    if (mkdir(path, 0777) == 0) return 0;
    int e = errno;
    if (e == EEXIST && stat(path, &st) == 0) {
        if (S_ISDIR(st.st_mode)) return 0;
        return stv_error_set(err, STV_ERR_IO, "%s: exists and is not a folder", path);
    }
    return stv_error_set(err, STV_ERR_IO, "%s: cannot create folder: %s", path, strerror(e));
}

int stv_mkdir_p(const char *path, stv_error *err)
{
    char p[STV_PATH_MAX];
    size_t n = strlen(path);
    if (n == 0) return stv_error_set(err, STV_ERR_INPUT, "empty folder name");
    if (n >= sizeof p) return stv_error_set(err, STV_ERR_INPUT, "%.64s...: path too long", path);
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

/* ---- The output folder ------------------------------------------------- */

/* Splits o->dir into parent and base name (copies; parent "." if none). */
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

/* Creates a fresh empty folder PARENT/.BASE.TAG-XXXXXX and puts its name in out. */
static int make_sibling(const char *dir, const char *tag, char *out, stv_error *err)
{
    char parent[STV_PATH_MAX], base[STV_PATH_MAX];
    split_dir(dir, parent, base);
    const char *sep = parent[strlen(parent) - 1] == '/' ? "" : "/"; /* parent "/" */
    int n = snprintf(out, STV_PATH_MAX, "%s%s.%s.%s-XXXXXX", parent, sep, base, tag);
    if (n < 0 || n >= STV_PATH_MAX)
        return stv_error_set(err, STV_ERR_INPUT, "%.64s...: path too long", dir);
    if (!mkdtemp(out)) {
        int e = errno;
        out[0] = '\0';
        return stv_error_set(err, STV_ERR_IO, "cannot create a temporary folder in %s: %s", parent,
                             strerror(e));
    }
    /* mkdtemp makes it 0700; the report replaces a folder others may read. */
    mode_t mask = umask(0);
    umask(mask);
    chmod(out, 0777 & ~mask);
    return 0;
}

/* 1 if the folder holds nothing, or the marker of a folder stv wrote. */
static int replaceable(const char *dir)
{
    char marker[STV_PATH_MAX];
    if (snprintf(marker, sizeof marker, "%s/%s", dir, STV_OUTDIR_MARKER) >= (int)sizeof marker)
        return 0;
    if (access(marker, F_OK) == 0) return 1;
    DIR *d = opendir(dir);
    if (!d) return 0;
    struct dirent *e;
    int empty = 1;
    while (empty && (e = readdir(d)))
        if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) empty = 0;
    closedir(d);
    return empty;
}

/* Fills o->dir from the user's spelling: trailing slashes dropped, a symlink
 * to a folder replaced by its target (renaming would replace the link). */
static int resolve_dir(stv_outdir *o, const char *dir, stv_error *err)
{
    size_t n = strlen(dir);
    while (n > 1 && dir[n - 1] == '/') n--;
    if (n == 0) return stv_error_set(err, STV_ERR_INPUT, "output folder name is empty");
    if (n >= sizeof o->dir)
        return stv_error_set(err, STV_ERR_INPUT, "%.64s...: path too long", dir);
    memcpy(o->dir, dir, n);
    o->dir[n] = '\0';

    struct stat st;
    if (lstat(o->dir, &st) != 0) {
        /* missing, or a parent is not a folder: stv_mkdir_p names the culprit */
        if (errno == ENOENT || errno == ENOTDIR) return 0;
        return stv_error_set(err, STV_ERR_IO, "%s: %s", o->dir, strerror(errno));
    }
    if (S_ISLNK(st.st_mode)) {
        char *real = realpath(o->dir, NULL);
        if (!real)
            return stv_error_set(err, STV_ERR_INPUT, "%s: symbolic link to nowhere (%s)", o->dir,
                                 strerror(errno));
        size_t rn = strlen(real);
        if (rn < sizeof o->dir) memcpy(o->dir, real, rn + 1);
        free(real);
        if (rn >= sizeof o->dir)
            return stv_error_set(err, STV_ERR_INPUT, "%.64s...: path too long", dir);
        if (stat(o->dir, &st) != 0)
            return stv_error_set(err, STV_ERR_IO, "%s: %s", o->dir, strerror(errno));
    }
    if (!S_ISDIR(st.st_mode))
        return stv_error_set(err, STV_ERR_INPUT, "%s: exists and is not a folder; not replacing it",
                             o->dir);
    return 0;
}

int stv_outdir_begin(stv_outdir *o, const char *dir, stv_error *err)
{
    memset(o, 0, sizeof *o);
    if (!dir) return stv_error_set(err, STV_ERR_INPUT, "no output folder given");
    int rc = resolve_dir(o, dir, err);
    if (rc) return rc;

    char parent[STV_PATH_MAX], base[STV_PATH_MAX];
    split_dir(o->dir, parent, base);
    if (strcmp(base, ".") == 0 || strcmp(base, "..") == 0 || base[0] == '\0')
        return stv_error_set(err, STV_ERR_INPUT,
                             "%s: name the output folder itself, not '.' or '..'", dir);
    /* The folder is replaced whole: only ever one stv wrote (or an empty one),
     * so `-o ~` or `-o docs` cannot wipe a folder of the user's. */
    struct stat st;
    if (stat(o->dir, &st) == 0 && !replaceable(o->dir))
        return stv_error_set(err, STV_ERR_INPUT,
                             "%s: exists, is not empty and was not written by stv (no %s in "
                             "it); not replacing it",
                             o->dir, STV_OUTDIR_MARKER);
    if ((rc = stv_mkdir_p(parent, err)) != 0) {
        stv_error_wrap(err, "output folder %s", o->dir);
        return rc;
    }
    if ((rc = make_sibling(o->dir, "tmp", o->tmp, err)) != 0) return rc;

    static const char *const subdirs[] = {"figures", "data"};
    for (size_t i = 0; i < sizeof subdirs / sizeof *subdirs; i++) {
        char p[STV_PATH_MAX];
        if ((rc = stv_outdir_path(o, subdirs[i], p, sizeof p, err)) != 0 ||
            (rc = make_one_dir(p, err)) != 0) {
            stv_outdir_abort(o);
            return rc;
        }
    }
    static const char note[] =
        "This folder was written by stv; each `stv report -o` run replaces it whole.\n";
    char p[STV_PATH_MAX];
    if ((rc = stv_outdir_path(o, STV_OUTDIR_MARKER, p, sizeof p, err)) != 0 ||
        (rc = stv_write_file(p, note, sizeof note - 1, err)) != 0) {
        stv_outdir_abort(o);
        return rc;
    }
    return 0;
}

const char *stv_outdir_tmp(const stv_outdir *o)
{
    return o->tmp;
}

int stv_outdir_path(const stv_outdir *o, const char *rel, char *path, size_t cap, stv_error *err)
{
    if (!o->tmp[0]) return stv_error_set(err, STV_ERR_INPUT, "output folder not begun");
    int n = snprintf(path, cap, "%s/%s", o->tmp, rel);
    if (n < 0 || (size_t)n >= cap)
        return stv_error_set(err, STV_ERR_INPUT, "%s/%.64s...: path too long", o->tmp, rel);
    return 0;
}

static int commit_renames(stv_outdir *o, stv_error *err);

int stv_outdir_commit(stv_outdir *o, stv_error *err)
{
    if (!o->tmp[0]) return stv_error_set(err, STV_ERR_INPUT, "output folder not begun");
    /* No signal between the two renames: a handler removing the temporary
     * folder then would leave only the .old copy. Delivered after. */
    sigset_t block, saved;
    sigemptyset(&block);
    sigaddset(&block, SIGINT);
    sigaddset(&block, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &block, &saved);
    int rc = commit_renames(o, err);
    pthread_sigmask(SIG_SETMASK, &saved, NULL);
    return rc;
}

static int commit_renames(stv_outdir *o, stv_error *err)
{
    char old[STV_PATH_MAX] = "";
    struct stat st;
    if (lstat(o->dir, &st) == 0) {
        if (!S_ISDIR(st.st_mode))
            return stv_error_set(err, STV_ERR_INPUT,
                                 "%s: exists and is not a folder; not replacing it", o->dir);
        int rc = make_sibling(o->dir, "old", old, err);
        if (rc) return rc;
        /* rename onto the fresh empty folder: POSIX allows replacing an empty dir */
        if (rename(o->dir, old) != 0) {
            int e = errno;
            rmdir(old);
            return stv_error_set(err, STV_ERR_IO, "cannot move %s aside: %s", o->dir, strerror(e));
        }
    }
    if (rename(o->tmp, o->dir) != 0) {
        int e = errno;
        if (old[0] && rename(old, o->dir) != 0)
            return stv_error_set(err, STV_ERR_IO,
                                 "cannot move %s to %s (%s), and the previous report "
                                 "is left in %s",
                                 o->tmp, o->dir, strerror(e), old);
        return stv_error_set(err, STV_ERR_IO, "cannot move %s to %s: %s", o->tmp, o->dir,
                             strerror(e));
    }
    o->tmp[0] = '\0';
    if (old[0]) remove_tree(old); /* best effort: the new report is already in place */
    return 0;
}

void stv_outdir_abort(stv_outdir *o)
{
    if (!o || !o->tmp[0]) return;
    remove_tree(o->tmp);
    o->tmp[0] = '\0';
}

void stv_outdir_remove_tmp_now(const stv_outdir *o)
{
    if (o && o->tmp[0]) remove_tree(o->tmp);
}

/* ---- Signals: the only globals, because a handler can reach nothing else */

static const stv_outdir *volatile watched_;
static volatile sig_atomic_t interrupted_;
static struct sigaction saved_int_, saved_term_;
static int watching_;

static void on_signal(int sig)
{
    if (interrupted_) { /* second signal: the pipeline did not stop in time */
        stv_outdir_remove_tmp_now(watched_);
        _exit(128 + sig);
    }
    interrupted_ = sig;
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
    if (sigaction(SIGINT, &sa, watching_ ? NULL : &saved_int_) != 0 ||
        sigaction(SIGTERM, &sa, watching_ ? NULL : &saved_term_) != 0)
        return stv_error_set(err, STV_ERR_IO, "cannot install signal handlers: %s",
                             strerror(errno));
    watching_ = 1;
    return 0;
}

void stv_outdir_unwatch_signals(void)
{
    if (!watching_) return;
    sigaction(SIGINT, &saved_int_, NULL);
    sigaction(SIGTERM, &saved_term_, NULL);
    watched_ = NULL;
    watching_ = 0;
}

int stv_interrupted(void)
{
    return interrupted_;
}
