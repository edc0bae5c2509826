/* render_figures.c: a pool of rendering threads, one GL context each, that takes figures one at
 * a time from a list, builds each through the caller's builder and writes its PNG and CSV. */
#include "report/render_figures.h"

#include <pthread.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "stv/config.h"
#include "stv/heap.h"
#include "stv/progress.h"
#include "stv/render.h"

struct stv__render_pool {
    stv__render_request *rq;
    const stv_outdir *od;
    atomic_int next; /* next figure to take */
    atomic_int done;
    atomic_int failed;    /* stop taking work once one fails */
    int ahead;            /* jobs 0..ahead-1 were built before the gate opened */
    pthread_mutex_t lock; /* progress lines, the summed timings, the start gate */
    pthread_cond_t gate;  /* workers wait here with their GL context until the folder is begun */
    pthread_cond_t moved; /* a figure done or a worker gone (sync_while_drawing) */
    int exited;           /* workers that have left their loop */
    int ready, go;        /* contexts opened (or failed); 1 go, -1 give up */
    int open_rc;          /* the first worker's failure to open its renderer */
    stv_error open_err;
    pthread_t th[256];
    int started;
};
typedef struct stv__render_pool render_pool;

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}

static int formats(const stv__render_request *rq)
{
    return rq->formats ? rq->formats : STV_FORMAT_PNG;
}

/* Writes one vector version of the figure (SVG or PDF) when asked for. */
static int write_vector(render_pool *p, stv_renderer *r, const stv_figure *fig, int format,
                        stv__figure_job *j, stv_buf *b)
{
    stv__render_request *rq = p->rq;
    if (!(formats(rq) & format)) return 0;
    double t0 = now_ms();
    stv_buf_reset(b);
    int svg = format == STV_FORMAT_SVG;
    int rc = svg ? stv_render_svg_buf(r, fig, b, &j->err) : stv_render_pdf_buf(r, fig, b, &j->err);
    if (!rc) rc = stv_outdir_write(p->od, svg ? j->svg : j->pdf, b->data, b->len, &j->err);
    double ms = now_ms() - t0;
    pthread_mutex_lock(&p->lock);
    *(svg ? &rq->svg_ms : &rq->pdf_ms) += ms;
    pthread_mutex_unlock(&p->lock);
    return rc;
}

/* The figure's files; csv and scratch are the worker's buffers. */
static int render_one(render_pool *p, stv_renderer *r, int i, stv_buf *csv, stv_buf *scratch)
{
    const stv__render_request *rq = p->rq;
    STV_ASSERT(i >= 0 && i < rq->njobs);
    stv__figure_job *j = &rq->jobs[i];
    stv_figure *fig = NULL;
    int rc;
    if (i < p->ahead) { /* built while the GL library loaded (build_ahead) */
        fig = j->built;
        j->built = NULL;
        csv = &j->built_csv;
        rc = j->rc;
    } else {
        stv_buf_reset(csv);
        rc = rq->build(rq->ctx, j->figure, &rq->style, &fig, csv, &j->err);
    }
    if (!rc) rc = stv_figure_status(fig, &j->err);
    if (!rc && (formats(rq) & STV_FORMAT_PNG)) {
        rc = stv_render_png_buf(r, fig, &j->png, &j->err);
        if (!rc) rc = stv_outdir_write(p->od, j->src, j->png.data, j->png.len, &j->err);
    }
    /* kept for a page that inlines its figures when the SVG is the image */
    int keep_svg = rq->keep_png && !(formats(rq) & STV_FORMAT_PNG);
    if (!rc) rc = write_vector(p, r, fig, STV_FORMAT_SVG, j, keep_svg ? &j->vec : scratch);
    if (!rc) rc = write_vector(p, r, fig, STV_FORMAT_PDF, j, scratch);
    if (!rc) rc = stv_outdir_write(p->od, j->csv, csv->data ? csv->data : "", csv->len, &j->err);
    if (!rc && stv_buf_failed(csv)) rc = stv_error_set(&j->err, STV_ERR_NOMEM, "out of memory");
    stv_figure_free(fig);
    if (csv == &j->built_csv) stv_buf_free(csv);
    if (rc) stv_error_wrap(&j->err, "%s", j->base);
    if (!rq->keep_png) stv_buf_free(&j->png);
    return rc;
}

