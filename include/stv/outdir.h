/* outdir.h: build the report in a temporary folder and swap it into place when complete. */
#ifndef STV_OUTDIR_H
#define STV_OUTDIR_H

#include <signal.h>
#include <stddef.h>

#include "stv/error.h"

#define STV_PATH_MAX 4096

/* Every folder stv_outdir writes holds this regular file, whose first line
 * is STV_OUTDIR_MARKER_TEXT. An existing folder is replaced only when it is
 * empty, or holds a valid marker and nothing but files stv writes (see
 * stv_outdir_check); anything else is refused, naming the first stranger. */
#define STV_OUTDIR_MARKER      ".stv-report"
#define STV_OUTDIR_MARKER_TEXT "This folder was written by stv;"

/* Usage:
 *
 *     stv_outdir od;
 *     if (stv_outdir_begin(&od, "out", &err)) fail;
 *     ... stv_outdir_write(&od, "figures/fig01-x.png", data, n, &err) ...
 *     rc = stv_outdir_commit(&od, &err);
 *     stv_outdir_abort(&od);          // always, in cleanup: no-op after commit
 *
 * Begin takes an exclusive flock on `.NAME.lock` beside DIR (one run per DIR
 * at a time; the lock file is removed at the end), puts back a report a run
 * killed in the middle of an old-style commit left only as `.NAME.old-*`,
 * reclaims the temporary folders of dead runs (the marker names the pid)
 * and creates `.NAME.tmp-XXXXXX` beside DIR, mode 0700 until commit.
 *
 * Commit fsyncs the files (at write), the folders, swaps the temporary
 * folder with DIR by renameat2(RENAME_EXCHANGE) so DIR always exists, checks
 * what it swapped out (a folder that appeared or changed meanwhile and is
 * not stv's is swapped back: refused), fsyncs the parent and only then
 * deletes the old report, file by file, only the files stv writes.
 *
 * Paths are held in fixed arrays inside the struct (no heap), so a signal
 * handler may read stv_outdir_tmp() and call stv_outdir_remove_tmp_now(). */
typedef struct stv_outdir {
    char dir[STV_PATH_MAX];         /* the final folder; symlinks to it resolved */
    char tmp[STV_PATH_MAX];         /* folder being filled; "" when none */
    char base[256];                 /* DIR's last component */
    char tmp_base[256];             /* tmp's last component */
    char lock_name[264];            /* .NAME.lock beside DIR */
    char left_behind[STV_PATH_MAX]; /* the previous report, if commit could not delete it */
    int parent_fd, tmp_fd;          /* valid while open_fds */
    int lock_fd;                    /* valid while locked */
    int open_fds, locked;
} stv_outdir;

/* Creates the temporary folder with figures/ and data/ inside, and DIR's
 * parent folders if missing. Refuses (STV_ERR_INPUT, nothing touched) when
 * DIR is not a folder, is a mount point or holds anything stv did not
 * write; reports an unwritable parent (STV_ERR_IO). */
int stv_outdir_begin(stv_outdir *o, const char *dir, stv_error *err);

/* The temporary folder to write into; "" before begin and after commit/abort. */
const char *stv_outdir_tmp(const stv_outdir *o);

/* Joins the temporary folder and rel ("figures/fig01.png") into path. */
int stv_outdir_path(const stv_outdir *o, const char *rel, char *path, size_t cap, stv_error *err);

/* Creates rel ("report.html", "figures/fig01-x.png") inside the temporary
 * folder with openat(O_EXCL|O_NOFOLLOW|O_CLOEXEC) relative to its fd (so
 * nothing planted there is followed or overwritten), writes n bytes, checks
 * every write and closes; the commit puts it on disk. Safe from several
 * threads at once. */
int stv_outdir_write(const stv_outdir *o, const char *rel, const void *data, size_t n,
                     stv_error *err);

/* Puts what has been written into the temporary folder so far on disk now,
 * ahead of the commit, whose own sync then has less left to wait for. Only
 * a head start: an error here is the commit's to report. */
void stv_outdir_sync_early(const stv_outdir *o);

