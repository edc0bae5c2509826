/* absorber.c: tuned mass damper: Den Hartog's optimum, amplitude curves, min-max search, tuning on
 * the vehicle. */
#include "stv/absorber.h"

#include <complex.h>
#include <gsl/gsl_eigen.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_min.h>
#include <gsl/gsl_multimin.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/gensymm.h"
#include "core/small_solve.h"
#include "stv/freqresp.h"

void stv_den_hartog_optimum(double mu, double *f, double *zeta)
{
    /* Den Hartog §3.3: f = 1/(1+μ) makes the two fixed points P, Q equally
     * high; ζ² = 3μ / (8(1+μ)³) makes the curve flat at (about) both. */
    if (f) *f = 1.0 / (1.0 + mu);
    if (zeta) *zeta = sqrt(3.0 * mu / (8.0 * pow(1.0 + mu, 3)));
}

double stv_den_hartog_peak(double mu)
{
    return sqrt(1.0 + 2.0 / mu);
}

double stv_tmd_amplitude_ratio(double mu, double f, double zeta, double g)
{
    const double g2 = g * g, f2 = f * f;
    if (isinf(zeta)) return 1.0 / fabs(1.0 - (1.0 + mu) * g2);
    if (mu == 0) return 1.0 / fabs(1.0 - g2);
    const double d = 2.0 * zeta * g; /* cA ω / (mA ωp²) relative: Den Hartog's 2(c/c_c)g */
    const double num = d * d + (g2 - f2) * (g2 - f2);
    const double a = g2 - 1.0 + mu * g2;
    const double b = mu * f2 * g2 - (g2 - 1.0) * (g2 - f2);
    const double den = d * d * a * a + b * b;
    return sqrt(num / den);
}

void stv_tmd_curve(double mu, double f, double zeta, const double *g, size_t n, double *amp)
{
    for (size_t i = 0; i < n; i++) amp[i] = stv_tmd_amplitude_ratio(mu, f, zeta, g[i]);
}

/* ---- peak finding: grid, then Brent on every local maximum ------------- */

typedef double (*amp_fn)(double x, void *p);

struct neg_param {
    amp_fn fn;
    void *p;
};

static double neg_amp(double x, void *p_)
{
    const struct neg_param *p = p_;
    return -p->fn(x, p->p);
}

/* Max of fn over [x0, x1] sampled at n points, each interior local maximum
 * within 50 % of the grid's best refined by Brent to 1e-12 relative. */
static int refined_max(amp_fn fn, void *p, double x0, double x1, size_t n, gsl_min_fminimizer *br,
                       double *best, double *x_at)
{
    double prev2 = fn(x0, p), prev = fn(x0 + (x1 - x0) / (double)(n - 1), p);
    double gridmax = fmax(prev2, prev);
    /* First pass: the grid maximum (to judge which local peaks matter). */
    for (size_t i = 2; i < n; i++)
        gridmax = fmax(gridmax, fn(x0 + (x1 - x0) * (double)i / (double)(n - 1), p));
    *best = prev2 >= prev ? prev2 : prev;
    *x_at = prev2 >= prev ? x0 : x0 + (x1 - x0) / (double)(n - 1);
    if (!isfinite(gridmax)) {
        *best = INFINITY;
        return 0;
    }
    for (size_t i = 2; i < n; i++) {
        double x = x0 + (x1 - x0) * (double)i / (double)(n - 1);
        double cur = fn(x, p);
        if (cur > *best) {
            *best = cur;
            *x_at = x;
        }
        double xm = x0 + (x1 - x0) * (double)(i - 1) / (double)(n - 1);
        if (prev > prev2 && prev > cur && prev >= 0.5 * gridmax) {
            double xl = x0 + (x1 - x0) * (double)(i - 2) / (double)(n - 1);
            struct neg_param np = {fn, p};
            gsl_function F = {neg_amp, &np};
            if (gsl_min_fminimizer_set_with_values(br, &F, xm, -prev, xl, -prev2, x, -cur) == 0) {
                for (int it = 0; it < 100; it++) {
                    if (gsl_min_fminimizer_iterate(br)) break;
                    double lo = gsl_min_fminimizer_x_lower(br), hi = gsl_min_fminimizer_x_upper(br);
                    if (gsl_min_test_interval(lo, hi, 0.0, 1e-12) == GSL_SUCCESS) break;
                }
                double v = -gsl_min_fminimizer_f_minimum(br);
                if (v > *best) {
                    *best = v;
                    *x_at = gsl_min_fminimizer_x_minimum(br);
                }
            }
        }
        prev2 = prev;
        prev = cur;
    }
    return 0;
}

