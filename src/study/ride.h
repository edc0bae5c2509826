/* ride.h: the stages beyond the thesis (internal to src/study): ride on an ISO 8608
 * road, the damped absorber, and the reference vehicles compared with the study's. */
#ifndef STV_STUDY_RIDE_H
#define STV_STUDY_RIDE_H

#include "stv/study.h"

/* Fills s->ride from the resolved nominal study. A system with no stationary
 * response to a random road (unstable, undamped or rigid-body) is not an
 * error: ride.ok stays 0 and ride.note says why. */
int stv__ride_run(stv_study *s, stv_error *err);
void stv__ride_free(stv_ride *r);

/* The body modes outside the road band (ride.band_note), "" when none or
 * when the ride does not apply. */
void stv__ride_band_note(const stv_study *s, char *note, size_t n);

/* Fills s->reference[]: the built-in thesis vehicle and every study file of
 * templates/vehicles/ (compiled in), except the study's own vehicle. */
int stv__references_run(stv_study *s, stv_error *err);

#endif
