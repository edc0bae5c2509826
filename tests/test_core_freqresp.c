/* test_core_freqresp.c: complex vs block solve, peaks, phase, the absorber's cancellation. */
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_rng.h>

#include "check.h"
#include "core/clu.h"
#include "core/small_solve.h"
#include "stv/freqresp.h"
#include "stv/modal.h"

static stv_model thesis_model(void)
{
    stv_vehicle v = stv_vehicle_thesis();
    stv_model m;
    stv_model_vehicle(&m, &v, 10);
    return m;
}

static void complex_solve_should_equal_the_thesis_block_system(void)
{
    stv_model m = thesis_model();
    for (double w = 0.05; w < 10; w += 0.137) {
        double complex F[2] = {10, 0}, X[2];
        double h[2] = {0, 0}, g[2] = {10, 0}, p[2], q[2];
        CHECK(stv_frf_solve(&m, w, F, X) == 0);
        CHECK(stv_frf_solve_block(&m, w, h, g, p, q) == 0);
        for (int j = 0; j < 2; j++) {
            /* Forcing f sin ωt = Im(f e^{iωt}) gives x = Im X cos ωt + Re X sin ωt. */
            CHECK_NEAR(p[j], cimag(X[j]), 1e-12 * cabs(X[j]));
            CHECK_NEAR(q[j], creal(X[j]), 1e-12 * cabs(X[j]));
        }
    }
}

static void complex_solution_should_satisfy_the_dynamic_equation(void)
{
    stv_model m = thesis_model();
    double w = 2.3;
    double complex F[2] = {10, 0}, X[2];
    CHECK(stv_frf_solve(&m, w, F, X) == 0);
    for (int i = 0; i < 2; i++) {
        double complex r = -F[i];
        for (int j = 0; j < 2; j++) r += (m.K[i][j] - w * w * m.M[i][j] + I * w * m.C[i][j]) * X[j];
        CHECK_NEAR(cabs(r), 0, 1e-12 * 10);
    }
}

static stv_frf compute(const stv_model *m, double wmax, size_t points)
{
    stv_modal md;
    stv_modal_analyze(m, &md, NULL);
    double *grid;
    size_t n;
    stv_frf f;
    CHECK(stv_frf_modal_grid(&md, wmax, points, &grid, &n, NULL) == 0);
    CHECK(stv_frf_compute(m, grid, n, &f, NULL) == 0);
    free(grid);
    return f;
}

static void peaks_should_be_refined_independently_of_the_grid(void)
{
    stv_model m = thesis_model();
    stv_frf a = compute(&m, 8.3, 401), b = compute(&m, 9.1, 2001);
    for (int j = 0; j < 2; j++) {
        CHECK(a.npeaks[j] == b.npeaks[j] && a.npeaks[j] >= 1);
        for (int k = 0; k < a.npeaks[j] && k < b.npeaks[j]; k++) {
            CHECK_REL(a.peaks[j][k].omega, b.peaks[j][k].omega, 1e-13);
            /* A maximum: the amplitude 1e-6 away on either side is lower. */
            double w = a.peaks[j][k].omega, amp = a.peaks[j][k].amplitude;
            CHECK(stv_frf_amplitude(&m, j, w * (1 + 1e-6)) <= amp);
            CHECK(stv_frf_amplitude(&m, j, w * (1 - 1e-6)) <= amp);
        }
    }
    stv_frf_free(&a);
    stv_frf_free(&b);
}

static void phase_should_start_in_phase_and_be_continuous(void)
{
    stv_model m = thesis_model();
    stv_frf f = compute(&m, 8.3, 2001);
    /* Quasi-static bounce follows the force: phase 0 at ω = 0; every curve
     * starts in (−180°, 180°] (a negative static pitch is +180°, not −180°). */
    CHECK_NEAR(f.phase_deg[0][0], 0, 1e-9);
    for (int j = 0; j < 2; j++) CHECK(f.phase_deg[j][0] > -180 && f.phase_deg[j][0] <= 180);
    for (int j = 0; j < 2; j++)
        for (size_t k = 1; k < f.points; k++)
            CHECK(fabs(f.phase_deg[j][k] - f.phase_deg[j][k - 1]) < 90);
    /* Far above both modes the bounce lags by 180°. */
    CHECK_NEAR(f.phase_deg[0][f.points - 1], -180, 5);
    stv_frf_free(&f);
}

