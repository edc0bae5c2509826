/* freqresp.c: harmonic steady state X(ω), amplitude/phase grids and refined peaks. */
#include "stv/freqresp.h"

#include <gsl/gsl_linalg.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/clu.h"
#include "core/small_solve.h"

/* D(ω) = K − ω²M + iωC factored by complex LU, for one or more solves. */
typedef stv_clu frf_lu;

static int lu_factor(const stv_model *m, double omega, frf_lu *lu)
{
    const int n = m->n;
    const double w2 = omega * omega;
    double scale = 0;
    lu->n = n;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            const double re = m->K[i][j] - w2 * m->M[i][j], im = omega * m->C[i][j];
            lu->re[i][j] = re;
            lu->im[i][j] = im;
            const double a = fabs(re) + fabs(im); /* cheaper than hypot, same role */
            scale = a > scale ? a : scale;        /* fmax is a libm call here */
        }
    /* A pivot at rounding level of the matrix means D is singular: an
     * undamped resonance. Say so plainly rather than return inf or NaN. */
    return stv__clu_factor(lu, 64 * DBL_EPSILON * scale);
}

static int lu_solve(const frf_lu *lu, const double complex *F, double complex *X)
{
    stv__clu_solve(lu, F, X);
    return 0;
}

int stv_frf_solve(const stv_model *m, double omega, const double complex *F, double complex *X)
{
    frf_lu lu;
    int rc = lu_factor(m, omega, &lu);
    return rc ? rc : lu_solve(&lu, F, X);
}

int stv__frf_solve_curve(const stv_model *m, double omega, const double complex *F,
                         double complex *X)
{
    return stv__small_solve_model(m, omega, F, X) ? stv_frf_solve(m, omega, F, X) : 0;
}

double stv_frf_peak_amplitude(const stv_model *m, int j, double omega)
{
    const int n = m->n;
    double complex F[STV_MAX_DOF], X[STV_MAX_DOF], r[STV_MAX_DOF], dX[STV_MAX_DOF];
    frf_lu lu;
    for (int i = 0; i < n; i++) F[i] = m->f[i];
    if (lu_factor(m, omega, &lu) || lu_solve(&lu, F, X)) return INFINITY;
    /* One step of iterative refinement: the residual F − D X in long double
     * from K, M, C themselves, so neither the rounding of D's entries nor that
     * of the solve (each ~ε times D's condition number) is left in X. */
    const long double w = omega;
    for (int i = 0; i < n; i++) {
        long double re = m->f[i], im = 0;
        for (int k = 0; k < n; k++) {
            const long double dre = m->K[i][k] - w * w * m->M[i][k], dim = w * m->C[i][k];
            re -= dre * creal(X[k]) - dim * cimag(X[k]);
            im -= dre * cimag(X[k]) + dim * creal(X[k]);
        }
        r[i] = (double)re + I * (double)im;
    }
    if (lu_solve(&lu, r, dX)) return INFINITY;
    return cabs(X[j] + dX[j]);
}

int stv_frf_amp2_derivatives(const stv_model *m, int j, double omega, double g[3])
{
    const int n = m->n;
    double complex F[STV_MAX_DOF], X[STV_MAX_DOF], X1[STV_MAX_DOF], X2[STV_MAX_DOF];
    double complex r[STV_MAX_DOF] = {0};
    frf_lu lu;
    int rc = lu_factor(m, omega, &lu);
    for (int i = 0; i < n; i++) F[i] = m->f[i];
    if (rc || (rc = lu_solve(&lu, F, X))) return rc;
    /* D X = F with D' = −2ωM + iC, D'' = −2M:
     *   D X' = −D' X,   D X'' = −D'' X − 2 D' X'. */
    for (int i = 0; i < n; i++) {
        r[i] = 0;
        for (int k = 0; k < n; k++) r[i] -= (-2 * omega * m->M[i][k] + I * m->C[i][k]) * X[k];
    }
    if ((rc = lu_solve(&lu, r, X1))) return rc;
    for (int i = 0; i < n; i++) {
        r[i] = 0;
        for (int k = 0; k < n; k++)
            r[i] += 2 * m->M[i][k] * X[k] - 2 * (-2 * omega * m->M[i][k] + I * m->C[i][k]) * X1[k];
    }
    if ((rc = lu_solve(&lu, r, X2))) return rc;
    /* g = |X_j|², g' = 2 Re(X̄ X'), g'' = 2 (|X'|² + Re(X̄ X'')). */
    g[0] = creal(X[j]) * creal(X[j]) + cimag(X[j]) * cimag(X[j]);
    g[1] = 2 * creal(conj(X[j]) * X1[j]);
    g[2] =
        2 * (creal(X1[j]) * creal(X1[j]) + cimag(X1[j]) * cimag(X1[j]) + creal(conj(X[j]) * X2[j]));
    return 0;
}

