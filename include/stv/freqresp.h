/* freqresp.h: steady-state harmonic response, amplitude, phase and peaks. */
#ifndef STV_FREQRESP_H
#define STV_FREQRESP_H

#include <complex.h>
#include <stddef.h>

#include "stv/error.h"
#include "stv/modal.h"
#include "stv/model.h"

/* Complex amplitude X = (K − ω²M + iωC)⁻¹ F for a forcing F e^{iωt}.
 * Returns 0, or STV_ERR_NUMERIC when the dynamic stiffness is singular
 * (an undamped resonance, or ω = 0 with a rigid-body mode). */
int stv_frf_solve(const stv_model *m, double omega, const double complex *F, double complex *X);

/* The thesis's real block system [[K−ω²M, ωC], [−ωC, K−ω²M]] (p; q) = (h; g)
 * for a forcing h cos ωt + g sin ωt; steady state x = p cos ωt + q sin ωt. */
int stv_frf_solve_block(const stv_model *m, double omega, const double *h, const double *g,
                        double *p, double *q);

#define STV_MAX_PEAKS 8

typedef struct stv_peak {
    double omega;     /* rad/s, a root of d|X|²/dω to rounding (1e-12 relative or better) */
    double amplitude; /* |X| at the peak; inf for an undamped resonance */
} stv_peak;

/* Response of every coordinate to the model's force vector m->f sin ωt,
 * on a frequency grid (rad/s, ascending). Phase φ so that
 * x_j = |X_j| sin(ωt + φ_j), degrees, unwrapped along the grid from a start
 * in (−180°, 180°]. Arrays are owned by the struct. */
typedef struct stv_frf {
    int n; /* coordinates */
    size_t points;
    double *omega;                  /* [points] */
    double *amp[STV_MAX_DOF];       /* [points] per coordinate */
    double *phase_deg[STV_MAX_DOF]; /* [points] per coordinate */
    int npeaks[STV_MAX_DOF];
    stv_peak peaks[STV_MAX_DOF][STV_MAX_PEAKS]; /* ascending in frequency */
} stv_frf;

/* A grid of `points` equal steps over [0, wmax] merged with the given extra
 * frequencies (each |s| and ωd of the poles, as Octave's control package
 * does) so sharp peaks are sampled near their tops. *out is malloc'd. */
int stv_frf_grid(double wmax, size_t points, const double *extra, size_t nextra, double **out,
                 size_t *n_out, stv_error *err);

/* stv_frf_grid carrying the poles of md: each |s| and ωd. */
int stv_frf_modal_grid(const stv_modal *md, double wmax, size_t points, double **out, size_t *n_out,
                       stv_error *err);

int stv_frf_compute(const stv_model *m, const double *omega, size_t points, stv_frf *out,
                    stv_error *err);
/* The same amplitudes and peaks without the phases (phase_deg NULL): for
 * searches that read only the peaks, a third cheaper. */
int stv_frf_compute_peaks(const stv_model *m, const double *omega, size_t points, stv_frf *out,
                          stv_error *err);

/* The highest finite peak of coordinate j, or NULL (none, or all unbounded). */
const stv_peak *stv_frf_highest_peak(const stv_frf *f, int j);
/* dst = a deep copy of src (its arrays malloc'd); 0 or STV_ERR_NOMEM (dst
 * then empty). */
int stv_frf_copy(stv_frf *dst, const stv_frf *src);
void stv_frf_free(stv_frf *f);

/* g = |X_j|² and its first two ω-derivatives at ω for the model's force
 * vector, from X' = −D⁻¹D′X and X'' = −D⁻¹(D″X + 2D′X'), D = K − ω²M + iωC
 * (one factorisation, three solves). STV_ERR_NUMERIC if D is singular. */
int stv_frf_amp2_derivatives(const stv_model *m, int j, double omega, double g[3]);

/* Refines a maximum of |X_j(ω)| in [lo, hi] near `guess` (a grid maximum) as
 * the root of d|X_j|²/dω: Newton on the analytic derivatives, kept inside a
 * sign-change bracket and bisecting when a step would leave it. A root of the
 * derivative is located to rounding (~1e-15 relative), where maximising |X|
 * itself only reaches ~√ε because |X| is flat at its top. Returns
 * STV_ERR_NUMERIC with *omega = guess if [lo, hi] brackets no maximum. */
int stv_frf_refine_peak(const stv_model *m, int j, double lo, double guess, double hi,
                        double *omega);

/* Amplitude |X_j(ω)| of coordinate j for the model's force vector. */
double stv_frf_amplitude(const stv_model *m, int j, double omega);

/* The same to ~1e-16 relative (one step of iterative refinement with the
 * residual in long double), for the peaks: near a resonance the plain solve
 * loses ~ε × cond(D), about 1e-14. */
double stv_frf_peak_amplitude(const stv_model *m, int j, double omega);

#endif
