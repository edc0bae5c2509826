/* absorber_minmax.h: the min-max absorber's searches, for the tests that set one against the other.
 */
#ifndef STV_CORE_ABSORBER_MINMAX_H
#define STV_CORE_ABSORBER_MINMAX_H

#include "stv/absorber.h"

/* The simplex search alone (GSL nmsimplex2 in (ln kA, ln cA), restarted until
 * a restart no longer improves): what stv_absorber_minmax falls back on when
 * its optimum is not two equal peaks. */
int stv__absorber_minmax_simplex(const stv_vehicle *v, double force, const stv_absorber *start,
                                 double w1, stv_absorber *out, int *evaluations, stv_error *err);

#endif