/* What a rendering thread allocates, most of it at its first figure: the
 * driver's framebuffer and glyph textures, the readback, the indexed image
 * and its runs, the JIT's working memory. Its arena grows to about 14 MB and
 * 16 bytes a pixel (malloc_stats: 15 MB at 200 x 200, 40 MB at 1600 x 1000).
 * That much goes on huge pages when the figures are large enough for their
 * buffers' faults to matter (26 MB of them at 1600 x 1000): a huge page is
 * backed whole, so on small figures it would only add memory (measured: 3.6
 * MB a thread more at 200 x 200, -j16). */
#define HUGE_PAGES_FROM_PIXELS 500000.0
static size_t renderer_heap_bytes(const stv__render_request *rq)
{
    const double px = (double)rq->style.width * rq->style.height;
    return px < HUGE_PAGES_FROM_PIXELS ? 0 : (size_t)(14.0 * 1048576 + 16.0 * px);
}

static void *render_worker(void *arg)
{
    render_pool *p = arg;
    stv_heap_prefer_huge_pages(renderer_heap_bytes(p->rq));
    stv__render_request *rq = p->rq;
    stv_renderer *r = NULL;
    stv_error err = {0};
    stv_buf csv = {0}, scratch = {0};
    /* One GL context per thread, created once and reused for every figure it
     * takes -- and before the output folder is begun, with one figure drawn
     * at the report's size when PNGs are asked for, so a GL failure (no room
     * under a memory limit) leaves no temporary folder. */
    int png = (formats(rq) & STV_FORMAT_PNG) != 0;
    stv_render_options ro = {
        .dpi = rq->dpi, .width = png ? rq->style.width : 0, .height = png ? rq->style.height : 0};
    int opened = stv_renderer_open(&r, &ro, &err) == 0;
    pthread_mutex_lock(&p->lock);
    if (!opened && !p->open_rc) {
        p->open_rc = err.code ? err.code : STV_ERR_GL;
        p->open_err = err;
    }
    p->ready++;
    pthread_cond_broadcast(&p->gate);
    while (!p->go) pthread_cond_wait(&p->gate, &p->lock);
    int go = p->go > 0;
    pthread_mutex_unlock(&p->lock);
    for (; opened && go;) {
        if (atomic_load(&p->failed) || stv_interrupted()) break;
        int i = atomic_fetch_add(&p->next, 1);
        if (i >= rq->njobs) break;
        if ((rq->jobs[i].rc = render_one(p, r, i, &csv, &scratch))) {
            atomic_store(&p->failed, 1);
            break;
        }
        stv_render_stats st = stv_renderer_stats(r);
        pthread_mutex_lock(&p->lock);
        rq->render_ms += st.layout_ms + st.draw_ms + st.readback_ms;
        rq->encode_ms += st.encode_ms;
        int done = atomic_fetch_add(&p->done, 1) + 1;
        stv_progress("figures %d/%d: %s", done, rq->njobs, rq->jobs[i].base);
        pthread_cond_signal(&p->moved);
        pthread_mutex_unlock(&p->lock);
    }
    pthread_mutex_lock(&p->lock);
    p->exited++;
    pthread_cond_signal(&p->moved);
    pthread_mutex_unlock(&p->lock);
    stv_buf_free(&csv);
    stv_buf_free(&scratch);
    stv_renderer_close(r);
    return NULL;
}

/* Memory of one rendering thread: its GL context, stack and scratch, and
 * per pixel of its figure (peak RSS with llvmpipe: 576 MB more at 8000 x
 * 8000 than at 200 x 200, 9 bytes a pixel; each thread more at 200 x 200
 * about 13 MB). */
#define STV_RENDER_BYTES_PER_THREAD (16.0 * 1048576)
#define STV_RENDER_BYTES_PER_PIXEL  10.0

