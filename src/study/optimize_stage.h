/* optimize_stage.h: the optimization as a study stage (internal to src/study), opt-in by [optimize]
 * in_report. */
#ifndef STV_STUDY_OPTIMIZE_STAGE_H
#define STV_STUDY_OPTIMIZE_STAGE_H

#include "stv/study.h"

/* Fills s->opt when in_report is set and the ride analysis is ok. An
 * optimization the problem refuses (e.g. a freed parameter whose nominal is
 * 0) is not an error of the study: opt.run stays 0 and opt.note says why.
 * Only running out of memory fails. */
int stv__optimize_run(stv_study *s, stv_error *err);
void stv__optimize_free(stv_opt_study *o);

#endif