struct tmd_param {
    double mu, f, zeta;
};

static double tmd_amp(double g, void *p_)
{
    const struct tmd_param *p = p_;
    return stv_tmd_amplitude_ratio(p->mu, p->f, p->zeta, g);
}

int stv_tmd_peak(double mu, double f, double zeta, double g0, double g1, double *peak, double *g_at,
                 stv_error *err)
{
    if (!(g1 > g0) || !(g0 >= 0))
        return stv_error_set(err, STV_ERR_INPUT, "tmd peak: need 0 <= g0 < g1");
    gsl_min_fminimizer *br = gsl_min_fminimizer_alloc(gsl_min_fminimizer_brent);
    if (!br) return stv_error_set(err, STV_ERR_NOMEM, "tmd peak: out of memory");
    struct tmd_param p = {mu, f, zeta};
    double x;
    refined_max(tmd_amp, &p, g0, g1, 4001, br, peak, &x);
    gsl_min_fminimizer_free(br);
    if (g_at) *g_at = x;
    return 0;
}

/* ---- numerical min-max tuning ------------------------------------------- */

struct minmax_param {
    double mu;
    gsl_min_fminimizer *br;
};

/* The g band holding both peaks for any μ <= 1 and sensible tunings. */
#define MM_G0 0.3
#define MM_G1 2.0

static double minmax_obj(const gsl_vector *x, void *p_)
{
    struct minmax_param *p = p_;
    struct tmd_param tp = {p->mu, gsl_vector_get(x, 0), exp(gsl_vector_get(x, 1))};
    if (!(tp.f > 0)) return INFINITY;
    double best, at;
    refined_max(tmd_amp, &tp, MM_G0, MM_G1, 1201, p->br, &best, &at);
    return best;
}

int stv_tmd_minmax_search(double mu, stv_tmd_minmax *out, stv_error *err)
{
    memset(out, 0, sizeof *out);
    if (!(mu > 0) || !(mu <= 1))
        return stv_error_set(err, STV_ERR_INPUT, "tmd search: mass ratio %g outside (0, 1]", mu);
    struct minmax_param p = {mu, gsl_min_fminimizer_alloc(gsl_min_fminimizer_brent)};
    gsl_multimin_fminimizer *nm =
        gsl_multimin_fminimizer_alloc(gsl_multimin_fminimizer_nmsimplex2, 2);
    gsl_vector *x = gsl_vector_alloc(2), *step = gsl_vector_alloc(2);
    int st = 0;
    if (!p.br || !nm || !x || !step) {
        st = stv_error_set(err, STV_ERR_NOMEM, "tmd search: out of memory");
        goto done;
    }
    double f0, z0;
    stv_den_hartog_optimum(mu, &f0, &z0);
    /* Start away from Den Hartog's point so the search is not just a check
     * that it stays put. */
    gsl_vector_set(x, 0, 1.1 * f0);
    gsl_vector_set(x, 1, log(0.5 * z0));
    gsl_multimin_function F = {minmax_obj, 2, &p};
    double best = INFINITY;
    /* A min-max has a kink at the optimum (the two peaks equal): restart the
     * simplex from its best point until it no longer improves. */
    for (int r = 0; r < 20; r++) {
        gsl_vector_set(step, 0, r == 0 ? 0.05 : 0.01);
        gsl_vector_set(step, 1, r == 0 ? 0.3 : 0.05);
        if (gsl_multimin_fminimizer_set(nm, &F, x, step)) {
            st = stv_error_set(err, STV_ERR_NUMERIC, "tmd search: simplex setup failed");
            goto done;
        }
        for (int it = 0; it < 2000; it++) {
            int s = gsl_multimin_fminimizer_iterate(nm);
            if (s == GSL_ENOPROG) break;
            if (s) {
                st = stv_error_set(err, STV_ERR_NUMERIC, "tmd search: %s", gsl_strerror(s));
                goto done;
            }
            if (gsl_multimin_test_size(gsl_multimin_fminimizer_size(nm), 1e-12) == GSL_SUCCESS)
                break;
        }
        double v = gsl_multimin_fminimizer_minimum(nm);
        gsl_vector_memcpy(x, gsl_multimin_fminimizer_x(nm));
        out->starts_used = r + 1;
        int better = v < best * (1 - 1e-13);
        best = fmin(best, v);
        if (!better && r > 0) break;
    }
    out->f = gsl_vector_get(x, 0);
    out->zeta = exp(gsl_vector_get(x, 1));
    out->peak = best;
    /* The two peak locations: maxima below and above the fixed-point midpoint. */
    {
        struct tmd_param tp = {mu, out->f, out->zeta};
        double gm = sqrt(1.0 / (1.0 + mu)), v;
        refined_max(tmd_amp, &tp, MM_G0, gm, 1201, p.br, &v, &out->g_peak[0]);
        refined_max(tmd_amp, &tp, gm, MM_G1, 1201, p.br, &v, &out->g_peak[1]);
    }
done:
    gsl_vector_free(x);
    gsl_vector_free(step);
    gsl_multimin_fminimizer_free(nm);
    gsl_min_fminimizer_free(p.br);
    return st;
}

