/* render_figures.h: figures built by a callback, rendered by a pool of threads (one GL context
 * each) into an output folder: shared by `stv report` and `stv compare`. */
#ifndef STV_REPORT_RENDER_FIGURES_H
#define STV_REPORT_RENDER_FIGURES_H

#include "stv/buf.h"
#include "stv/error.h"
#include "stv/figures.h"
#include "stv/outdir.h"

/* Builds figure `figure` (the caller's numbering) into *fig and its CSV;
 * called from several threads at once, so it must only read ctx. */
typedef int (*stv__figure_builder)(const void *ctx, int figure, const stv_figure_style *st,
                                   stv_figure **fig, stv_buf *csv, stv_error *err);

/* One figure's output, filled by whichever thread rendered it. */
typedef struct stv__figure_job {
    int figure;              /* passed to the builder */
    char base[96];           /* figNN-slug */
    char src[128], csv[128]; /* paths relative to the report */
    char svg[128], pdf[128]; /* likewise, used when formats asks for them */
    stv_buf png;             /* kept only with keep_png */
    stv_buf vec;             /* the SVG, kept with keep_png when no PNG is written */
    char *data_uri;          /* --embed (the caller's) */
    stv_figure *built;       /* built ahead by the pool, with its CSV (render_figures.c) */
    stv_buf built_csv;
    int rc;
    stv_error err;
} stv__figure_job;

typedef struct stv__render_request {
    stv__figure_builder build;
    const void *ctx;
    stv_figure_style style;
    int threads;                      /* 0: all cores */
    int keep_png;                     /* keep each job's PNG in memory (--embed) */
    int formats;                      /* STV_FORMAT_* files to write; 0 = PNG */
    int dpi;                          /* PNG pHYs and vector page size; 0 = 200 */
    double memory_limit, study_bytes; /* bytes: the budget and the studies' estimate */
    int ahead_at_least;               /* tests: jobs built ahead whatever the GL library does */
    stv__figure_job *jobs;            /* figure, base, src and csv set by the caller */
    int njobs;
    /* Filled by stv__render_figures. */
    int done;
    int built_ahead;             /* jobs built by the calling thread while the GL library loaded */
    double render_ms, encode_ms; /* summed over threads */
    double svg_ms, pdf_ms;       /* summed over threads: layout, painting, writing */
} stv__render_request;

/* The rendering threads of one run, between start and run (or cancel). */
typedef struct stv__render_pool stv__render_pool;

/* Starts at most max_jobs rendering threads (rq->threads, 0: all cores), each
 * opening its GL context at rq->style's size, and returns at once, so the
 * caller can run its study while the GL library loads. rq's style, formats
 * and dpi must be set; its jobs and njobs may be filled in until run, and
 * rq must stay put until run or cancel returns. Refuses up front
 * (STV_ERR_INPUT) when the threads' framebuffers and the studies would need
 * more than memory_limit. */
int stv__render_pool_start(stv__render_pool **out, stv__render_request *rq, int max_jobs,
                           stv_error *err);

/* Waits for every GL context, then begins the output folder od at dir (so a
 * GL failure leaves no temporary folder), renders every job into it (PNG,
 * SVG, PDF as formats says, and CSV) and joins the threads. The caller
 * commits or aborts od. Ends the pool either way. */
int stv__render_pool_run(stv__render_pool *p, stv_outdir *od, const char *dir, stv_error *err);

/* Ends the pool without rendering (the caller failed before run). */
void stv__render_pool_cancel(stv__render_pool *p);

/* start and run at once, for a caller with nothing to overlap. */
int stv__render_figures(stv__render_request *rq, stv_outdir *od, const char *dir, stv_error *err);

#endif
