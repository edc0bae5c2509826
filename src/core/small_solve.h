/* small_solve.h: D x = b for a 2×2 or 3×3 complex D by its adjugate, LU's fallback-free fast path.
 */
#ifndef STV_CORE_SMALL_SOLVE_H
#define STV_CORE_SMALL_SOLVE_H

#include <complex.h>

#include "core/clu.h"

/* x = D⁻¹ b by Cramer's rule, D in lu->re, lu->im (n = lu->n, 2 or 3), scale
 * the largest |Re| + |Im| of its entries. Returns 0, or -1 (x untouched) for
 * any other size or when |det D| ≤ 1e-8 scaleⁿ (|Re| + |Im| again): near
 * singular, the caller factors D by LU, which then decides (with pivots of
 * at least ~1e-9 scale here, LU's own 64 ε scale test cannot fail). A curve
 * of 2,000 points on a 2×2 or 3×3 model costs a third of the LU's. */
int stv__small_solve(const stv_clu *lu, double scale, const double complex *b, double complex *x);

#endif