/* ---- on the vehicle ------------------------------------------------------ */

int stv_absorber_tune_den_hartog(const stv_vehicle *v, double mass, double position,
                                 stv_absorber_tuning *out, stv_error *err)
{
    memset(out, 0, sizeof *out);
    if (!(mass > 0))
        return stv_error_set(err, STV_ERR_INPUT, "absorber mass %g: must be > 0", mass);
    stv_model m;
    stv_model_vehicle(&m, v, 0.0);
    double K[4] = {m.K[0][0], m.K[0][1], m.K[1][0], m.K[1][1]};
    double M[4] = {m.M[0][0], 0, 0, m.M[1][1]};
    double lam[2], vec[4];
    int rc = stv__gensymm(K, M, 2, lam, vec);
    if (rc == GSL_ENOMEM)
        return stv_error_set(err, STV_ERR_NOMEM, "absorber tuning: out of memory");
    if (rc)
        return stv_error_set(err, STV_ERR_NUMERIC, "absorber tuning: undamped eigenproblem failed");
    if (!(lam[0] > 0))
        return stv_error_set(err, STV_ERR_NUMERIC,
                             "absorber tuning: first undamped mode has ω² = %g (rigid or unstable)",
                             lam[0]);
    double phy = vec[0], pht = vec[2]; /* first column */
    if (phy < 0 || (phy == 0 && pht < 0)) {
        phy = -phy;
        pht = -pht;
    }
    /* Normalize φᵀMφ = 1 (GSL returns unit Euclidean length). */
    double mm = sqrt(m.M[0][0] * phy * phy + m.M[1][1] * pht * pht);
    phy /= mm;
    pht /= mm;
    double u = phy - position * pht;
    double scale = fabs(phy) + fabs(position * pht) + 1e-300;
    if (!(fabs(u) > 1e-9 * scale))
        return stv_error_set(err, STV_ERR_NUMERIC,
                             "absorber tuning: e = %g m is a node of the first mode", position);
    out->omega1 = sqrt(lam[0]);
    out->shape[0] = phy;
    out->shape[1] = pht;
    out->modal_mass = 1.0 / (u * u); /* φᵀMφ = 1 */
    out->mu = mass / out->modal_mass;
    stv_den_hartog_optimum(out->mu, &out->f, &out->zeta);
    out->absorber = (stv_absorber){
        .mass = mass,
        .stiffness = mass * out->f * out->f * out->omega1 * out->omega1,
        .damping = 2.0 * out->zeta * mass * out->omega1,
        .position = position,
    };
    return 0;
}

struct band_param {
    const stv_model *m;
    int failed;
};

static double bounce_amp(double w, void *p_)
{
    struct band_param *p = p_;
    double complex F[STV_MAX_DOF] = {0}, X[STV_MAX_DOF];
    for (int i = 0; i < p->m->n; i++) F[i] = p->m->f[i];
    /* a curve for the band's integral and for placing its maxima (each
     * refined and recomputed by LU): Cramer's rule (core/small_solve.h) */
    if (stv__frf_solve_curve(p->m, w, F, X)) {
        p->failed = 1;
        return INFINITY;
    }
    return stv__magnitude(X[STV_DOF_BOUNCE]);
}

/* The highest |Y| over [w0, w1]: the band's ends, and each interior grid
 * maximum refined as a root of d|Y|²/dω (stv_frf_refine_peak). y holds |Y|
 * on the grid (the RMS's: computing it again was half of a band's cost). */
static void band_peak(const stv_model *m, double w0, double w1, size_t points, const double *y,
                      double *peak, double *at)
{
    const double h = (w1 - w0) / (double)(points - 1);
    double prev2 = y[0], prev = y[1];
    *peak = prev2;
    *at = w0;
    for (size_t i = 2; i < points; i++) {
        const double w = i == points - 1 ? w1 : w0 + h * (double)i, cur = y[i];
        if (prev > prev2 && prev >= cur) {
            double wp, ap = prev, wm = w - h;
            if (!stv_frf_refine_peak(m, STV_DOF_BOUNCE, w - 2 * h, wm, w, &wp))
                ap = stv_frf_peak_amplitude(m, STV_DOF_BOUNCE, wp);
            if (!(ap >= prev)) { /* keep the grid's value */
                ap = prev;
                wp = wm;
            }
            /* A min-max optimum has equal peaks: within 1e-9 the higher
             * frequency wins, so rounding cannot flip which one is named. */
            if (ap >= *peak * (1 - 1e-9)) {
                *peak = fmax(ap, *peak);
                *at = wp;
            }
        }
        if (i == points - 1 && cur > *peak) {
            *peak = cur;
            *at = w;
        }
        prev2 = prev;
        prev = cur;
    }
}