int stv_frf_solve_block(const stv_model *m, double omega, const double *h, const double *g,
                        double *p, double *q)
{
    const int n = m->n, nn = 2 * n;
    double B[4 * STV_MAX_DOF * STV_MAX_DOF], rhs[2 * STV_MAX_DOF], sol[2 * STV_MAX_DOF];
    size_t perm_data[2 * STV_MAX_DOF];
    double scale = 0;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            double kd = m->K[i][j] - omega * omega * m->M[i][j];
            double wc = omega * m->C[i][j];
            B[i * nn + j] = kd; /* [K−ω²M   ωC   ] */
            B[i * nn + n + j] = wc;
            B[(n + i) * nn + j] = -wc; /* [−ωC     K−ω²M] */
            B[(n + i) * nn + n + j] = kd;
            scale = fmax(scale, fabs(kd) + fabs(wc));
        }
    for (int i = 0; i < n; i++) {
        rhs[i] = h[i];
        rhs[n + i] = g[i];
    }
    gsl_matrix_view A = gsl_matrix_view_array(B, (size_t)nn, (size_t)nn);
    gsl_vector_view bv = gsl_vector_view_array(rhs, (size_t)nn);
    gsl_vector_view xv = gsl_vector_view_array(sol, (size_t)nn);
    gsl_permutation perm = {(size_t)nn, perm_data};
    int signum;
    if (gsl_linalg_LU_decomp(&A.matrix, &perm, &signum)) return STV_ERR_NUMERIC;
    for (int i = 0; i < nn; i++) /* singular at an undamped resonance, as above */
        if (!(fabs(gsl_matrix_get(&A.matrix, (size_t)i, (size_t)i)) > 64 * GSL_DBL_EPSILON * scale))
            return STV_ERR_NUMERIC;
    if (gsl_linalg_LU_solve(&A.matrix, &perm, &bv.vector, &xv.vector)) return STV_ERR_NUMERIC;
    for (int i = 0; i < n; i++) {
        p[i] = sol[i];
        q[i] = sol[n + i];
    }
    return 0;
}

