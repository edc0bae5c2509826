/* drift.h: compares a run's results.json with a baseline one, number by number. */
#ifndef STV_REPORT_DRIFT_H
#define STV_REPORT_DRIFT_H

#include "stv/report_html.h"

/* Reads and parses the baseline (STV_ERR_INPUT naming the file when it is
 * missing or not JSON). */
int stv_drift_load(stv_drift *d, const char *path, double tolerance, stv_error *err);

/* Fills d's rows: every number whose value differs between the baseline and
 * `current_json`, with deviation |c − b| / max(|b|, |c|, 1e-12) (the floor
 * keeps quantities that are zero up to rounding from reading as 100 %), and
 * every key present on one side only (counted in `missing`, and beyond
 * tolerance, since a result that appears or vanishes is drift too). */
int stv_drift_compare(stv_drift *d, const char *current_json, stv_error *err);

void stv_drift_free(stv_drift *d);

#endif
