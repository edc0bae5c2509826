/* small_solve.h: D x = b for a 2×2 or 3×3 complex D by its adjugate, LU's fallback-free fast path.
 */
#ifndef STV_CORE_SMALL_SOLVE_H
#define STV_CORE_SMALL_SOLVE_H

#include <complex.h>
#include <math.h>

#include "core/clu.h"
#include "stv/model.h"

/* x = D⁻¹ b by Cramer's rule, D in lu->re, lu->im (n = lu->n, 2 or 3), scale
 * the largest |Re| + |Im| of its entries. Returns 0, or -1 (x untouched) for
 * any other size or when |det D| ≤ 1e-8 scaleⁿ (|Re| + |Im| again): near
 * singular, the caller factors D by LU, which then decides (with pivots of
 * at least ~1e-9 scale here, LU's own 64 ε scale test cannot fail). A curve
 * of 2,000 points on a 2×2 or 3×3 model costs a third of the LU's. */
int stv__small_solve(const stv_clu *lu, double scale, const double complex *b, double complex *x);

/* The same on D(ω) = K − ω²M + iωC of m made here (2×2 and 3×3 models; -1,
 * X untouched, for others and near singular): the same bits as filling an
 * stv_clu as freqresp.c does and calling stv__small_solve. */
int stv__small_solve_model(const stv_model *m, double omega, const double complex *F,
                           double complex *X);

/* D(ω) X = F as the curves solve it (freqresp.c): Cramer's rule on 2×2 and
 * 3×3 models, LU otherwise and near singular; STV_ERR_NUMERIC where LU finds
 * D singular (as stv_frf_solve). Within cond(D) ε of stv_frf_solve, not the
 * same bits: for curves and band integrals, not for the peaks, which are
 * refined and recomputed by LU. */
int stv__frf_solve_curve(const stv_model *m, double omega, const double complex *F,
                         double complex *X);

/* |z| as √(Re² + Im²) where neither square can overflow nor lose digits to
 * underflow (|Re|, |Im| within 1e±150), hypot's careful scaling elsewhere:
 * hypot was a quarter of a curve's cost. Within 1 ulp of hypot's. */
static inline double stv__magnitude(double complex z)
{
    const double a = fabs(creal(z)), b = fabs(cimag(z)), big = a > b ? a : b;
    if (big < 1e150 && big > 1e-150) return sqrt(a * a + b * b);
    return cabs(z);
}

#endif