double stv_frf_amplitude(const stv_model *m, int j, double omega)
{
    double complex F[STV_MAX_DOF], X[STV_MAX_DOF];
    for (int i = 0; i < m->n; i++) F[i] = m->f[i];
    if (stv_frf_solve(m, omega, F, X)) return INFINITY;
    return cabs(X[j]);
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int stv_frf_grid(double wmax, size_t points, const double *extra, size_t nextra, double **out,
                 size_t *n_out, stv_error *err)
{
    if (points < 2 || !(wmax > 0))
        return stv_error_set(err, STV_ERR_INPUT, "frequency grid needs >= 2 points and max > 0");
    double *g = malloc((points + nextra) * sizeof *g);
    if (!g) return stv_error_set(err, STV_ERR_NOMEM, "out of memory for frequency grid");
    /* The uniform points are in order already: sort the few extras and
     * merge them in from the top (a qsort of the whole grid was 3 % of a study). */
    double ex[2 * STV_MAX_STATE];
    size_t ne = 0;
    for (size_t i = 0; i < nextra; i++)
        if (extra[i] > 0 && extra[i] < wmax && isfinite(extra[i])) {
            if (ne == sizeof ex / sizeof ex[0]) {
                free(g);
                return stv_error_set(err, STV_ERR_INPUT, "frequency grid: too many extra points");
            }
            ex[ne++] = extra[i];
        }
    qsort(ex, ne, sizeof *ex, cmp_double);
    size_t n = points + ne, u = points, e = ne;
    for (size_t k = n; k-- > 0;) {
        const double gu = u ? wmax * (double)(u - 1) / (double)(points - 1) : -INFINITY;
        if (e && ex[e - 1] > gu)
            g[k] = ex[--e];
        else
            g[k] = gu, u--;
    }
    /* Drop near-duplicates so the curve never has a zero-width step. */
    size_t k = 1;
    for (size_t i = 1; i < n; i++)
        if (g[i] - g[k - 1] > 1e-9 * wmax) g[k++] = g[i];
    *out = g;
    *n_out = k;
    return 0;
}

int stv_frf_modal_grid(const stv_modal *md, double wmax, size_t points, double **out, size_t *n_out,
                       stv_error *err)
{
    double extra[2 * STV_MAX_STATE];
    size_t ne = 0;
    for (int k = 0; k < md->npoles; k++) {
        extra[ne++] = md->pole[k].wn;
        extra[ne++] = md->pole[k].wd;
    }
    return stv_frf_grid(wmax, points, extra, ne, out, n_out, err);
}

int stv_frf_copy(stv_frf *dst, const stv_frf *src)
{
    *dst = *src;
    const size_t bytes = src->points * sizeof(double);
    dst->omega = NULL;
    for (int j = 0; j < STV_MAX_DOF; j++) dst->amp[j] = dst->phase_deg[j] = NULL;
    int ok = (dst->omega = malloc(bytes)) != NULL;
    if (ok) memcpy(dst->omega, src->omega, bytes);
    for (int j = 0; j < src->n && ok; j++) {
        if (src->amp[j] && (ok = (dst->amp[j] = malloc(bytes)) != NULL))
            memcpy(dst->amp[j], src->amp[j], bytes);
        if (ok && src->phase_deg[j] && (ok = (dst->phase_deg[j] = malloc(bytes)) != NULL))
            memcpy(dst->phase_deg[j], src->phase_deg[j], bytes);
    }
    if (ok) return 0;
    stv_frf_free(dst);
    return STV_ERR_NOMEM;
}

void stv_frf_free(stv_frf *f)
{
    if (!f) return;
    free(f->omega);
    for (int j = 0; j < STV_MAX_DOF; j++) {
        free(f->amp[j]);
        free(f->phase_deg[j]);
    }
    memset(f, 0, sizeof *f);
}

/* Brackets [a, b] with g'(a) > 0 > g'(b) around the maximum of |X_j| that the
 * grid put near `guess` in [lo, hi]; gl, gh receive g' there. Tries the
 * grid's own cells first, then 32 sub-cells (a cell may hold a maximum and a
 * minimum); the highest bracketed maximum wins. */
static int peak_bracket(const stv_model *m, int j, double lo, double guess, double hi, double *a,
                        double *b, double *ga, double *gb)
{
    double g0[3], g1[3], g2[3];
    if (stv_frf_amp2_derivatives(m, j, lo, g0) || stv_frf_amp2_derivatives(m, j, guess, g1) ||
        stv_frf_amp2_derivatives(m, j, hi, g2))
        return -1;
    if (g1[1] > 0 && g2[1] < 0) {
        *a = guess, *b = hi, *ga = g1[1], *gb = g2[1];
        return 0;
    }
    if (g0[1] > 0 && g1[1] < 0) {
        *a = lo, *b = guess, *ga = g0[1], *gb = g1[1];
        return 0;
    }
    enum { SUB = 32 };
    double best = -1, xp = lo, gp[3] = {g0[0], g0[1], g0[2]};
    for (int i = 1; i <= SUB; i++) {
        double x = i == SUB ? hi : lo + (hi - lo) * i / SUB, gx[3];
        if (stv_frf_amp2_derivatives(m, j, x, gx)) return -1;
        if (gp[1] > 0 && gx[1] < 0 && fmax(gp[0], gx[0]) > best) {
            best = fmax(gp[0], gx[0]);
            *a = xp, *b = x, *ga = gp[1], *gb = gx[1];
        }
        xp = x;
        memcpy(gp, gx, sizeof gp);
    }
    return best >= 0 ? 0 : -1;
}

int stv_frf_refine_peak(const stv_model *m, int j, double lo, double guess, double hi,
                        double *omega)
{
    *omega = guess;
    double a = lo, b = hi, ga, gb, g[3];
    if (!(lo < hi) || peak_bracket(m, j, lo, guess, hi, &a, &b, &ga, &gb)) return STV_ERR_NUMERIC;
    /* Newton on g' = d|X_j|²/dω inside the bracket, bisecting whenever the step
     * leaves it or does not halve the one before (g'' < 0 near a maximum, so
     * the step is well defined there). Each g' shrinks the bracket. */
    double x = guess > a && guess < b ? guess : 0.5 * (a + b), dx_old = b - a, dx = dx_old;
    for (int it = 0; it < 200; it++) {
        if (stv_frf_amp2_derivatives(m, j, x, g)) return STV_ERR_NUMERIC;
        if (g[1] > 0)
            a = x;
        else if (g[1] < 0)
            b = x;
        else
            break;
        const double step = -g[1] / g[2], xn = x + step;
        if (g[2] < 0 && xn > a && xn < b && fabs(step) < 0.5 * fabs(dx_old)) {
            dx_old = dx;
            dx = step;
            x = xn;
            /* Quadratic convergence: after a step of 1e-9 x the error is
             * ~1e-18 x / ζ, below rounding. Waiting for a step at rounding
             * level instead meets g' noise, rejects the step and bisects the
             * far end of the bracket for ~40 more solves. */
            if (fabs(step) <= 1e-9 * x) break;
        } else {
            dx_old = dx;
            dx = 0.5 * (b - a);
            x = a + dx;
        }
        /* The step is at rounding level (Newton has converged), or the
         * bracket has closed. */
        if (fabs(dx) <= 4 * DBL_EPSILON * x || b - a <= 4 * DBL_EPSILON * x) break;
    }
    *omega = x;
    return 0;
}

/* Unwraps along the grid from a first value in (−180°, 180°]: carg gives
 * −180° for a negative real X whose zero imaginary part came out as −0, which
 * would shift a whole curve by 360°. */
static void unwrap_degrees(double *ph, size_t n)
{
    double prev = NAN, offset = 0;
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(ph[i])) continue;
        if (!isfinite(prev) && ph[i] <= -180) offset = 360;
        if (isfinite(prev)) {
            double d = ph[i] + offset - prev;
            while (d > 180) {
                offset -= 360;
                d -= 360;
            }
            while (d <= -180) {
                offset += 360;
                d += 360;
            }
        }
        ph[i] += offset;
        prev = ph[i];
    }
}

