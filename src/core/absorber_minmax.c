/* absorber_minmax.c: the damper (kA, cA) that minimises the highest primary bounce peak of the
 * vehicle itself, its damping and both body modes included, searched from Den Hartog's tuning. */
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multimin.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/absorber_minmax.h"
#include "stv/absorber.h"
#include "stv/freqresp.h"
#include "stv/modal.h"

/* Points of the search grid over the band; each pole's |s| and ωd are added,
 * so every resonance shows as a grid maximum however sharp, and each maximum
 * is then refined exactly (a root of d|Y|²/dω). */
#define SEARCH_POINTS 201

typedef struct minmax_ctx {
    const stv_vehicle *v;
    stv_absorber a; /* mA, e fixed; kA, cA set per evaluation */
    double force, w1;
    int evaluations;
} minmax_ctx;

/* |X_j(ω)| on the search grid, whose values only place the maxima (each is
 * then refined and its amplitude recomputed exactly): Cramer's rule for the
 * 3-DOF vehicle with absorber, a fifth of an LU solve; LU otherwise. */
static double grid_amplitude(const stv_model *m, int j, double w)
{
    if (m->n != 3) return stv_frf_amplitude(m, j, w);
    double complex D[3][3], N[3][3];
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++)
            D[r][c] = N[r][c] = (m->K[r][c] - w * w * m->M[r][c]) + I * (w * m->C[r][c]);
    for (int r = 0; r < 3; r++) N[r][j] = m->f[r];
#define DET3(A)                                                                                    \
    ((A)[0][0] * ((A)[1][1] * (A)[2][2] - (A)[1][2] * (A)[2][1]) -                                 \
     (A)[0][1] * ((A)[1][0] * (A)[2][2] - (A)[1][2] * (A)[2][0]) +                                 \
     (A)[0][2] * ((A)[1][0] * (A)[2][1] - (A)[1][1] * (A)[2][0]))
    const double complex d = DET3(D), dj = DET3(N);
#undef DET3
    const double d2 = creal(d) * creal(d) + cimag(d) * cimag(d);
    /* singular (an undamped resonance on the grid): unbounded, as the LU says */
    if (!(d2 > 0)) return INFINITY;
    return sqrt((creal(dj) * creal(dj) + cimag(dj) * cimag(dj)) / d2);
}

/* One candidate of the highest-peak search: a grid maximum (refined unless
 * it sits at the band's top end) or the band's start. */
typedef struct peak_cand {
    double w, amp;
    int refined;
} peak_cand;
#define MAX_CANDS 64

/* The candidates for the highest peak of the bounce of m over [0, w1], in
 * order of frequency: *ncand of them, the first MAX_CANDS kept in c; *best is
 * the highest of all (the first of equal heights). Returns 0, or -1 when the
 * system is unstable or a pole is not found (the highest peak is then
 * unbounded), -2 when the grid fails. */
static int scan_peaks(const stv_model *m, double w1, size_t points, peak_cand *c, int *ncand,
                      peak_cand *best)
{
    double complex s[STV_MAX_STATE];
    int unstable;
    *ncand = 0;
    /* (An undamped mode the force does not reach is no obstacle: only a
     * singular solve on the grid, an unbounded peak, is.) The grid carries
     * each pole's |s| and ωd, as stv_frf_modal_grid's does. */
    if (stv_modal_poles(m, s, &unstable) || unstable) return -1;
    double extra[2 * STV_MAX_STATE], *g;
    size_t n, ne = 0;
    for (int k = 0; k < 2 * m->n; k++) {
        extra[ne++] = cabs(s[k]);
        extra[ne++] = fabs(cimag(s[k]));
    }
    if (stv_frf_grid(w1, points, extra, ne, &g, &n, NULL)) return -2;
    const int j = STV_DOF_BOUNCE;
    int nc = 0;
    double a0 = grid_amplitude(m, j, g[0]), a1 = grid_amplitude(m, j, g[1]);
    *best = c[nc++] = (peak_cand){g[0], a0, 0};
    for (size_t i = 2; i <= n; i++) {
        const double a2 = i < n ? grid_amplitude(m, j, g[i]) : -INFINITY;
        if (a1 > a0 && a1 >= a2) {
            double wp = g[i - 1], ap = a1;
            int refined = 0;
            if (i < n && !stv_frf_refine_peak(m, j, g[i - 2], g[i - 1], g[i], &wp)) {
                ap = stv_frf_peak_amplitude(m, j, wp);
                refined = 1;
            }
            if (!(ap >= a1)) {
                ap = a1;
                wp = g[i - 1];
                refined = 0;
            }
            if (nc < MAX_CANDS) c[nc] = (peak_cand){wp, ap, refined};
            nc++;
            if (ap > best->amp) *best = (peak_cand){wp, ap, refined};
        }
        a0 = a1;
        a1 = a2;
    }
    free(g);
    *ncand = nc;
    return 0;
}

