/* clu.c: small dense complex LU (see clu.h). */
#include "core/clu.h"

#include <math.h>

/* re + i im exactly (no CMPLX: glibc defines it for gcc only). */
static inline double complex cx(double re, double im)
{
    double complex z;
    ((double *)&z)[0] = re; /* C11 6.2.5p13: laid out as double[2] */
    ((double *)&z)[1] = im;
    return z;
}

/* The bodies are inlined with n a constant for each small size (the FRF's
 * 2..5, the first-order 4..10), so the compiler unrolls the loops: a 3×3
 * solve took ~1,100 instructions through the general loops. */
#define STV_INLINE static inline __attribute__((always_inline))

STV_INLINE int factor_n(stv_clu *lu, double tol, const int n)
{
    for (int j = 0; j < n; j++) {
        int p = j;
        double best = fabs(lu->re[j][j]) + fabs(lu->im[j][j]);
        for (int i = j + 1; i < n; i++) {
            const double a = fabs(lu->re[i][j]) + fabs(lu->im[i][j]);
            if (a > best) best = a, p = i;
        }
        lu->piv[j] = p;
        if (p != j)
            for (int k = 0; k < n; k++) {
                double t = lu->re[j][k];
                lu->re[j][k] = lu->re[p][k], lu->re[p][k] = t;
                t = lu->im[j][k];
                lu->im[j][k] = lu->im[p][k], lu->im[p][k] = t;
            }
        if (!(best > tol)) return STV_ERR_NUMERIC; /* NaN too */
        /* 1 / (a + ib) by Smith's scaling: no overflow of a² + b². */
        const double a = lu->re[j][j], b = lu->im[j][j];
        double ir, ii;
        if (fabs(a) >= fabs(b)) {
            const double r = b / a, d = a + b * r;
            ir = 1 / d, ii = -r / d;
        } else {
            const double r = a / b, d = a * r + b;
            ir = r / d, ii = -1 / d;
        }
        lu->u[j] = cx(a, b);
        lu->ur[j] = ir, lu->ui[j] = ii;
        for (int i = j + 1; i < n; i++) {
            const double xr = lu->re[i][j], xi = lu->im[i][j];
            const double lr = xr * ir - xi * ii, li = xr * ii + xi * ir;
            lu->re[i][j] = lr, lu->im[i][j] = li;
            for (int k = j + 1; k < n; k++) {
                const double yr = lu->re[j][k], yi = lu->im[j][k];
                lu->re[i][k] -= lr * yr - li * yi;
                lu->im[i][k] -= lr * yi + li * yr;
            }
        }
    }
    return 0;
}

STV_INLINE void solve_n(const stv_clu *lu, const double complex *b, double complex *x, const int n)
{
    double xr[STV_MAX_STATE], xi[STV_MAX_STATE];
    for (int i = 0; i < n; i++) xr[i] = creal(b[i]), xi[i] = cimag(b[i]);
    for (int j = 0; j < n; j++) {
        const int p = lu->piv[j];
        if (p != j) {
            double t = xr[j];
            xr[j] = xr[p], xr[p] = t;
            t = xi[j];
            xi[j] = xi[p], xi[p] = t;
        }
    }
    for (int i = 1; i < n; i++) /* L y = P b, unit diagonal */
        for (int k = 0; k < i; k++) {
            xr[i] -= lu->re[i][k] * xr[k] - lu->im[i][k] * xi[k];
            xi[i] -= lu->re[i][k] * xi[k] + lu->im[i][k] * xr[k];
        }
    for (int i = n - 1; i >= 0; i--) { /* U x = y */
        double sr = xr[i], si = xi[i];
        for (int k = i + 1; k < n; k++) {
            sr -= lu->re[i][k] * xr[k] - lu->im[i][k] * xi[k];
            si -= lu->re[i][k] * xi[k] + lu->im[i][k] * xr[k];
        }
        xr[i] = sr * lu->ur[i] - si * lu->ui[i];
        xi[i] = sr * lu->ui[i] + si * lu->ur[i];
    }
    for (int i = 0; i < n; i++) x[i] = cx(xr[i], xi[i]);
}

/* One specialised body per size; the switch costs one branch. */
_Static_assert(STV_MAX_STATE == 10, "STV_CLU_SIZES lists 1..STV_MAX_STATE");
#define STV_CLU_SIZES(X) X(1) X(2) X(3) X(4) X(5) X(6) X(7) X(8) X(9) X(10)

int stv__clu_factor(stv_clu *lu, double tol)
{
    switch (lu->n) {
#define X(k)                                                                                       \
    case k:                                                                                        \
        return factor_n(lu, tol, k);
        STV_CLU_SIZES(X)
#undef X
    default:
        return STV_ERR_NUMERIC;
    }
}

void stv__clu_solve(const stv_clu *lu, const double complex *b, double complex *x)
{
    switch (lu->n) {
#define X(k)                                                                                       \
    case k:                                                                                        \
        solve_n(lu, b, x, k);                                                                      \
        return;
        STV_CLU_SIZES(X)
#undef X
    default:
        return;
    }
}
