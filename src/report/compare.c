/* compare.c: `stv compare`: both studies -> the comparison rows, the overlaid figures (in
 * parallel) and compare.html, compare.json, in a temporary folder swapped into place. */
#include "stv/compare.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "report/compare.h"
#include "report/render_figures.h"
#include "stv/digest.h"
#include "stv/figures_compare.h"
#include "stv/outdir.h"
#include "stv/progress.h"
#include "stv/results_json.h"
#include "stv/study.h"
#include "stv/thesis_check.h"

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
}

/* What the figure builder reads: the two studies. */
typedef struct pair {
    const stv_study *s[2];
} pair;

static int build_figure(const void *ctx, int figure, const stv_figure_style *st, stv_figure **fig,
                        stv_buf *csv, stv_error *err)
{
    const pair *p = ctx;
    return stv_compare_figures_build(p->s[0], p->s[1], figure, st, fig, csv, err);
}

static int write_text(const stv_outdir *od, const char *rel, const stv_buf *b, stv_error *err)
{
    return stv_outdir_write(od, rel, b->data ? b->data : "", b->len, err);
}

/* One study, its thesis check and digest, named in errors by its side. */
static int run_side(const stv_config *cfg, const char *name, stv_study *s, stv_check *check,
                    char digest[STV_SHA256_HEX_SIZE], stv_error *err)
{
    stv_progress("study of the %s: %s", name, cfg->vehicle.name);
    int rc = stv_study_run(cfg, s, err);
    if (rc) {
        stv_error_wrap(err, "%s (%s): analysis failed", name, cfg->source);
        return rc;
    }
    if (s->ride.band_note[0])
        fprintf(stderr, "stv: warning: %s: body %s\n", name, s->ride.band_note);
    stv_thesis_check(s, check);
    if (stv_config_digest(cfg, digest)) {
        stv_study_free(s);
        return stv_error_set(err, STV_ERR_NOMEM, "out of memory for the config digest");
    }
    return 0;
}