double stv_absorber_highest_peak(const stv_vehicle *v, const stv_absorber *a, double force,
                                 double w1, size_t points, double *at)
{
    stv_model m;
    peak_cand c[MAX_CANDS], best;
    int nc;
    stv_model_with_absorber(&m, v, a, force);
    const int rc = scan_peaks(&m, w1, points, c, &nc, &best);
    if (rc) return rc == -1 ? INFINITY : NAN;
    if (at) *at = best.w;
    return best.amp;
}

/* The objective in x = (ln kA, ln cA): both stay positive, and a step is a
 * relative change whatever the units. */
static double objective(const gsl_vector *x, void *p)
{
    minmax_ctx *c = p;
    c->a.stiffness = exp(gsl_vector_get(x, 0));
    c->a.damping = exp(gsl_vector_get(x, 1));
    c->evaluations++;
    const double y = stv_absorber_highest_peak(c->v, &c->a, c->force, c->w1, SEARCH_POINTS, NULL);
    return isfinite(y) ? y : GSL_POSINF;
}

/* The simplex to a size of `size` (in ln kA, ln cA), restarted at most
 * runs − 1 times. */
static int simplex(const stv_vehicle *v, double force, const stv_absorber *start, double w1,
                   double size, int runs, stv_absorber *out, int *evaluations, stv_error *err)
{
    *out = *start;
    if (!(start->mass > 0) || !(start->stiffness > 0) || !(start->damping > 0) || !(w1 > 0))
        return stv_error_set(err, STV_ERR_INPUT,
                             "absorber min-max: needs mA, kA, cA > 0 to start from and a band");
    minmax_ctx c = {v, *start, force, w1, 0};
    gsl_multimin_fminimizer *nm =
        gsl_multimin_fminimizer_alloc(gsl_multimin_fminimizer_nmsimplex2, 2);
    gsl_vector *x = gsl_vector_alloc(2), *step = gsl_vector_alloc(2);
    int st = 0;
    if (!nm || !x || !step) {
        st = stv_error_set(err, STV_ERR_NOMEM, "absorber min-max: out of memory");
        goto done;
    }
    gsl_vector_set(x, 0, log(start->stiffness));
    gsl_vector_set(x, 1, log(start->damping));
    gsl_multimin_function F = {objective, 2, &c};
    double best = INFINITY;
    /* A min-max has a kink where two peaks are equal, where a simplex may
     * stall: restart from its best point, smaller, until no restart improves. */
    for (int r = 0; r < runs; r++) {
        gsl_vector_set_all(step, r == 0 ? 0.2 : 0.02);
        if (gsl_multimin_fminimizer_set(nm, &F, x, step)) {
            st = stv_error_set(err, STV_ERR_NUMERIC, "absorber min-max: simplex setup failed");
            goto done;
        }
        for (int it = 0; it < 500; it++) {
            int s = gsl_multimin_fminimizer_iterate(nm);
            if (s == GSL_ENOPROG) break;
            if (s) {
                st = stv_error_set(err, STV_ERR_NUMERIC, "absorber min-max: %s", gsl_strerror(s));
                goto done;
            }
            if (gsl_multimin_test_size(gsl_multimin_fminimizer_size(nm), size) == GSL_SUCCESS)
                break;
        }
        const double y = gsl_multimin_fminimizer_minimum(nm);
        if (y < best) gsl_vector_memcpy(x, gsl_multimin_fminimizer_x(nm));
        const int better = y < best * (1 - 1e-12);
        best = fmin(best, y);
        if (!better && r > 0) break;
    }
    if (!isfinite(best)) {
        st = stv_error_set(err, STV_ERR_NUMERIC, "absorber min-max: no bounded response found");
        goto done;
    }
    out->stiffness = exp(gsl_vector_get(x, 0));
    out->damping = exp(gsl_vector_get(x, 1));
done:
    if (evaluations) *evaluations = c.evaluations;
    gsl_vector_free(x);
    gsl_vector_free(step);
    gsl_multimin_fminimizer_free(nm);
    return st;
}