static void undamped_absorber_should_cancel_the_primary_at_its_tuning(void)
{
    stv_vehicle v = stv_vehicle_thesis();
    stv_model m, bare;
    stv_model_vehicle(&bare, &v, 10);
    const double w = 2.0481;
    stv_absorber ab = {.mass = 57, .stiffness = stv_absorber_tuned_stiffness(57, w)};
    stv_model_with_absorber(&m, &v, &ab, 10);
    double untuned = stv_frf_amplitude(&bare, 0, w);
    CHECK(stv_frf_amplitude(&m, 0, w) < 1e-9 * untuned);
    CHECK(stv_frf_amplitude(&m, 1, w) < 1e-9 * stv_frf_amplitude(&bare, 1, w));
    /* The absorber then carries the whole force: kA |xA| = F0. */
    CHECK_REL(stv_frf_amplitude(&m, 2, w) * ab.stiffness, 10.0, 1e-9);
}

static void zero_damping_should_give_an_unbounded_peak(void)
{
    stv_vehicle v = stv_vehicle_thesis();
    v.front_damping = v.rear_damping = 0;
    stv_model m;
    stv_model_vehicle(&m, &v, 10);
    stv_frf f = compute(&m, 8.3, 401);
    CHECK(f.npeaks[0] >= 1 && isinf(f.peaks[0][0].amplitude));
    stv_frf_free(&f);
}

/* core/clu.c against GSL's complex LU (an independent implementation) on
 * random systems of every size up to the largest state, with the residual
 * checked too; a rank-deficient matrix is refused. */
static void small_complex_lu_should_agree_with_gsl_and_refuse_singular(void)
{
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    for (int n = 1; n <= STV_MAX_STATE; n++)
        for (int trial = 0; trial < 20; trial++) {
            stv_clu lu = {.n = n};
            double g[2 * STV_MAX_STATE * STV_MAX_STATE], gb[2 * STV_MAX_STATE],
                gx[2 * STV_MAX_STATE];
            double complex A[STV_MAX_STATE][STV_MAX_STATE], b[STV_MAX_STATE], x[STV_MAX_STATE];
            for (int i = 0; i < n; i++) {
                for (int j = 0; j < n; j++) {
                    A[i][j] = (gsl_rng_uniform(r) - 0.5) + I * (gsl_rng_uniform(r) - 0.5);
                    lu.re[i][j] = g[2 * (i * n + j)] = creal(A[i][j]);
                    lu.im[i][j] = g[2 * (i * n + j) + 1] = cimag(A[i][j]);
                }
                b[i] = gsl_rng_uniform(r) + I * gsl_rng_uniform(r);
                gb[2 * i] = creal(b[i]), gb[2 * i + 1] = cimag(b[i]);
            }
            CHECK(stv__clu_factor(&lu, 0) == 0);
            stv__clu_solve(&lu, b, x);
            gsl_matrix_complex_view Av = gsl_matrix_complex_view_array(g, (size_t)n, (size_t)n);
            gsl_vector_complex_view bv = gsl_vector_complex_view_array(gb, (size_t)n);
            gsl_vector_complex_view xv = gsl_vector_complex_view_array(gx, (size_t)n);
            size_t pd[STV_MAX_STATE];
            gsl_permutation perm = {(size_t)n, pd};
            int signum;
            gsl_linalg_complex_LU_decomp(&Av.matrix, &perm, &signum);
            gsl_linalg_complex_LU_solve(&Av.matrix, &perm, &bv.vector, &xv.vector);
            double xmax = 0, dmax = 0, rmax = 0;
            for (int i = 0; i < n; i++) {
                double complex res = -b[i];
                for (int j = 0; j < n; j++) res += A[i][j] * x[j];
                rmax = fmax(rmax, cabs(res));
                xmax = fmax(xmax, cabs(x[i]));
                dmax = fmax(dmax, cabs(x[i] - (gx[2 * i] + I * gx[2 * i + 1])));
            }
            CHECK_MSG(dmax <= 1e-10 * xmax, "n %d: |x - x_gsl| %g of %g", n, dmax, xmax);
            CHECK_MSG(rmax <= 1e-12 * (1 + xmax) * n, "n %d: residual %g", n, rmax);
        }
    /* Row 3 = row 1 + row 2: singular, refused at the tolerance the FRF uses. */
    stv_clu lu = {.n = 3};
    const double v[3][3] = {{1, 2, 3}, {4, 5, 6.5}, {5, 7, 9.5}};
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) lu.re[i][j] = v[i][j], lu.im[i][j] = 0.5 * v[i][j];
    CHECK(stv__clu_factor(&lu, 64 * 2.220446049250313e-16 * 10) != 0);
    gsl_rng_free(r);
}

