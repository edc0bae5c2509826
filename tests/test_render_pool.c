/* test_render_pool.c: the rendering pool's figures built ahead, by the calling thread while the
 * GL library loads, are the figures its workers build: the same bytes in every file, and a
 * failure to build one is that figure's failure, its memory freed. */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "report/render_figures.h"
#include "stv/config.h"
#include "stv/figures.h"
#include "stv/outdir.h"
#include "stv/study.h"

static stv_study S;

typedef struct ctx {
    const stv_study *study;
    int fail_figure; /* the builder fails for this figure (-1: none) */
} ctx;

static int build(const void *c_, int figure, const stv_figure_style *st, stv_figure **fig,
                 stv_buf *csv, stv_error *err)
{
    const ctx *c = c_;
    if (figure == c->fail_figure)
        return stv_error_set(err, STV_ERR_INPUT, "figure %d refused by the test", figure);
    return stv_figures_build(c->study, figure, st, fig, csv, err);
}

/* Every figure that applies, as the report lists them. */
static int jobs_of(stv__render_request *rq, stv__figure_job *jobs, const ctx *c)
{
    memset(rq, 0, sizeof *rq);
    rq->build = build;
    rq->ctx = c;
    rq->threads = 2;
    rq->style = (stv_figure_style){.width = 400, .height = 250, .source = "test"};
    rq->memory_limit = 4e9;
    rq->jobs = jobs;
    for (int i = 0; i < stv_figures_count(); i++) {
        if (!stv_figures_applies(&S, i)) continue;
        stv__figure_job *j = &jobs[rq->njobs++];
        memset(j, 0, sizeof *j);
        j->figure = i;
        stv_figures_basename(stv_figures_entry(i), j->base, sizeof j->base);
        snprintf(j->src, sizeof j->src, "figures/%s.png", j->base);
        snprintf(j->csv, sizeof j->csv, "data/%s.csv", j->base);
    }
    return rq->njobs;
}

static char *slurp(const char *path, size_t *n)
{
    FILE *fp = fopen(path, "rb");
    if (!fp) return NULL;
    fseek(fp, 0, SEEK_END);
    long len = ftell(fp);
    fseek(fp, 0, SEEK_SET);
    char *b = malloc(len > 0 ? (size_t)len : 1);
    *n = b && len > 0 && fread(b, 1, (size_t)len, fp) == (size_t)len ? (size_t)len : 0;
    fclose(fp);
    return b;
}

/* Files of a/sub, each compared with b/sub's; returns how many matched. */
static int same_files(const char *a, const char *b, const char *sub)
{
    char da[512];
    snprintf(da, sizeof da, "%s/%s", a, sub);
    DIR *d = opendir(da);
    CHECK_MSG(d != NULL, "%s", da);
    if (!d) return 0;
    int n = 0;
    for (struct dirent *e; (e = readdir(d));) {
        if (e->d_name[0] == '.') continue;
        char pa[1024], pb[1024];
        snprintf(pa, sizeof pa, "%s/%s/%s", a, sub, e->d_name);
        snprintf(pb, sizeof pb, "%s/%s/%s", b, sub, e->d_name);
        size_t na = 0, nb = 0;
        char *x = slurp(pa, &na), *y = slurp(pb, &nb);
        int same = x && y && na > 0 && na == nb && !memcmp(x, y, na);
        CHECK_MSG(same, "%s and %s differ", pa, pb);
        n += same;
        free(x);
        free(y);
    }
    closedir(d);
    return n;
}

static void figures_built_ahead_should_be_the_figures_the_workers_build(void)
{
    static stv__figure_job ja[STV_FIGURES_MAX_NUMBER + 1], jb[STV_FIGURES_MAX_NUMBER + 1];
    ctx c = {&S, -1};
    stv__render_request a, b;
    stv_error err = {0};
    const char *da = STV_TEST_OUT "/pool/ahead", *db = STV_TEST_OUT "/pool/workers";
    /* every figure built ahead */
    int n = jobs_of(&a, ja, &c);
    a.ahead_at_least = n;
    stv_outdir od = {0};
    CHECK_MSG(stv__render_figures(&a, &od, da, &err) == 0, "%s", err.msg);
    CHECK(stv_outdir_commit(&od, &err) == 0);
    CHECK(a.built_ahead == n && a.done == n);
    /* the library is loaded by now: the workers build them all */
    jobs_of(&b, jb, &c);
    memset(&od, 0, sizeof od);
    CHECK_MSG(stv__render_figures(&b, &od, db, &err) == 0, "%s", err.msg);
    CHECK(stv_outdir_commit(&od, &err) == 0);
    CHECK(b.built_ahead == 0 && b.done == n);
    CHECK(same_files(da, db, "figures") == n);
    CHECK(same_files(da, db, "data") == n);
}

static void a_figure_that_fails_to_build_ahead_should_fail_the_run_naming_it(void)
{
    static stv__figure_job jobs[STV_FIGURES_MAX_NUMBER + 1];
    stv__render_request rq;
    ctx c = {&S, -1};
    int n = jobs_of(&rq, jobs, &c);
    const stv__figure_job *bad = &jobs[n / 2];
    c.fail_figure = bad->figure;
    rq.ahead_at_least = n; /* the ones after the failure are never built */
    stv_outdir od = {0};
    stv_error err = {0};
    int rc = stv__render_figures(&rq, &od, STV_TEST_OUT "/pool/failed", &err);
    stv_outdir_abort(&od);
    CHECK(rc == STV_ERR_INPUT);
    CHECK_MSG(strstr(err.msg, bad->base) && strstr(err.msg, "refused by the test"), "%s", err.msg);
    CHECK(rq.built_ahead == n / 2 + 1);
}

int main(void)
{
    stv_gsl_quiet();
    stv_config cfg;
    stv_config_default(&cfg);
    stv_error err = {0};
    if (stv_study_run(&cfg, &S, &err)) {
        fprintf(stderr, "study: %s\n", err.msg);
        return 1;
    }
    RUN(figures_built_ahead_should_be_the_figures_the_workers_build);
    RUN(a_figure_that_fails_to_build_ahead_should_fail_the_run_naming_it);
    stv_study_free(&S);
    return check_finish();
}