int stv__absorber_minmax_simplex(const stv_vehicle *v, double force, const stv_absorber *start,
                                 double w1, stv_absorber *out, int *evaluations, stv_error *err)
{
    return simplex(v, force, start, w1, 1e-9, 12, out, evaluations, err);
}

/* ---- The equal-peak optimum ----------------------------------------------
 * At a min-max of two peaks p_a (the lower frequency) and p_b, with
 * q = ln p and x = (u, v) = (ln kA, ln cA):
 *     q_a = q_b,   λ ∇q_a + (1 − λ) ∇q_b = 0 for some λ in (0, 1).
 * For each v the first fixes u = u(v) (Newton on q_a − q_b: the absorber's
 * frequency tilts one peak against the other); along that curve
 * h(v) = q_a(u(v), v) has
 *     h′(v) = (∂u q_a ∂v q_b − ∂v q_a ∂u q_b) / (∂u q_a − ∂u q_b),
 * which is zero exactly where the gradients are opposite. Brent finds that
 * root. Each gradient is the envelope theorem's, at the refined peak:
 * ∂|Y|/∂x = Re(Ȳ ∂Y)/|Y| with ∂Y = −D⁻¹ ∂D Y, ∂D = r rᵀ for kA and iω r rᵀ
 * for cA (r the stretch of stv_model_with_absorber). The simplex located the
 * optimum only as far as the highest peak, flat at its minimum along the
 * curve, can tell: about 1e-8 relative in cA, after ~340 searches. This
 * finds the root of h′ to rounding in 17 on the thesis case. */

typedef struct eq_point {
    double u, v;
    double q[2], g[2][2]; /* ln p and its (∂u, ∂v) for the two highest peaks, a then b */
    double third;         /* the highest other candidate (the band's start included) */
} eq_point;

/* ∇ ln|Y_j| at the peak w of m (with the absorber a as its last coordinate). */
static int peak_log_gradient(const stv_model *m, const stv_absorber *a, double w, double g[2])
{
    const int n = m->n, j = STV_DOF_BOUNCE;
    double complex F[STV_MAX_DOF] = {0}, r[STV_MAX_DOF] = {0}, X[STV_MAX_DOF], z[STV_MAX_DOF];
    for (int i = 0; i < n; i++) F[i] = m->f[i];
    r[0] = -1.0;
    r[1] = a->position;
    r[n - 1] = 1.0;
    if (stv_frf_solve(m, w, F, X) || stv_frf_solve(m, w, r, z)) return -1;
    double complex rx = 0;
    for (int i = 0; i < n; i++) rx += r[i] * X[i];
    const double complex dk = -z[j] * rx, dc = -I * w * z[j] * rx, xj = conj(X[j]);
    const double y2 = creal(X[j]) * creal(X[j]) + cimag(X[j]) * cimag(X[j]);
    if (!(y2 > 0)) return -1;
    g[0] = a->stiffness * creal(xj * dk) / y2;
    g[1] = a->damping * creal(xj * dc) / y2;
    return 0;
}

/* The two highest refined peaks at (u, v) with their gradients; -1 unless the
 * highest of all is one of them. */