/* core/small_solve.c (Cramer's rule) against core/clu.c (LU with pivoting)
 * on random 2×2 and 3×3 systems, a general right-hand side and the study's
 * (a force on the first coordinate alone), at every distance from singular
 * down to rank-deficient: where Cramer's rule answers, it agrees with LU to
 * cond(D) ε; where D is near singular it declines, and LU (which then
 * decides) still answers, or refuses only the rank-deficient. */
static void cramer_should_agree_with_lu_and_decline_near_singular(void)
{
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    int solved = 0, declined = 0;
    for (int n = 2; n <= 3; n++)
        for (int trial = 0; trial < 4000; trial++) {
            stv_clu lu = {.n = n};
            double complex A[3][3], b[3], x[3], xl[3];
            /* A rank-one nudge of size eps from a singular matrix (row n−1 a
             * mix of the others), eps from 1 down to 0. */
            const double eps = trial % 10 == 9 ? 0 : pow(10, -(double)(trial % 10) * 2);
            double scale = 0;
            for (int i = 0; i < n; i++)
                for (int j = 0; j < n; j++)
                    A[i][j] = (gsl_rng_uniform(r) - 0.5) + I * (gsl_rng_uniform(r) - 0.5);
            const double complex mix = gsl_rng_uniform(r) + I * gsl_rng_uniform(r);
            for (int j = 0; j < n; j++)
                A[n - 1][j] = mix * A[0][j] + (n == 3 ? A[1][j] : 0) +
                              eps * ((gsl_rng_uniform(r) - 0.5) + I * (gsl_rng_uniform(r) - 0.5));
            for (int i = 0; i < n; i++) {
                for (int j = 0; j < n; j++) {
                    lu.re[i][j] = creal(A[i][j]), lu.im[i][j] = cimag(A[i][j]);
                    scale = fmax(scale, fabs(creal(A[i][j])) + fabs(cimag(A[i][j])));
                }
                b[i] = trial % 2 && i > 0 ? 0 : gsl_rng_uniform(r) - 0.5 + I * gsl_rng_uniform(r);
            }
            const double scale_mult = pow(10, (double)(trial % 7) * 3 - 9); /* units */
            for (int i = 0; i < n; i++)
                for (int j = 0; j < n; j++) lu.re[i][j] *= scale_mult, lu.im[i][j] *= scale_mult;
            scale *= scale_mult;
            const int cramer = stv__small_solve(&lu, scale, b, x) == 0;
            const int lu_rc = stv__clu_factor(&lu, 64 * 2.220446049250313e-16 * scale);
            if (!cramer) {
                declined++;
                /* Declined only near singular: |det| ≤ 1e-8 scaleⁿ needs eps
                 * small (a random matrix is that close ~never by chance). */
                CHECK_MSG(eps <= 1e-6, "n %d eps %g: declined", n, eps);
                continue;
            }
            solved++;
            CHECK_MSG(lu_rc == 0, "n %d eps %g: Cramer answered where LU refuses", n, eps);
            if (lu_rc) continue;
            stv__clu_solve(&lu, b, xl);
            /* cond(D) is about 1/eps here; both errors are cond ε |x|. */
            double xmax = 0, dmax = 0;
            for (int i = 0; i < n; i++) {
                xmax = fmax(xmax, cabs(xl[i]));
                dmax = fmax(dmax, cabs(x[i] - xl[i]));
            }
            CHECK_MSG(dmax <= 1e-13 / fmax(eps, 1e-8) * xmax, "n %d eps %g: |x - x_lu| %g of %g", n,
                      eps, dmax, xmax);
        }
    fprintf(stderr, "  %d solved by Cramer's rule, %d declined to LU\n", solved, declined);
    /* Six of the ten distances are within 1e-6 of singular. */
    CHECK(solved > 2800 && declined > 4000);
    /* Sizes other than 2 and 3 are LU's. */
    stv_clu one = {.n = 1};
    one.re[0][0] = 2;
    double complex b1 = 1, x1 = 7;
    CHECK(stv__small_solve(&one, 2, &b1, &x1) != 0 && x1 == 7);
    gsl_rng_free(r);
}