static int cores(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n > 0 ? (int)n : 1;
}

/* Starts the workers; each opens its GL context and waits at the gate. They
 * run with the stop signals blocked, so a signal reaches the main thread
 * (the commit blocks them there) and never a worker or a GL driver thread. */
static int start_workers(render_pool *p, int max_jobs, stv_error *err)
{
    const stv__render_request *rq = p->rq;
    int nthreads = rq->threads > 0 ? rq->threads : cores();
    if (nthreads > max_jobs) nthreads = max_jobs;
    if (nthreads > 256) nthreads = 256;
    /* Each rendering thread holds its context, framebuffers, readback and
     * PNG of one figure: ~16 MiB and 10 bytes a pixel (0.6 GB at 8000 x
     * 8000). Refused up front, before any GL context or folder exists. */
    const double px = (double)rq->style.width * rq->style.height;
    const double need = rq->study_bytes +
                        nthreads * (STV_RENDER_BYTES_PER_THREAD + px * STV_RENDER_BYTES_PER_PIXEL);
    if (need > rq->memory_limit)
        return stv_error_set(err, STV_ERR_INPUT,
                             "-j %d with figures of %dx%d px (--size or [report] width, height) "
                             "needs about %.1f GiB, over [report] memory_limit = %.0f MiB; use "
                             "fewer jobs, a smaller size, or raise memory_limit",
                             nthreads, rq->style.width, rq->style.height, need / 1073741824.0,
                             rq->memory_limit / 1048576.0);
    sigset_t saved;
    stv_outdir_block_signals(&saved);
    for (p->started = 0; p->started < nthreads; p->started++)
        if (pthread_create(&p->th[p->started], NULL, render_worker, p)) break;
    pthread_sigmask(SIG_SETMASK, &saved, NULL);
    if (nthreads > 0 && p->started == 0)
        return stv_error_set(err, STV_ERR_NOMEM, "cannot start a rendering thread");
    return 0;
}

/* Waits until every worker has opened its renderer (or failed to). */
static int wait_ready(render_pool *p, stv_error *err)
{
    pthread_mutex_lock(&p->lock);
    while (p->ready < p->started) pthread_cond_wait(&p->gate, &p->lock);
    int rc = p->open_rc;
    if (rc) *err = p->open_err;
    pthread_mutex_unlock(&p->lock);
    return rc;
}

/* The first failure of a job, in figure order. */
static int job_failure(const render_pool *p, stv_error *err)
{
    for (int i = 0; i < p->rq->njobs; i++)
        if (p->rq->jobs[i].rc) {
            *err = p->rq->jobs[i].err;
            return p->rq->jobs[i].rc;
        }
    return 0;
}

/* Figures built ahead hold their data until rendered: a few MB for the
 * thesis study; beyond this the rest are built by the workers as usual. */
#define AHEAD_CSV_BYTES (16u * 1024 * 1024)

/* The GL library loads on one rendering thread for ~50 ms, with nothing
 * else for the other core to do: the calling thread builds figures (spec
 * and CSV) in order meanwhile, which the workers then only draw. It stops
 * once the library is loaded, so it never competes with the contexts'
 * warm-up. Before the gate opens: the workers see every built job. */
static void build_ahead(render_pool *p)
{
    stv__render_request *rq = p->rq;
    size_t bytes = 0;
    while (p->ahead < rq->njobs && !stv_interrupted() &&
           (p->ahead < rq->ahead_at_least ||
            (bytes < AHEAD_CSV_BYTES && !stv_renderer_library_loaded()))) {
        stv__figure_job *j = &rq->jobs[p->ahead++];
        j->rc = rq->build(rq->ctx, j->figure, &rq->style, &j->built, &j->built_csv, &j->err);
        bytes += j->built_csv.len;
        if (j->rc) break; /* its worker reports it */
    }
}

/* Figures between two early syncs of the output folder. */
#define SYNC_EVERY 16