static int eq_eval(minmax_ctx *c, double u, double v, eq_point *p)
{
    stv_model m;
    peak_cand k[MAX_CANDS], best;
    int nc;
    c->a.stiffness = exp(u);
    c->a.damping = exp(v);
    c->evaluations++;
    stv_model_with_absorber(&m, c->v, &c->a, c->force);
    if (scan_peaks(&m, c->w1, SEARCH_POINTS, k, &nc, &best) || nc > MAX_CANDS) return -1;
    /* The two highest refined maxima: on the way the band's start (the static
     * deflection) may stand between them, at the optimum it may not. */
    int i1 = -1, i2 = -1;
    for (int i = 0; i < nc; i++) {
        if (!k[i].refined) continue;
        if (i1 < 0 || k[i].amp > k[i1].amp)
            i2 = i1, i1 = i;
        else if (i2 < 0 || k[i].amp > k[i2].amp)
            i2 = i;
    }
    if (i2 < 0 || k[i1].amp < best.amp) return -1;
    const int ia = i1 < i2 ? i1 : i2, ib = i1 < i2 ? i2 : i1;
    p->u = u;
    p->v = v;
    p->third = 0;
    for (int i = 0; i < nc; i++)
        if (i != ia && i != ib) p->third = fmax(p->third, k[i].amp);
    p->q[0] = log(k[ia].amp);
    p->q[1] = log(k[ib].amp);
    if (peak_log_gradient(&m, &c->a, k[ia].w, p->g[0]) ||
        peak_log_gradient(&m, &c->a, k[ib].w, p->g[1]))
        return -1;
    return 0;
}

/* u(v) by Newton on q_a − q_b from the guess u; *p ends at the solution. The
 * step uses ∂u(q_a − q_b), never zero where the peaks tilt. It ends when the
 * next step is at rounding level of u, or (rounding in the peaks) below
 * 1e-13 u and not half the one before: a step left untaken of 1e-14 u was
 * seen to leave the two peaks 3e-14 apart. */
static int eq_solve_u(minmax_ctx *c, double u, double v, eq_point *p)
{
    double prev = INFINITY;
    for (int it = 0; it < 30; it++) {
        if (eq_eval(c, u, v, p)) return -1;
        const double slope = p->g[0][0] - p->g[1][0];
        if (!(fabs(slope) > 0)) return -1;
        const double du = -(p->q[0] - p->q[1]) / slope, scale = fmax(1, fabs(u));
        if (!isfinite(du) || fabs(du) > 0.5) return -1;
        if (fabs(du) <= 2 * DBL_EPSILON * scale ||
            (fabs(du) <= 1e-13 * scale && fabs(du) > 0.5 * prev))
            return 0;
        prev = fabs(du);
        u += du;
    }
    return -1;
}

static double eq_slope(const eq_point *p) /* h'(v) */
{
    const double(*g)[2] = p->g;
    return (g[0][0] * g[1][1] - g[0][1] * g[1][0]) / (g[0][0] - g[1][0]);
}

/* h′ at v, from the last solution (u predicted along the curve). */
typedef struct eq_ctx {
    minmax_ctx *c;
    eq_point last;
    int failed;
} eq_ctx;

static double eq_h1(double v, eq_ctx *e)
{
    const eq_point *l = &e->last;
    const double dudv = -(l->g[0][1] - l->g[1][1]) / (l->g[0][0] - l->g[1][0]);
    eq_point p;
    if (e->failed || eq_solve_u(e->c, l->u + dudv * (v - l->v), v, &p)) {
        e->failed = 1;
        return NAN;
    }
    e->last = p;
    return eq_slope(&p);
}

/* The equal-peak optimum from start; 0 with out set, or -1 (then the simplex
 * searches). It is a local min-max only when the two peaks are the highest,
 * tilt opposite ways in kA, and h′ rises through zero. */