/* The curves (Cramer's rule) against stv_frf_solve (LU) point by point on
 * the thesis vehicle, with and without the absorber and on the 4-DOF model;
 * at an undamped resonance both say unbounded. */
static void curves_should_equal_lu_solves(void)
{
    stv_vehicle v = stv_vehicle_thesis();
    stv_absorber ab = {.mass = 57, .stiffness = 57 * 2.0481 * 2.0481, .damping = 20};
    stv_vehicle wheels = v;
    wheels.front_unsprung_mass = wheels.rear_unsprung_mass = 20;
    wheels.front_tyre_stiffness = wheels.rear_tyre_stiffness = 1e5;
    stv_model ms[4];
    stv_model_vehicle(&ms[0], &v, 10);
    stv_model_with_absorber(&ms[1], &v, &ab, 10);
    stv_model_vehicle(&ms[2], &wheels, 10);
    ms[3] = ms[0];
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++) ms[3].C[i][j] = 0; /* undamped */
    stv_modal md;
    CHECK(stv_modal_analyze(&ms[3], &md, NULL) == 0);
    double grid[402];
    for (int k = 0; k < 401; k++) grid[k] = 9.0 * k / 400;
    grid[401] = md.undamped_wn[0]; /* on the resonance: singular */
    for (int c = 0; c < 4; c++) {
        stv_frf f;
        CHECK(stv_frf_compute(&ms[c], grid, c == 3 ? 402 : 401, &f, NULL) == 0);
        double worst = 0;
        for (size_t k = 0; k < f.points; k++) {
            double complex F[STV_MAX_DOF], X[STV_MAX_DOF];
            for (int i = 0; i < ms[c].n; i++) F[i] = ms[c].f[i];
            const int rc = stv_frf_solve(&ms[c], grid[k], F, X);
            for (int j = 0; j < ms[c].n; j++) {
                if (rc) {
                    CHECK_MSG(isinf(f.amp[j][k]), "model %d: finite at a singular point", c);
                    continue;
                }
                worst = fmax(worst, fabs(f.amp[j][k] - cabs(X[j])) / cabs(X[j]));
                CHECK_NEAR(f.phase_deg[j][k],
                           carg(X[j]) * 180 / M_PI +
                               360 * round((f.phase_deg[j][k] - carg(X[j]) * 180 / M_PI) / 360),
                           1e-9);
            }
        }
        fprintf(stderr, "  model %d (n = %d): amplitude within %.3g of LU's\n", c, ms[c].n, worst);
        CHECK(worst < 1e-12);
        stv_frf_free(&f);
    }
}

int main(void)
{
    stv_gsl_quiet();
    RUN(small_complex_lu_should_agree_with_gsl_and_refuse_singular);
    RUN(cramer_should_agree_with_lu_and_decline_near_singular);
    RUN(curves_should_equal_lu_solves);
    RUN(complex_solve_should_equal_the_thesis_block_system);
    RUN(complex_solution_should_satisfy_the_dynamic_equation);
    RUN(peaks_should_be_refined_independently_of_the_grid);
    RUN(phase_should_start_in_phase_and_be_continuous);
    RUN(undamped_absorber_should_cancel_the_primary_at_its_tuning);
    RUN(zero_damping_should_give_an_unbounded_peak);
    return check_finish();
}
