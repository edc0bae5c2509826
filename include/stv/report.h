/* report.h: `stv report`: the whole study into an output folder, atomically. */
#ifndef STV_REPORT_H
#define STV_REPORT_H

#include "stv/config.h"
#include "stv/error.h"

typedef struct stv_report_options {
    const char *outdir;      /* NULL: STV_OUTDIR_DEFAULT */
    int jobs;                /* rendering threads; 0 = number of cores */
    int width, height;       /* figure size; 0 = from the config */
    int embed;               /* figures inlined as data URIs */
    struct stv_drift *drift; /* a loaded baseline (stv_drift_load), compared and
                              * written as drift.json; NULL for none */
    const char *junit;       /* JUnit XML file to write after the commit, or NULL */
} stv_report_options;

/* Where the time went (wall clock, ms), for the benchmark. */
typedef struct stv_report_stats {
    double numerics_ms; /* stv_study_run and the thesis check */
    double figures_ms;  /* building specs, rendering, encoding, writing (wall) */
    double render_ms;   /* summed over threads: layout + draw + readback */
    double encode_ms;   /* summed over threads: PNG encoding */
    double svg_ms;      /* summed over threads: SVG (layout, painting, writing) */
    double pdf_ms;      /* summed over threads: PDF (layout, painting, writing) */
    double html_ms;     /* results.json, drift, report.html */
    double total_ms;
    int figures;
    int figures_ahead;   /* of them, built while the GL library loaded */
    int drift_beyond;    /* keys that drift (opt->drift says which) */
    int check_failures;  /* thesis check items out of tolerance */
    char old_left[4096]; /* the previous report, when it could not be deleted; else "" */
} stv_report_stats;

/* Runs everything and commits the folder. Returns 0; STV_ERR_INPUT for bad
 * input (nothing touched); another code on failure (the previous folder
 * intact, no temporary folder left). A drift beyond tolerance is not a
 * failure here: the report is written and stats->drift_beyond says so. */
int stv_report_run(const stv_config *cfg, const stv_report_options *opt, stv_report_stats *stats,
                   stv_error *err);

#endif