static int minmax_equal_peaks(minmax_ctx *c, const stv_absorber *start, stv_absorber *out)
{
    eq_ctx e = {.c = c};
    double v0 = log(start->damping), v1;
    if (eq_solve_u(c, log(start->stiffness), v0, &e.last)) return -1;
    double h0 = eq_slope(&e.last), h1;
    /* Bracket h′ = 0 walking downhill in steps that double. */
    double step = h0 > 0 ? -0.05 : 0.05;
    for (int k = 0;; k++) {
        if (k == 20) return -1;
        v1 = v0 + step;
        h1 = eq_h1(v1, &e);
        if (!isfinite(h1)) return -1;
        if ((h1 > 0) != (h0 > 0) || h1 == 0) break;
        v0 = v1, h0 = h1, step *= 2;
    }
    /* Brent's zero (as in Numerical Recipes' zbrent) on [lo, hi]. */
    double a = v0, b = v1, fa = h0, fb = h1, cc = a, fc = fa, d = b - a, ee = d;
    for (int it = 0; it < 100; it++) {
        if ((fb > 0) == (fc > 0)) cc = a, fc = fa, d = ee = b - a;
        if (fabs(fc) < fabs(fb)) a = b, b = cc, cc = a, fa = fb, fb = fc, fc = fa;
        const double tol = 2 * DBL_EPSILON * fabs(b) + 1e-15, xm = 0.5 * (cc - b);
        if (fabs(xm) <= tol || fb == 0) break;
        if (fabs(ee) >= tol && fabs(fa) > fabs(fb)) {
            double pp, qq, r, s = fb / fa;
            if (a == cc) {
                pp = 2 * xm * s, qq = 1 - s;
            } else {
                qq = fa / fc, r = fb / fc;
                pp = s * (2 * xm * qq * (qq - r) - (b - a) * (r - 1));
                qq = (qq - 1) * (r - 1) * (s - 1);
            }
            if (pp > 0) qq = -qq;
            pp = fabs(pp);
            if (2 * pp < fmin(3 * xm * qq - fabs(tol * qq), fabs(ee * qq)))
                ee = d, d = pp / qq;
            else
                d = xm, ee = d;
        } else
            d = xm, ee = d;
        a = b, fa = fb;
        b += fabs(d) > tol ? d : (xm > 0 ? tol : -tol);
        fb = eq_h1(b, &e);
        if (!isfinite(fb)) return -1;
    }
    /* The optimum is the last point solved if it is b; else solve there. */
    if (e.last.v != b && !isfinite(eq_h1(b, &e))) return -1;
    const eq_point *p = &e.last;
    const double pa = exp(p->q[0]), pb = exp(p->q[1]);
    /* A local min-max: h′ from − to + (a minimum along the curve), opposite
     * tilts (λ in (0, 1)), and no third peak as high. */
    const double lo = fmin(v0, v1), hi = fmax(v0, v1);
    if (!(b >= lo && b <= hi) || !(p->g[0][0] * p->g[1][0] < 0) ||
        !(p->third < fmin(pa, pb) * (1 - 1e-6)) || !(fabs(p->q[0] - p->q[1]) < 1e-12))
        return -1;
    const int rising = v1 > v0 ? h1 > 0 : h0 > 0;
    if (!rising) return -1;
    *out = c->a;
    out->stiffness = exp(p->u);
    out->damping = exp(p->v);
    return 0;
}

int stv_absorber_minmax(const stv_vehicle *v, double force, const stv_absorber *start, double w1,
                        stv_absorber *out, int *evaluations, stv_error *err)
{
    *out = *start;
    if (!(start->mass > 0) || !(start->stiffness > 0) || !(start->damping > 0) || !(w1 > 0))
        return stv_error_set(err, STV_ERR_INPUT,
                             "absorber min-max: needs mA, kA, cA > 0 to start from and a band");
    minmax_ctx c = {v, *start, force, w1, 0};
    /* Den Hartog's tuning may show one peak only (the body's own damping
     * merges the two): then a coarse simplex first. */
    stv_absorber near = *start;
    int more = 0, rc = minmax_equal_peaks(&c, start, out);
    if (rc && simplex(v, force, start, w1, 1e-3, 1, &near, &more, NULL) == 0)
        rc = minmax_equal_peaks(&c, &near, out);
    if (rc) {
        int full = 0;
        rc = stv__absorber_minmax_simplex(v, force, start, w1, out, &full, err);
        more += full;
    }
    if (evaluations) *evaluations = c.evaluations + more;
    return rc;
}
