/* compare.h: `stv compare`: two studies into one report folder, atomically. */
#ifndef STV_COMPARE_H
#define STV_COMPARE_H

#include "stv/config.h"
#include "stv/error.h"

typedef struct stv_compare_options {
    const char *outdir; /* required */
    int jobs;           /* rendering threads; 0 = number of cores */
    int width, height;  /* figure size; 0 = the base's [report] width, height */
    int no_titles;      /* 1: no figure number, title or footer on the images */
} stv_compare_options;

typedef struct stv_compare_stats {
    int figures; /* rendered */
    int inputs;  /* study-file keys that differ */
    int changed; /* key results that differ */
    double total_ms;
    char old_left[4096]; /* the previous folder, when it could not be deleted; else "" */
} stv_compare_stats;

/* Runs both studies, writes compare.html, compare.json, figures/cmpNN-*.png and data/cmpNN-*.csv
 * into a temporary folder and swaps it into place. Returns 0; STV_ERR_INPUT for bad input
 * (nothing touched); another code on failure (the previous folder intact). */
int stv_compare_run(const stv_config *base, const stv_config *proposal,
                    const stv_compare_options *opt, stv_compare_stats *stats, stv_error *err);

#endif
