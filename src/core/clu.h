/* clu.h: LU with partial pivoting of a small dense complex matrix, in place, no allocation. */
#ifndef STV_CORE_CLU_H
#define STV_CORE_CLU_H

#include <complex.h>

#include "stv/error.h"
#include "stv/model.h"

/* GSL's complex LU costs ~2,500 instructions on a 3×3 system (views, BLAS
 * calls, a permutation object); a frequency response makes 10⁵ of them.
 * This one is the same elimination on plain arrays, real and imaginary
 * parts apart. Fill n, re and im (row-major), then factor. */
typedef struct stv_clu {
    int n;
    double re[STV_MAX_STATE][STV_MAX_STATE], im[STV_MAX_STATE][STV_MAX_STATE];
    int piv[STV_MAX_STATE];                      /* row swapped with row i at step i */
    double complex u[STV_MAX_STATE];             /* the pivots U_ii */
    double ur[STV_MAX_STATE], ui[STV_MAX_STATE]; /* 1 / U_ii */
} stv_clu;

/* Factors P A = L U, pivoting on the largest |Re| + |Im| in each column
 * (BLAS izamax's measure). Returns 0, or STV_ERR_NUMERIC as soon as a pivot
 * has |Re| + |Im| <= tol (singular to that tolerance; tol 0: exactly). */
int stv__clu_factor(stv_clu *lu, double tol);

/* x = A⁻¹ b (x may be b). */
void stv__clu_solve(const stv_clu *lu, const double complex *b, double complex *x);

#endif
