/* absorber_minmax.c: the damper (kA, cA) that minimises the highest primary bounce peak of the
 * vehicle itself, its damping and both body modes included, searched from Den Hartog's tuning. */
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multimin.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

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

double stv_absorber_highest_peak(const stv_vehicle *v, const stv_absorber *a, double force,
                                 double w1, size_t points, double *at)
{
    stv_model m;
    double complex s[STV_MAX_STATE];
    int unstable;
    stv_model_with_absorber(&m, v, a, force);
    /* (An undamped mode the force does not reach is no obstacle: only a
     * singular solve on the grid, an unbounded peak, is.) The grid carries
     * each pole's |s| and ωd, as stv_frf_modal_grid's does. */
    if (stv_modal_poles(&m, s, &unstable) || unstable) return INFINITY;
    double extra[2 * STV_MAX_STATE], *g;
    size_t n, ne = 0;
    for (int k = 0; k < 2 * m.n; k++) {
        extra[ne++] = cabs(s[k]);
        extra[ne++] = fabs(cimag(s[k]));
    }
    if (stv_frf_grid(w1, points, extra, ne, &g, &n, NULL)) return NAN;
    const int j = STV_DOF_BOUNCE;
    double best = grid_amplitude(&m, j, g[0]), a0 = best, a1 = grid_amplitude(&m, j, g[1]);
    double where = g[0];
    for (size_t i = 2; i <= n; i++) {
        const double a2 = i < n ? grid_amplitude(&m, j, g[i]) : -INFINITY;
        if (a1 > a0 && a1 >= a2) {
            double wp = g[i - 1], ap = a1;
            if (i < n && !stv_frf_refine_peak(&m, j, g[i - 2], g[i - 1], g[i], &wp))
                ap = stv_frf_peak_amplitude(&m, j, wp);
            if (!(ap >= a1)) {
                ap = a1;
                wp = g[i - 1];
            }
            if (ap > best) {
                best = ap;
                where = wp;
            }
        }
        a0 = a1;
        a1 = a2;
    }
    free(g);
    if (at) *at = where;
    return best;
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

int stv_absorber_minmax(const stv_vehicle *v, double force, const stv_absorber *start, double w1,
                        stv_absorber *out, int *evaluations, stv_error *err)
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
    for (int r = 0; r < 12; r++) {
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
            if (gsl_multimin_test_size(gsl_multimin_fminimizer_size(nm), 1e-9) == GSL_SUCCESS)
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
