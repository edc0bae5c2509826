/* freqresp.c: harmonic steady state X(ω), amplitude/phase grids and refined peaks. */
#include "stv/freqresp.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_min.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

int stv_frf_solve(const stv_model *m, double omega, const double complex *F, double complex *X)
{
    const int n = m->n;
    double D[2 * STV_MAX_DOF * STV_MAX_DOF]; /* interleaved re/im, row-major n×n */
    double b[2 * STV_MAX_DOF], x[2 * STV_MAX_DOF];
    size_t perm_data[STV_MAX_DOF];
    double scale = 0;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            double re = m->K[i][j] - omega * omega * m->M[i][j];
            double im = omega * m->C[i][j];
            D[2 * (i * n + j)] = re;
            D[2 * (i * n + j) + 1] = im;
            scale = fmax(scale, fabs(re) + fabs(im)); /* cheaper than hypot, same role */
        }
    for (int i = 0; i < n; i++) {
        b[2 * i] = creal(F[i]);
        b[2 * i + 1] = cimag(F[i]);
    }
    gsl_matrix_complex_view A = gsl_matrix_complex_view_array(D, (size_t)n, (size_t)n);
    gsl_vector_complex_view bv = gsl_vector_complex_view_array(b, (size_t)n);
    gsl_vector_complex_view xv = gsl_vector_complex_view_array(x, (size_t)n);
    gsl_permutation perm = {(size_t)n, perm_data};
    int signum;
    if (gsl_linalg_complex_LU_decomp(&A.matrix, &perm, &signum)) return STV_ERR_NUMERIC;
    /* A pivot at rounding level of the matrix means D is singular: an
     * undamped resonance. GSL would return inf/NaN or EDOM; say so plainly. */
    for (int i = 0; i < n; i++) {
        gsl_complex u = gsl_matrix_complex_get(&A.matrix, (size_t)i, (size_t)i);
        if (!(fabs(GSL_REAL(u)) + fabs(GSL_IMAG(u)) > 64 * GSL_DBL_EPSILON * scale))
            return STV_ERR_NUMERIC;
    }
    if (gsl_linalg_complex_LU_solve(&A.matrix, &perm, &bv.vector, &xv.vector))
        return STV_ERR_NUMERIC;
    for (int i = 0; i < n; i++) X[i] = x[2 * i] + I * x[2 * i + 1];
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
    size_t n = 0;
    for (size_t i = 0; i < points; i++) g[n++] = wmax * (double)i / (double)(points - 1);
    for (size_t i = 0; i < nextra; i++)
        if (extra[i] > 0 && extra[i] < wmax && isfinite(extra[i])) g[n++] = extra[i];
    qsort(g, n, sizeof *g, cmp_double);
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

typedef struct peak_fn {
    const stv_model *m;
    int j;
} peak_fn;

static double neg_amplitude(double w, void *params)
{
    const peak_fn *p = params;
    double a = stv_frf_amplitude(p->m, p->j, w);
    return isfinite(a) ? -a : -1e300;
}

int stv_frf_refine_peak(const stv_model *m, int j, double lo, double guess, double hi,
                        double *omega)
{
    *omega = guess;
    gsl_min_fminimizer *s = gsl_min_fminimizer_alloc(gsl_min_fminimizer_brent);
    if (!s) return STV_ERR_NOMEM;
    peak_fn p = {m, j};
    gsl_function fn = {neg_amplitude, &p};
    int rc = gsl_min_fminimizer_set(s, &fn, guess, lo, hi) ? STV_ERR_NUMERIC : 0;
    for (int it = 0; !rc && it < 200; it++) {
        if (gsl_min_fminimizer_iterate(s)) break;
        double a = gsl_min_fminimizer_x_lower(s), b = gsl_min_fminimizer_x_upper(s);
        if (gsl_min_test_interval(a, b, 0.0, 1e-10) == GSL_SUCCESS) break;
    }
    if (!rc) *omega = gsl_min_fminimizer_x_minimum(s);
    gsl_min_fminimizer_free(s);
    return rc;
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
        ap = stv_frf_amplitude(m, j, wp);
        if (!(ap >= a[i])) {
            wp = w[i];
            ap = a[i];
        }
        f->peaks[j][f->npeaks[j]++] = (stv_peak){wp, ap};
    }
}

int stv_frf_compute(const stv_model *m, const double *omega, size_t points, stv_frf *out,
                    stv_error *err)
{
    memset(out, 0, sizeof *out);
    out->n = m->n;
    out->points = points;
    out->omega = malloc(points * sizeof(double));
    int ok = out->omega != NULL;
    for (int j = 0; j < m->n && ok; j++) {
        out->amp[j] = malloc(points * sizeof(double));
        out->phase_deg[j] = malloc(points * sizeof(double));
        ok = out->amp[j] && out->phase_deg[j];
    }
    if (!ok) {
        stv_frf_free(out);
        return stv_error_set(err, STV_ERR_NOMEM, "out of memory for frequency response");
    }
    memcpy(out->omega, omega, points * sizeof(double));
    double complex F[STV_MAX_DOF], X[STV_MAX_DOF];
    for (int i = 0; i < m->n; i++) F[i] = m->f[i];
    for (size_t k = 0; k < points; k++) {
        int bad = stv_frf_solve(m, omega[k], F, X);
        for (int j = 0; j < m->n; j++) {
            out->amp[j][k] = bad ? INFINITY : cabs(X[j]);
            /* x = Im(X e^{iωt}) = |X| sin(ωt + arg X). */
            out->phase_deg[j][k] = bad ? NAN : carg(X[j]) * (180.0 / M_PI);
        }
    }
    for (int j = 0; j < m->n; j++) {
        unwrap_degrees(out->phase_deg[j], points);
        find_peaks(m, out, j);
    }
    return 0;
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