/* Puts the temporary folder in place of DIR (see above). On failure DIR is
 * as it was and the temporary folder is kept for stv_outdir_abort. Failing
 * to delete the old copy afterwards is not an error: the report is in place
 * and the next run reclaims the copy. */
int stv_outdir_commit(stv_outdir *o, stv_error *err);

/* After a commit: where the previous report was left when it could not be
 * deleted (files of another user, an immutable file), else "". */
const char *stv_outdir_left_behind(const stv_outdir *o);

/* Removes the temporary folder and everything in it, releases the lock;
 * DIR is not touched. Safe on a zeroed struct, twice, and after commit. */
void stv_outdir_abort(stv_outdir *o);

/* Best-effort removal of the temporary folder from a signal handler: uses
 * only open/openat/getdents64/unlinkat/close (async-signal-safe on Linux;
 * elsewhere it falls back to readdir, which is not), no allocation, and
 * does not touch *o, so stv_outdir_abort still works afterwards. */
void stv_outdir_remove_tmp_now(const stv_outdir *o);

/* 0 when the folder `path` may be replaced: it is empty, or holds a regular
 * marker file with stv's text and nothing but what stv writes (report.html,
 * results.json, drift.json, compare.html, compare.json, figures/ *.png *.svg
 * *.pdf, data/ *.csv, stv's own temporary files), on
 * the file system of its parent. Otherwise STV_ERR_INPUT naming the file. */
int stv_outdir_check(const char *path, stv_error *err);

/* Writes DIR/name (e.g. "results.json") atomically under the same rules as
 * a report: DIR, when it exists, must pass stv_outdir_check; the bytes go to
 * a fresh randomly named temporary file (O_EXCL|O_NOFOLLOW) inside DIR, are
 * fsynced and renamed over name; a new or empty DIR gets the marker. */
int stv_outdir_put_file(const char *dir, const char *name, const void *data, size_t n,
                        stv_error *err);

/* Optional signal plumbing for the CLI. Installs SIGINT, SIGTERM and SIGHUP
 * handlers: the first signal sets a flag the pipeline polls with
 * stv_interrupted() (then it stops, calls stv_outdir_abort and exits) and
 * arms a STV_OUTDIR_GRACE_S alarm; a second signal, or the alarm, means the
 * pipeline is stuck, so the handler removes o's temporary folder with
 * stv_outdir_remove_tmp_now and _exits with 128+sig. The commit blocks all
 * four signals, so neither can strike between the swap and the cleanup.
 * o may be NULL (flag only) and must outlive the handlers. This is the only
 * global state in the module: a signal handler can reach nothing else. */
#define STV_OUTDIR_GRACE_S 3
int stv_outdir_watch_signals(const stv_outdir *o, stv_error *err);
int stv_interrupted(void); /* the signal number received, 0 if none */
/* Puts back the handlers stv_outdir_watch_signals replaced, disarms the
 * alarm and forgets o: call before o goes out of scope. Harmless when not
 * watching. */
void stv_outdir_unwatch_signals(void);
/* Blocks the four signals the handlers above watch (SIGINT, SIGTERM, SIGHUP,
 * SIGALRM) in the calling thread, saving the old mask in *saved for
 * pthread_sigmask(SIG_SETMASK, saved, NULL). One list, so the commit and the
 * render threads (which must leave the signals to the main thread) agree. */
void stv_outdir_block_signals(sigset_t *saved);

/* Writes n bytes to path (created or truncated), checking every write and
 * the close, so a full disk is reported: "PATH: No space left on device". */
int stv_write_file(const char *path, const void *data, size_t n, stv_error *err);

/* Writes n bytes to the open fd (shown names it in messages), checking every
 * write and the close; the fd is closed either way. */
int stv_write_fd(int fd, const void *data, size_t n, const char *shown, stv_error *err);

/* mkdir -p: creates path and missing parents (mode 0777 & ~umask); an
 * existing folder is fine, an existing non-folder on the way is bad input
 * (STV_ERR_INPUT), a folder that cannot be made an I/O error. */
int stv_mkdir_p(const char *path, stv_error *err);

#endif