int stv_absorber_band(const stv_vehicle *v, const stv_absorber *a, double force, double w0,
                      double w1, size_t points, stv_band_stats *out, double *omega, double *amp,
                      stv_error *err)
{
    memset(out, 0, sizeof *out);
    if (!(w0 >= 0) || !(w1 > w0) || !isfinite(w1))
        return stv_error_set(err, STV_ERR_INPUT, "absorber band [%g, %g] rad/s: need 0 <= w0 < w1",
                             w0, w1);
    if (points < 3) points = 3;
    points |= 1u;
    stv_model m;
    stv_absorber none = {0};
    stv_model_with_absorber(&m, v, a ? a : &none, force);
    struct band_param p = {&m, 0};
    const double h = (w1 - w0) / (double)(points - 1);
    double sum = 0, *y = amp ? amp : malloc(points * sizeof *y);
    if (!y) return stv_error_set(err, STV_ERR_NOMEM, "absorber band: out of memory");
    for (size_t i = 0; i < points; i++) {
        double w = i == points - 1 ? w1 : w0 + h * (double)i;
        y[i] = bounce_amp(w, &p);
        double simpson = (i == 0 || i == points - 1) ? 1.0 : (i % 2 ? 4.0 : 2.0);
        sum += simpson * y[i] * y[i];
        if (omega) omega[i] = w;
    }
    if (!p.failed) {
        out->rms = sqrt(sum * h / 3.0 / (w1 - w0));
        band_peak(&m, w0, w1, points, y, &out->peak, &out->peak_omega);
    }
    if (y != amp) free(y);
    if (p.failed)
        return stv_error_set(
            err, STV_ERR_NUMERIC,
            "absorber band: singular dynamic stiffness (undamped resonance) in the band");
    return 0;
}

void stv_absorber_comparison_free(stv_absorber_comparison *c)
{
    if (!c) return;
    free(c->omega);
    free(c->amp_none);
    free(c->amp_undamped);
    free(c->amp_tuned);
    free(c->amp_optimum);
    memset(c, 0, sizeof *c);
}

int stv_absorber_compare(const stv_vehicle *v, double force, double mass, double position,
                         double omega_exc, double w0, double w1, size_t points,
                         stv_absorber_comparison *out, stv_error *err)
{
    memset(out, 0, sizeof *out);
    int st = stv_absorber_tune_den_hartog(v, mass, position, &out->tuned, err);
    if (st) return st;
    out->undamped = (stv_absorber){
        .mass = mass,
        .stiffness = stv_absorber_tuned_stiffness(mass, omega_exc),
        .damping = 0.0,
        .position = position,
    };
    if (points < 3) points = 3;
    points |= 1u;
    out->omega = malloc(points * sizeof(double));
    out->amp_none = malloc(points * sizeof(double));
    out->amp_undamped = malloc(points * sizeof(double));
    out->amp_tuned = malloc(points * sizeof(double));
    out->amp_optimum = malloc(points * sizeof(double));
    if (!out->omega || !out->amp_none || !out->amp_undamped || !out->amp_tuned ||
        !out->amp_optimum) {
        stv_absorber_comparison_free(out);
        return stv_error_set(err, STV_ERR_NOMEM, "absorber comparison: out of memory");
    }
    out->points = points;
    if ((st = stv_absorber_band(v, NULL, force, w0, w1, points, &out->none_stats, out->omega,
                                out->amp_none, err)) ||
        (st = stv_absorber_band(v, &out->undamped, force, w0, w1, points, &out->undamped_stats,
                                NULL, out->amp_undamped, err)) ||
        (st = stv_absorber_band(v, &out->tuned.absorber, force, w0, w1, points, &out->tuned_stats,
                                NULL, out->amp_tuned, err)) ||
        (st = stv_absorber_minmax(v, force, &out->tuned.absorber, w1, &out->optimum,
                                  &out->optimum_evaluations, err)) ||
        (st = stv_absorber_band(v, &out->optimum, force, w0, w1, points, &out->optimum_stats, NULL,
                                out->amp_optimum, err))) {
        stv_absorber_comparison_free(out);
        return st;
    }
    return 0;
}
