/* sweeps.h: the one-at-a-time perturbation families (internal to src/study). */
#ifndef STV_STUDY_SWEEPS_H
#define STV_STUDY_SWEEPS_H

#include "stv/study.h"

/* Runs one family from the already resolved nominal models of s. A level
 * whose model is the study's own (s->model, or s->model_abs for the
 * absorber's families) is left without modes and response (frf.omega NULL):
 * stv_sweep_fill_nominal copies them from s->modal and s->frf (or _abs)
 * once those are made. */
int stv_sweep_run(const stv_study *s, stv_sweep_kind kind, stv_sweep *out, stv_error *err);
int stv_sweep_fill_nominal(const stv_study *s, stv_sweep *sw, stv_error *err);
/* Whether kind varies the model with the absorber (its nominal is s->model_abs). */
int stv_sweep_with_absorber(stv_sweep_kind kind);
void stv_sweep_free(stv_sweep *sw);

#endif
