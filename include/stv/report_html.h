/* report_html.h: results -> tables -> report.html through our template engine. */
#ifndef STV_REPORT_HTML_H
#define STV_REPORT_HTML_H

#include "stv/buf.h"
#include "stv/error.h"
#include "stv/figures.h"
#include "stv/study.h"
#include "stv/thesis_check.h"

/* One rendered figure as the report refers to it. */
typedef struct stv_report_figure {
    const stv_figure_entry *entry;
    const char *src;   /* "figures/fig11-amplitude-bounce.png", or a data: URI (--embed) */
    const char *csv;   /* "data/fig11-amplitude-bounce.csv" */
    int width, height; /* pixels */
} stv_report_figure;

/* A number that moved against a baseline results.json (--baseline). */
typedef struct stv_drift_row {
    char key[160]; /* JSON path, e.g. "poles[0][1]" */
    double baseline, current;
    double deviation; /* |current − baseline| / max(|baseline|, tiny) */
    int beyond;       /* deviation > tolerance */
} stv_drift_row;

typedef struct stv_drift {
    const char *baseline_path;
    double tolerance; /* relative, from [report] drift_tolerance */
    int compared;     /* numbers compared */
    int nrows;        /* rows: every number that moved */
    stv_drift_row *rows;
    int beyond;          /* rows beyond the tolerance */
    int missing;         /* keys present on one side only */
    void *baseline_json; /* the parsed baseline (private to src/report/drift.c) */
} stv_drift;

typedef struct stv_report_input {
    const stv_study *study;
    const stv_check *check;
    const char *digest; /* config digest, hex */
    const stv_report_figure *figures;
    int nfigures;
    const stv_drift *drift; /* NULL without --baseline */
} stv_report_input;

/* Renders the report (templates/report.html with templates/report.css
 * inlined, both compiled in) into out. Every user string is HTML-escaped. */
int stv_report_html(const stv_report_input *in, stv_buf *out, stv_error *err);

#endif