/* While the workers draw, the calling thread, which only waits, puts the
 * files written so far on disk: writing them is the disk's time, not a
 * core's, and the commit's sync then has only the last figures' left
 * (10-17 ms of a thesis report's commit, measured with perf trace). */
static void sync_while_drawing(render_pool *p)
{
    int synced = 0;
    pthread_mutex_lock(&p->lock);
    while (p->exited < p->started) {
        int done = atomic_load(&p->done);
        if (done - synced >= SYNC_EVERY && done < p->rq->njobs && !atomic_load(&p->failed)) {
            pthread_mutex_unlock(&p->lock);
            stv_outdir_sync_early(p->od);
            pthread_mutex_lock(&p->lock);
            synced = done;
            continue;
        }
        pthread_cond_wait(&p->moved, &p->lock);
    }
    pthread_mutex_unlock(&p->lock);
}

/* Opens the gate (go 1: render; -1: give up) and joins the workers. */
static int finish_workers(render_pool *p, int go, stv_error *err)
{
    pthread_mutex_lock(&p->lock);
    p->go = go;
    pthread_cond_broadcast(&p->gate);
    pthread_mutex_unlock(&p->lock);
    if (go > 0 && p->od) sync_while_drawing(p);
    for (int i = 0; i < p->started; i++) pthread_join(p->th[i], NULL);
    p->started = 0;
    for (int i = 0; i < p->ahead; i++) { /* built but not drawn: a run that stopped */
        stv_figure_free(p->rq->jobs[i].built);
        p->rq->jobs[i].built = NULL;
        stv_buf_free(&p->rq->jobs[i].built_csv);
    }
    if (go < 0) return 0;
    int rc = job_failure(p, err);
    if (rc) return rc;
    if (stv_interrupted())
        return stv_error_set(err, STV_ERR_IO, "interrupted by signal %d", stv_interrupted());
    if (atomic_load(&p->done) != p->rq->njobs)
        return stv_error_set(err, STV_ERR_GL, "rendering stopped after %d of %d figures",
                             atomic_load(&p->done), p->rq->njobs);
    return 0;
}

int stv__render_pool_start(stv__render_pool **out, stv__render_request *rq, int max_jobs,
                           stv_error *err)
{
    *out = NULL;
    stv_heap_keep_freed();
    render_pool *p = calloc(1, sizeof *p);
    if (!p) return stv_error_set(err, STV_ERR_NOMEM, "out of memory");
    p->rq = rq;
    rq->done = 0;
    rq->render_ms = rq->encode_ms = 0;
    pthread_mutex_init(&p->lock, NULL);
    pthread_cond_init(&p->gate, NULL);
    pthread_cond_init(&p->moved, NULL);
    int rc = start_workers(p, max_jobs, err);
    if (rc) {
        stv__render_pool_cancel(p);
        return rc;
    }
    *out = p;
    return 0;
}

static void pool_free(render_pool *p)
{
    pthread_cond_destroy(&p->gate);
    pthread_cond_destroy(&p->moved);
    pthread_mutex_destroy(&p->lock);
    free(p);
}

void stv__render_pool_cancel(stv__render_pool *p)
{
    if (!p) return;
    finish_workers(p, -1, NULL);
    pool_free(p);
}

int stv__render_pool_run(stv__render_pool *p, stv_outdir *od, const char *dir, stv_error *err)
{
    stv__render_request *rq = p->rq;
    p->od = od;
    build_ahead(p);
    /* GL contexts first, the output folder second: see render_worker. */
    int rc = wait_ready(p, err);
    if (rc || (rc = stv_outdir_begin(od, dir, err))) {
        stv__render_pool_cancel(p);
        return rc;
    }
    rc = finish_workers(p, 1, err);
    rq->done = atomic_load(&p->done);
    rq->built_ahead = p->ahead;
    pool_free(p);
    return rc;
}

int stv__render_figures(stv__render_request *rq, stv_outdir *od, const char *dir, stv_error *err)
{
    stv__render_pool *p;
    int rc = stv__render_pool_start(&p, rq, rq->njobs, err);
    return rc ? rc : stv__render_pool_run(p, od, dir, err);
}
