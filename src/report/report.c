/* report.c: study -> figures (in parallel) + data + results.json + HTML, in a temp folder. */
#include "stv/report.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "report/drift.h"
#include "report/junit.h"
#include "report/render_figures.h"
#include "stv/digest.h"
#include "stv/figures.h"
#include "stv/outdir.h"
#include "stv/progress.h"
#include "stv/report_html.h"
#include "stv/results_json.h"
#include "stv/study.h"
#include "stv/thesis_check.h"

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
}

static int build_figure(const void *ctx, int figure, const stv_figure_style *st, stv_figure **fig,
                        stv_buf *csv, stv_error *err)
{
    return stv_figures_build(ctx, figure, st, fig, csv, err);
}

static char *data_uri(const stv_buf *png, const char *prefix)
{
    static const char tbl[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    size_t n = png->len, plen = strlen(prefix), olen = plen + 4 * ((n + 2) / 3) + 1;
    char *out = malloc(olen), *o;
    if (!out) return NULL;
    memcpy(out, prefix, plen);
    o = out + plen;
    const unsigned char *s = (const unsigned char *)png->data;
    size_t i = 0;
    for (; i + 2 < n; i += 3) {
        unsigned v = (unsigned)s[i] << 16 | (unsigned)s[i + 1] << 8 | s[i + 2];
        *o++ = tbl[v >> 18 & 63];
        *o++ = tbl[v >> 12 & 63];
        *o++ = tbl[v >> 6 & 63];
        *o++ = tbl[v & 63];
    }
    if (i < n) {
        unsigned v = (unsigned)s[i] << 16 | (i + 1 < n ? (unsigned)s[i + 1] << 8 : 0);
        *o++ = tbl[v >> 18 & 63];
        *o++ = tbl[v >> 12 & 63];
        *o++ = i + 1 < n ? tbl[v >> 6 & 63] : '=';
        *o++ = '=';
    }
    *o = '\0';
    return out;
}

static int write_text(const stv_outdir *od, const char *rel, const stv_buf *b, stv_error *err)
{
    return stv_outdir_write(od, rel, b->data ? b->data : "", b->len, err);
}

int stv_report_run(const stv_config *cfg, const stv_report_options *opt, stv_report_stats *stats,
                   stv_error *err)
{
    memset(stats, 0, sizeof *stats);
    const double t0 = now_ms();
    stv_study study;
    stv_check check;
    stv_outdir od;
    stv_buf json = {0}, html = {0}, drift_json = {0}, junit = {0};
    stv__render_request pool = {0};
    stv__render_pool *renderers = NULL;
    stv_report_figure *rf = NULL;
    char digest[STV_SHA256_HEX_SIZE] = "";
    int rc, have_study = 0, have_outdir = 0;

    if (stv_config_digest(cfg, digest)) /* every PNG's Source chunk carries it */
        return stv_error_set(err, STV_ERR_NOMEM, "out of memory for the config digest");
    unsigned char chosen[STV_FIGURES_MAX_NUMBER + 1]; /* [report] figures (validated on read) */
    char why[128];
    if (stv_figures_select(cfg->report.figures, chosen, why, sizeof why))
        return stv_error_set(err, STV_ERR_INPUT, "[report] figures: %s", why);
    int max_jobs = 0;
    for (int i = 0; i < stv_figures_count(); i++) max_jobs += chosen[stv_figures_entry(i)->number];
    pool.build = build_figure;
    pool.ctx = &study;
    pool.threads = opt->jobs;
    pool.keep_png = opt->embed;
    pool.formats = cfg->report.formats;
    pool.dpi = cfg->report.dpi;
    pool.style = (stv_figure_style){.width = opt->width ? opt->width : cfg->report.width,
                                    .height = opt->height ? opt->height : cfg->report.height,
                                    .source = digest,
                                    .no_titles = !cfg->report.titles};
    pool.memory_limit = stv_config_memory_limit(cfg);
    pool.study_bytes = stv_config_study_bytes(cfg);
    pool.jobs = calloc((size_t)stv_figures_count(), sizeof *pool.jobs);
    rf = calloc((size_t)stv_figures_count(), sizeof *rf);
    if (!pool.jobs || !rf) {
        rc = stv_error_set(err, STV_ERR_NOMEM, "out of memory");
        goto done;
    }
    /* The renderers open (loading the GL library: ~0.1 s per context) while
     * the study runs; the figures it applies to are known only after it. */
    if ((rc = stv__render_pool_start(&renderers, &pool, max_jobs, err))) goto done;

    stv_progress("study: modes, responses, sweeps, sensitivities, ride%s",
                 cfg->optimize.in_report ? ", optimization" : "");
    if ((rc = stv_study_run(cfg, &study, err))) {
        stv_error_wrap(err, "analysis failed");
        goto done;
    }
    have_study = 1;
    /* A resonance outside the integration band is not in the RMS values. */
    if (study.ride.band_note[0]) fprintf(stderr, "stv: warning: body %s\n", study.ride.band_note);
    stv_thesis_check(&study, &check);
    stats->numerics_ms = now_ms() - t0;

    /* Handlers first, so a signal during begin is not lost; od is zeroed, so a
     * second signal before begin finishes has no folder to remove. */
    memset(&od, 0, sizeof od);
    stv_outdir_watch_signals(&od, NULL);
    have_outdir = 1;

    const double t1 = now_ms();
    for (int i = 0; i < stv_figures_count(); i++) {
        if (!stv_figures_applies(&study, i) || !chosen[stv_figures_entry(i)->number]) continue;
        stv__figure_job *j = &pool.jobs[pool.njobs++];
        j->figure = i;
        stv_figures_basename(stv_figures_entry(i), j->base, sizeof j->base);
        snprintf(j->src, sizeof j->src, "figures/%s.png", j->base);
        snprintf(j->svg, sizeof j->svg, "figures/%s.svg", j->base);
        snprintf(j->pdf, sizeof j->pdf, "figures/%s.pdf", j->base);
        snprintf(j->csv, sizeof j->csv, "data/%s.csv", j->base);
    }
    stv__render_pool *p = renderers;
    renderers = NULL; /* run ends the pool */
    rc = stv__render_pool_run(p, &od, opt->outdir ? opt->outdir : STV_OUTDIR_DEFAULT, err);
    stats->figures_ms = now_ms() - t1;
    stats->render_ms = pool.render_ms;
    stats->encode_ms = pool.encode_ms;
    stats->svg_ms = pool.svg_ms;
    stats->pdf_ms = pool.pdf_ms;
    stats->figures = pool.done;
    stats->figures_ahead = pool.built_ahead;
    if (rc) goto done;

    const double t2 = now_ms();
    for (int i = 0; i < pool.njobs; i++) {
        stv__figure_job *j = &pool.jobs[i];
        const int png = pool.formats & STV_FORMAT_PNG, svg = pool.formats & STV_FORMAT_SVG;
        /* the report shows the PNG, else the SVG; a PDF alone is only linked */
        const char *img = png ? j->src : svg ? j->svg : NULL;
        if (opt->embed && img &&
            !(j->data_uri = png ? data_uri(&j->png, "data:image/png;base64,")
                                : data_uri(&j->vec, "data:image/svg+xml;base64,"))) {
            rc = stv_error_set(err, STV_ERR_NOMEM, "out of memory embedding %s", j->base);
            goto done;
        }
        rf[i] = (stv_report_figure){.entry = stv_figures_entry(j->figure),
                                    .src = opt->embed ? j->data_uri : img,
                                    .svg = svg ? j->svg : NULL,
                                    .pdf = pool.formats & STV_FORMAT_PDF ? j->pdf : NULL,
                                    .csv = j->csv,
                                    .width = pool.style.width,
                                    .height = pool.style.height};
    }
    if ((rc = stv_results_json(&study, &check, &json, err))) goto done;
    if (opt->drift) {
        if ((rc = stv_drift_compare(opt->drift, json.data, err)) ||
            (rc = stv_drift_json(opt->drift, &drift_json, err)) ||
            (rc = write_text(&od, "drift.json", &drift_json, err)))
            goto done;
        stats->drift_beyond = opt->drift->beyond;
    }
    stats->check_failures = check.applies ? check.failures : 0; /* no verdict for another vehicle */
    stv_report_input in = {.study = &study,
                           .check = &check,
                           .digest = digest,
                           .figures = rf,
                           .nfigures = pool.njobs,
                           .drift = opt->drift};
    stv_progress("html: report.html");
    if ((rc = stv_report_html(&in, &html, err))) goto done;
    if ((rc = write_text(&od, "results.json", &json, err)) ||
        (rc = write_text(&od, "report.html", &html, err)))
        goto done;
    if (stv_interrupted()) {
        rc = stv_error_set(err, STV_ERR_IO, "interrupted by signal %d", stv_interrupted());
        goto done;
    }
    /* Built before the commit, so a failure to build it leaves DIR as it was. */
    stv_junit_input ju = {.study = &study, .check = &check, .drift = opt->drift};
    if (opt->junit && (rc = stv_junit_xml(&ju, &junit, err))) goto done;
    stv_progress("commit: %s", opt->outdir ? opt->outdir : STV_OUTDIR_DEFAULT);
    if ((rc = stv_outdir_commit(&od, err))) goto done;
    snprintf(stats->old_left, sizeof stats->old_left, "%s", stv_outdir_left_behind(&od));
    if (opt->junit) rc = stv_junit_save(opt->junit, &junit, err);
    stats->html_ms = now_ms() - t2;
done:
    stv__render_pool_cancel(renderers); /* a failed study: the threads never rendered */
    if (have_outdir) {
        stv_outdir_abort(&od);
        stv_outdir_unwatch_signals();
    }
    if (pool.jobs)
        for (int i = 0; i < pool.njobs; i++) {
            stv_buf_free(&pool.jobs[i].png);
            stv_buf_free(&pool.jobs[i].vec);
            free(pool.jobs[i].data_uri);
        }
    free(pool.jobs);
    free(rf);
    stv_buf_free(&json);
    stv_buf_free(&html);
    stv_buf_free(&drift_json);
    stv_buf_free(&junit);
    if (have_study) stv_study_free(&study);
    stats->total_ms = now_ms() - t0;
    return rc;
}
