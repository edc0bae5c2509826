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
    const char *svg;   /* "figures/fig11-amplitude-bounce.svg", or NULL when not written */
    const char *pdf;   /* likewise the PDF */
    int width, height; /* pixels */
} stv_report_figure;

/* What the comparison with a baseline results.json found for one key. */
typedef enum stv_drift_verdict {
    STV_DRIFT_SAME,          /* bit-identical */
    STV_DRIFT_WITHIN,        /* moved, by less than the limit */
    STV_DRIFT_BEYOND,        /* drift: moved by more than the limit */
    STV_DRIFT_DIAGNOSTIC,    /* a solver diagnostic: reported, never drift */
    STV_DRIFT_ONLY_BASELINE, /* drift: the key vanished */
    STV_DRIFT_ONLY_CURRENT,  /* drift: the key is new */
} stv_drift_verdict;

/* One number of results.json compared with the baseline (--baseline). */
typedef struct stv_drift_row {
    char *key;        /* JSON path, e.g. "poles[0][1]" */
    const char *unit; /* "rad/s", "m", "1", "flag", "diagnostic", ... */
    double baseline;  /* NaN when null or absent */
    double current;   /* NaN when null or absent */
    double deviation; /* |current − baseline|; inf when only one is a number */
    double floor;     /* the unit's absolute floor */
    double limit;     /* max(tolerance · max(|b|, |c|), floor) */
    stv_drift_verdict verdict;
} stv_drift_row;

/* A study-file key whose value differs between the baseline and this run. */
typedef struct stv_drift_input {
    char *key;                /* "vehicle.mass" */
    char *baseline, *current; /* JSON text of each value, "(absent)" if missing */
} stv_drift_input;

typedef struct stv_drift {
    const char *baseline_path;
    double tolerance;                 /* relative, [report] drift_tolerance */
    double floors[STV_DRIFT_NFLOORS]; /* [report] drift_abs_* */
    char baseline_software[64];       /* "stv 0.1.0" */
    char baseline_digest[65];         /* its config digest */
    int digest_changed;               /* config digests differ */
    int ninputs;                      /* changed study-file keys */
    stv_drift_input *inputs;
    int compared; /* keys compared (both sides numbers, diagnostics included) */
    int moved;    /* rows not bit-identical */
    int beyond;   /* rows that drift (one-sided keys included) */
    int missing;  /* keys present on one side only */
    int nrows;    /* every key of either side, in document order */
    stv_drift_row *rows;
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