int stv_compare_run(const stv_config *base, const stv_config *proposal,
                    const stv_compare_options *opt, stv_compare_stats *stats, stv_error *err)
{
    memset(stats, 0, sizeof *stats);
    const double t0 = now_ms();
    const stv_config *cfg[2] = {base, proposal};
    static const char *const names[2] = {"base", "proposal"};
    stv_study study[2];
    stv_check check[2];
    char digest[2][STV_SHA256_HEX_SIZE] = {"", ""};
    stv_outdir od;
    stv_buf json = {0}, html = {0};
    stv__render_request rq = {0};
    stv_report_figure *rf = NULL;
    stv__compare *cmp = NULL;
    stv__key_rows *keys = NULL;
    int rc = 0, nstudies = 0, have_outdir = 0;

    if (!opt->outdir || !opt->outdir[0])
        return stv_error_set(err, STV_ERR_INPUT, "no output folder (-o DIR)");
    for (; nstudies < 2; nstudies++)
        if ((rc = run_side(cfg[nstudies], names[nstudies], &study[nstudies], &check[nstudies],
                           digest[nstudies], err)))
            goto done;

    /* The rows first: they need no folder. */
    cmp = calloc(1, sizeof *cmp);
    keys = calloc(2, sizeof *keys);
    rq.jobs = calloc((size_t)stv_compare_figures_count(), sizeof *rq.jobs);
    rf = calloc((size_t)stv_compare_figures_count(), sizeof *rf);
    if (!cmp || !keys || !rq.jobs || !rf) {
        rc = stv_error_set(err, STV_ERR_NOMEM, "out of memory");
        goto done;
    }
    for (int s = 0; s < 2; s++) {
        stv_report_input in = {.study = &study[s], .check = &check[s], .digest = digest[s]};
        stv__key_results(&in, &keys[s]);
    }
    if ((rc = stv__compare_build(base, proposal, &keys[0], &keys[1], cmp, err))) goto done;

    /* Handlers first, so a signal during begin is not lost (see stv_report_run). */
    memset(&od, 0, sizeof od);
    stv_outdir_watch_signals(&od, NULL);
    have_outdir = 1;

    pair p = {{&study[0], &study[1]}};
    rq.build = build_figure;
    rq.ctx = &p;
    rq.threads = opt->jobs;
    rq.formats = base->report.formats; /* the base's [report] format, or --format */
    rq.dpi = base->report.dpi;
    rq.style = (stv_figure_style){.width = opt->width ? opt->width : base->report.width,
                                  .height = opt->height ? opt->height : base->report.height,
                                  .source = digest[1],
                                  .no_titles = opt->no_titles || !base->report.titles};
    /* Both studies are held at once. */
    rq.memory_limit = stv_config_memory_limit(base);
    rq.study_bytes = stv_config_study_bytes(base) + stv_config_study_bytes(proposal);
    char omitted[256] = "";
    for (int i = 0; i < stv_compare_figures_count(); i++) {
        const stv_figure_entry *e = stv_compare_figures_entry(i);
        if (!stv_compare_figures_applies(&study[0], &study[1], i)) {
            snprintf(omitted + strlen(omitted), sizeof omitted - strlen(omitted),
                     "%sFigure %d (%s) is not drawn: neither study %s.", omitted[0] ? " " : "",
                     e->number, e->slug,
                     !strcmp(e->section, "stability") ? "has a [stability] section"
                                                      : "could analyse the ride");
            continue;
        }
        stv__figure_job *j = &rq.jobs[rq.njobs++];
        j->figure = i;
        stv_compare_figures_basename(e, j->base, sizeof j->base);
        snprintf(j->src, sizeof j->src, "figures/%s.png", j->base);
        snprintf(j->svg, sizeof j->svg, "figures/%s.svg", j->base);
        snprintf(j->pdf, sizeof j->pdf, "figures/%s.pdf", j->base);
        snprintf(j->csv, sizeof j->csv, "data/%s.csv", j->base);
    }
    rc = stv__render_figures(&rq, &od, opt->outdir, err);
    stats->figures = rq.done;
    if (rc) goto done;

    const int png = rq.formats & STV_FORMAT_PNG, svg = rq.formats & STV_FORMAT_SVG;
    for (int i = 0; i < rq.njobs; i++) {
        const stv__figure_job *j = &rq.jobs[i];
        /* the page shows the PNG, else the SVG; a PDF alone is only linked */
        rf[i] = (stv_report_figure){.entry = stv_compare_figures_entry(j->figure),
                                    .src = png   ? j->src
                                           : svg ? j->svg
                                                 : NULL,
                                    .svg = svg ? j->svg : NULL,
                                    .pdf = rq.formats & STV_FORMAT_PDF ? j->pdf : NULL,
                                    .csv = j->csv,
                                    .width = rq.style.width,
                                    .height = rq.style.height};
    }
    const stv__cmp_side side[2] = {
        {base->source, base->vehicle.name, digest[0]},
        {proposal->source, proposal->vehicle.name, digest[1]},
    };
    stv_progress("html: compare.html");
    if ((rc = stv__compare_json(cmp, side, &json, err)) ||
        (rc =
             stv__compare_html(cmp, side, rf, rq.njobs, omitted, base->report.paper, &html, err)) ||
        (rc = write_text(&od, "compare.json", &json, err)) ||
        (rc = write_text(&od, "compare.html", &html, err)))
        goto done;
    if (stv_interrupted()) {
        rc = stv_error_set(err, STV_ERR_IO, "interrupted by signal %d", stv_interrupted());
        goto done;
    }
    stv_progress("commit: %s", opt->outdir);
    if ((rc = stv_outdir_commit(&od, err))) goto done;
    snprintf(stats->old_left, sizeof stats->old_left, "%s", stv_outdir_left_behind(&od));
    stats->inputs = cmp->ninputs;
    stats->changed = cmp->nchanged;
done:
    if (have_outdir) {
        stv_outdir_abort(&od);
        stv_outdir_unwatch_signals();
    }
    if (rq.jobs)
        for (int i = 0; i < rq.njobs; i++) {
            stv_buf_free(&rq.jobs[i].png);
            stv_buf_free(&rq.jobs[i].vec);
        }
    free(rq.jobs);
    free(rf);
    free(cmp);
    free(keys);
    stv_buf_free(&json);
    stv_buf_free(&html);
    for (int s = 0; s < nstudies; s++) stv_study_free(&study[s]);
    stats->total_ms = now_ms() - t0;
    return rc;
}
