/* outdir.h: build the report in a temporary folder and swap it into place when complete. */
#ifndef STV_OUTDIR_H
#define STV_OUTDIR_H

#include <stddef.h>

#include "stv/error.h"

#define STV_PATH_MAX 4096

/* Every folder stv_outdir writes holds this file; an existing non-empty folder
 * without it is never replaced (so `-o ~` or `-o docs` is refused). */
#define STV_OUTDIR_MARKER ".stv-report"

/* Usage:
 *
 *     stv_outdir od;
 *     if (stv_outdir_begin(&od, "out", &err)) fail;
 *     ... write into stv_outdir_tmp(&od): report.html, figures/, data/ ...
 *     rc = stv_outdir_commit(&od, &err);
 *     stv_outdir_abort(&od);          // always, in cleanup: no-op after commit
 *
 * The temporary folder is `.NAME.tmp-XXXXXX` beside DIR (same parent, so
 * the final rename stays on one file system). Commit moves an existing DIR
 * to `.NAME.old-XXXXXX`, renames the temporary folder to DIR and removes the
 * old copy; if the second rename fails, the old DIR is put back. A failed or
 * interrupted run therefore leaves the previous report untouched.
 *
 * Paths are held in fixed arrays inside the struct (no heap), so a signal
 * handler may read stv_outdir_tmp() and call stv_outdir_remove_tmp_now(). */
typedef struct stv_outdir {
    char dir[STV_PATH_MAX]; /* the final folder; symlinks to it resolved */
    char tmp[STV_PATH_MAX]; /* folder being filled; "" when none */
} stv_outdir;

/* Creates the temporary folder with figures/ and data/ inside, and DIR's
 * parent folders if missing. Refuses (STV_ERR_INPUT, nothing touched) when
 * DIR exists and is not a folder; reports an unwritable parent (STV_ERR_IO). */
int stv_outdir_begin(stv_outdir *o, const char *dir, stv_error *err);

/* The temporary folder to write into; "" before begin and after commit/abort. */
const char *stv_outdir_tmp(const stv_outdir *o);

/* Joins the temporary folder and rel ("figures/fig01.png") into path. */
int stv_outdir_path(const stv_outdir *o, const char *rel, char *path, size_t cap, stv_error *err);

/* Puts the temporary folder in place of DIR (see above). On failure DIR is
 * as it was and the temporary folder is kept for stv_outdir_abort. Failing
 * to delete the old copy afterwards is not an error: the report is in place. */
int stv_outdir_commit(stv_outdir *o, stv_error *err);

/* Removes the temporary folder and everything in it; DIR is not touched.
 * Safe on a zeroed struct, twice, and after commit (then a no-op). */
void stv_outdir_abort(stv_outdir *o);

/* Best-effort removal of the temporary folder from a signal handler: uses
 * only open/openat/getdents64/unlinkat/close (async-signal-safe on Linux;
 * elsewhere it falls back to readdir, which is not), no allocation, and
 * does not touch *o, so stv_outdir_abort still works afterwards. */
void stv_outdir_remove_tmp_now(const stv_outdir *o);

/* Optional signal plumbing for the CLI. Installs SIGINT and SIGTERM
 * handlers: the first signal sets a flag the pipeline polls with
 * stv_interrupted() (then it stops, calls stv_outdir_abort and exits); a
 * second signal means the pipeline is stuck, so the handler removes o's
 * temporary folder with stv_outdir_remove_tmp_now and _exits with 128+sig.
 * o may be NULL (flag only) and must outlive the handlers. This is the only
 * global state in the module: a signal handler can reach nothing else. */
int stv_outdir_watch_signals(const stv_outdir *o, stv_error *err);
int stv_interrupted(void);
/* Puts back the handlers stv_outdir_watch_signals replaced and forgets o:
 * call before o goes out of scope. Harmless when not watching. */
void stv_outdir_unwatch_signals(void); /* the signal number received, 0 if none */

/* Writes n bytes to path (created or truncated), checking every write and
 * the close, so a full disk is reported: "PATH: No space left on device". */
int stv_write_file(const char *path, const void *data, size_t n, stv_error *err);

/* mkdir -p: creates path and missing parents (mode 0777 & ~umask); an
 * existing folder is fine, an existing non-folder on the way is an error. */
int stv_mkdir_p(const char *path, stv_error *err);

#endif
