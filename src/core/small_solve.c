/* small_solve.c: Cramer's rule on 2×2 and 3×3 complex systems (see small_solve.h). */
#include "core/small_solve.h"

#include <float.h>
#include <math.h>

/* Complex numbers as pairs: C's complex product checks for NaN on every
 * multiply (a call to __muldc3), which is most of a 3×3 cofactor's cost. */
typedef struct cz {
    double r, i;
} cz;

static inline cz mul(cz a, cz b)
{
    return (cz){a.r * b.r - a.i * b.i, a.r * b.i + a.i * b.r};
}
static inline cz sub(cz a, cz b)
{
    return (cz){a.r - b.r, a.i - b.i};
}
static inline cz add(cz a, cz b)
{
    return (cz){a.r + b.r, a.i + b.i};
}
static inline cz det2(cz a, cz b, cz c, cz d)
{
    return sub(mul(a, d), mul(b, c));
} /* ad − bc */
static inline double norm1(cz a)
{
    return fabs(a.r) + fabs(a.i);
}

/* re + i im exactly (no CMPLX: glibc defines it for gcc only). */
static inline double complex cx(cz a)
{
    double complex z;
    ((double *)&z)[0] = a.r; /* C11 6.2.5p13: laid out as double[2] */
    ((double *)&z)[1] = a.i;
    return z;
}

/* 1 / det, or -1 when det is too small against scale^n for Cramer's rule
 * (or scale^n is outside the range where |det|² is a normal number). */
static inline int inverse(cz det, double scale_n, cz *inv)
{
    if (!(scale_n > 1e-140 && scale_n < 1e140) || !(norm1(det) > 1e-8 * scale_n)) return -1;
    const double d2 = det.r * det.r + det.i * det.i;
    *inv = (cz){det.r / d2, -det.i / d2};
    return 0;
}

#define STV_INLINE static inline __attribute__((always_inline))

/* Cramer's rule on a (n = 2 or 3, a constant where inlined). */
STV_INLINE int cramer(const int n, const cz a[3][3], double scale, const double complex *b,
                      double complex *x)
{
#define A(i, j) (a[i][j])
    cz inv;
    if (n == 2) {
        const cz b0 = {creal(b[0]), cimag(b[0])}, b1 = {creal(b[1]), cimag(b[1])};
        if (inverse(det2(A(0, 0), A(0, 1), A(1, 0), A(1, 1)), scale * scale, &inv)) return -1;
        x[0] = cx(mul(sub(mul(A(1, 1), b0), mul(A(0, 1), b1)), inv));
        x[1] = cx(mul(sub(mul(A(0, 0), b1), mul(A(1, 0), b0)), inv));
        return 0;
    }
    /* The cofactors of the first row give det; a force on the first
     * coordinate alone (the study's) needs no other. */
    const cz c00 = det2(A(1, 1), A(1, 2), A(2, 1), A(2, 2));
    const cz c01 = det2(A(1, 2), A(1, 0), A(2, 2), A(2, 0));
    const cz c02 = det2(A(1, 0), A(1, 1), A(2, 0), A(2, 1));
    const cz det = add(add(mul(A(0, 0), c00), mul(A(0, 1), c01)), mul(A(0, 2), c02));
    if (inverse(det, scale * scale * scale, &inv)) return -1;
    const cz b0 = {creal(b[0]), cimag(b[0])}, b1 = {creal(b[1]), cimag(b[1])},
             b2 = {creal(b[2]), cimag(b[2])};
    if (b1.r == 0 && b1.i == 0 && b2.r == 0 && b2.i == 0) {
        const cz s = mul(b0, inv);
        x[0] = cx(mul(c00, s));
        x[1] = cx(mul(c01, s));
        x[2] = cx(mul(c02, s));
        return 0;
    }
    /* x_i = Σ_j C_ji b_j / det, C the cofactors. */
    const cz c10 = det2(A(0, 2), A(0, 1), A(2, 2), A(2, 1));
    const cz c11 = det2(A(0, 0), A(0, 2), A(2, 0), A(2, 2));
    const cz c12 = det2(A(0, 1), A(0, 0), A(2, 1), A(2, 0));
    const cz c20 = det2(A(0, 1), A(0, 2), A(1, 1), A(1, 2));
    const cz c21 = det2(A(0, 2), A(0, 0), A(1, 2), A(1, 0));
    const cz c22 = det2(A(0, 0), A(0, 1), A(1, 0), A(1, 1));
    x[0] = cx(mul(add(add(mul(c00, b0), mul(c10, b1)), mul(c20, b2)), inv));
    x[1] = cx(mul(add(add(mul(c01, b0), mul(c11, b1)), mul(c21, b2)), inv));
    x[2] = cx(mul(add(add(mul(c02, b0), mul(c12, b1)), mul(c22, b2)), inv));
    return 0;
#undef A
}

int stv__small_solve(const stv_clu *lu, double scale, const double complex *b, double complex *x)
{
    const int n = lu->n;
    if (n != 2 && n != 3) return -1;
    cz a[3][3];
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) a[i][j] = (cz){lu->re[i][j], lu->im[i][j]};
    return n == 2 ? cramer(2, a, scale, b, x) : cramer(3, a, scale, b, x);
}

/* D(ω) entry by entry as freqresp.c's fill_d makes it (the same operations,
 * so the same bits), into a small array rather than the LU's 10 × 10 one:
 * half of a curve point's cost was filling and reading that. */
STV_INLINE int solve_model(const int n, const stv_model *m, double omega, const double complex *F,
                           double complex *X)
{
    const double w2 = omega * omega;
    double scale = 0;
    cz a[3][3];
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            const double re = m->K[i][j] - w2 * m->M[i][j], im = omega * m->C[i][j];
            a[i][j] = (cz){re, im};
            const double s = fabs(re) + fabs(im);
            scale = s > scale ? s : scale;
        }
    return cramer(n, a, scale, F, X);
}

int stv__small_solve_model(const stv_model *m, double omega, const double complex *F,
                           double complex *X)
{
    if (m->n == 2) return solve_model(2, m, omega, F, X);
    if (m->n == 3) return solve_model(3, m, omega, F, X);
    return -1;
}
