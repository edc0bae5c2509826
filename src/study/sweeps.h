/* sweeps.h: the one-at-a-time perturbation families (internal to src/study). */
#ifndef STV_STUDY_SWEEPS_H
#define STV_STUDY_SWEEPS_H

#include "stv/study.h"

/* Runs one family from the already resolved nominal models of s. */
int stv_sweep_run(const stv_study *s, stv_sweep_kind kind, stv_sweep *out, stv_error *err);
void stv_sweep_free(stv_sweep *sw);

#endif