static void find_peaks(const stv_model *m, stv_frf *f, int j)
{
    const double *a = f->amp[j], *w = f->omega;
    f->npeaks[j] = 0;
    for (size_t i = 1; i + 1 < f->points && f->npeaks[j] < STV_MAX_PEAKS; i++) {
        if (!isfinite(a[i])) {
            /* An undamped resonance sits exactly on the grid (the grid carries
             * each |s|): the peak is unbounded. */
            if (w[i] > 0) f->peaks[j][f->npeaks[j]++] = (stv_peak){w[i], INFINITY};
            continue;
        }
        if (!(a[i] > a[i - 1] && a[i] >= a[i + 1])) continue;
        double wp, ap;
        stv_frf_refine_peak(m, j, w[i - 1], w[i], w[i + 1], &wp);
        ap = stv_frf_peak_amplitude(m, j, wp);
        if (!(ap >= a[i])) {
            wp = w[i];
            ap = a[i];
        }
        f->peaks[j][f->npeaks[j]++] = (stv_peak){wp, ap};
    }
}

static int frf_compute(const stv_model *m, const double *omega, size_t points, int phases,
                       stv_frf *out, stv_error *err)
{
    memset(out, 0, sizeof *out);
    out->n = m->n;
    out->points = points;
    out->omega = malloc(points * sizeof(double));
    int ok = out->omega != NULL;
    for (int j = 0; j < m->n && ok; j++) {
        out->amp[j] = malloc(points * sizeof(double));
        out->phase_deg[j] = phases ? malloc(points * sizeof(double)) : NULL;
        ok = out->amp[j] && (out->phase_deg[j] || !phases);
    }
    if (!ok) {
        stv_frf_free(out);
        return stv_error_set(err, STV_ERR_NOMEM, "out of memory for frequency response");
    }
    memcpy(out->omega, omega, points * sizeof(double));
    double complex F[STV_MAX_DOF], X[STV_MAX_DOF];
    for (int i = 0; i < m->n; i++) F[i] = m->f[i];
    for (size_t k = 0; k < points; k++) {
        /* The curves (not the peaks, refined by LU below) by Cramer's rule on
         * 2×2 and 3×3 models, LU where D is near singular or larger. */
        const int bad = stv__frf_solve_curve(m, omega[k], F, X);
        for (int j = 0; j < m->n; j++) {
            out->amp[j][k] = bad ? INFINITY : stv__magnitude(X[j]);
            /* x = Im(X e^{iωt}) = |X| sin(ωt + arg X). */
            if (phases) out->phase_deg[j][k] = bad ? NAN : carg(X[j]) * (180.0 / M_PI);
        }
    }
    for (int j = 0; j < m->n; j++) {
        if (phases) unwrap_degrees(out->phase_deg[j], points);
        find_peaks(m, out, j);
    }
    return 0;
}

int stv_frf_compute(const stv_model *m, const double *omega, size_t points, stv_frf *out,
                    stv_error *err)
{
    return frf_compute(m, omega, points, 1, out, err);
}

int stv_frf_compute_peaks(const stv_model *m, const double *omega, size_t points, stv_frf *out,
                          stv_error *err)
{
    return frf_compute(m, omega, points, 0, out, err);
}

const stv_peak *stv_frf_highest_peak(const stv_frf *f, int j)
{
    const stv_peak *best = NULL;
    for (int k = 0; k < f->npeaks[j]; k++)
        if (isfinite(f->peaks[j][k].amplitude) &&
            (!best || f->peaks[j][k].amplitude > best->amplitude))
            best = &f->peaks[j][k];
    return best;
}
