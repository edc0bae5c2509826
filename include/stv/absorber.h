/* absorber.h: the damped vibration absorber (tuned mass damper): Den Hartog's optimum, its
 * amplitude curves, a numerical min-max tuning, and tuning on the vehicle. */
#ifndef STV_ABSORBER_H
#define STV_ABSORBER_H

#include <stddef.h>

#include "stv/error.h"
#include "stv/model.h"

/* ---- Single-mass primary with absorber (Den Hartog, Mechanical Vibrations,
 * 4th ed., §3.3) -------------------------------------------------------------
 * Primary m on k (undamped), force F0 sin ωt; absorber mA = μ m on kA, cA.
 * Dimensionless, all referred to the PRIMARY natural frequency ωp = √(k/m):
 *     g = ω / ωp                 forcing frequency ratio
 *     f = ωa / ωp, ωa = √(kA/mA)  tuning (frequency) ratio
 *     ζ = cA / (2 mA ωp)         Den Hartog's c/c_c with c_c = 2 mA Ωn, Ωn the
 *                                primary's frequency (not the absorber's own)
 * so cA = 2 ζ mA ωp and kA = mA (f ωp)². Amplitude ratio |X/x_st|, x_st = F0/k:
 *     |X/x_st|² = ((2ζg)² + (g² − f²)²) /
 *                 ((2ζg)² (g² − 1 + μg²)² + (μ f² g² − (g² − 1)(g² − f²))²)
 * Den Hartog's optimum: f = 1/(1+μ), ζ = √(3μ / (8 (1+μ)³)), equal peaks of
 * height √(1 + 2/μ) at the fixed points g² = (1 ∓ √(μ/(2+μ))) / (1+μ). */

void stv_den_hartog_optimum(double mu, double *f, double *zeta);
double stv_den_hartog_peak(double mu); /* √(1 + 2/μ) */

/* |X/x_st| at g. mu = 0: the primary alone, 1/|1 − g²|. zeta = INFINITY:
 * absorber locked to the primary, 1/|1 − (1+μ)g²|. */
double stv_tmd_amplitude_ratio(double mu, double f, double zeta, double g);

/* The same on an array of g (for STUDY figure 3: no absorber mu = 0,
 * undamped absorber zeta = 0, TMDs of several ζ including the optimum). */
void stv_tmd_curve(double mu, double f, double zeta, const double *g, size_t n, double *amp);

/* Numerical min over (f, ζ) of max over g of |X/x_st| (GSL nmsimplex2 in
 * (f, ln ζ); inner maxima located on a grid and refined with Brent). */
typedef struct stv_tmd_minmax {
    double f, zeta;   /* optimum tuning */
    double peak;      /* min-max amplitude ratio */
    double g_peak[2]; /* where the two (equal) peaks are */
    int starts_used;  /* simplex restarts until no further improvement */
} stv_tmd_minmax;

int stv_tmd_minmax_search(double mu, stv_tmd_minmax *out, stv_error *err);

/* Max over g in [g0, g1] of |X/x_st| for given tuning, with its location. */
int stv_tmd_peak(double mu, double f, double zeta, double g0, double g1, double *peak, double *g_at,
                 stv_error *err);

/* ---- On the vehicle ---------------------------------------------------------
 * Modal reduction (our choice): the first UNDAMPED mode φ of the 2-DOF body
 * (K φ = ω1² M φ) seen at the absorber's attachment point e, where the frame
 * moves u = φ_y − e φ_θ, is an equivalent single mass
 *     m1 = φᵀ M φ / u²,   k1 = ω1² m1
 * (same kinetic energy for the same attachment-point motion). Den Hartog's
 * rule is then applied with μ = mA / m1 and ωp = ω1: kA = mA (f ω1)²,
 * cA = 2 ζ mA ω1. The body's own damping and the second mode are ignored in
 * the tuning (not in the responses computed below). */
typedef struct stv_absorber_tuning {
    double omega1;         /* first undamped natural frequency of the body, rad/s */
    double shape[2];       /* φ = (φ_y, φ_θ), normalized φᵀMφ = 1 */
    double modal_mass;     /* m1, kg */
    double mu;             /* mA / m1 */
    double f, zeta;        /* Den Hartog tuning for that μ */
    stv_absorber absorber; /* mA, kA, cA, e ready for stv_model_with_absorber */
} stv_absorber_tuning;

/* mass = mA (kg, > 0), position = e (m forward of the CG). STV_ERR_NUMERIC if
 * the attachment point is a node of the first mode (u ≈ 0). */
int stv_absorber_tune_den_hartog(const stv_vehicle *v, double mass, double position,
                                 stv_absorber_tuning *out, stv_error *err);

/* Bounce amplitude |Y(ω)| of the vehicle (absorber NULL or mass 0: none) under
 * a vertical force F0 at the CG, over the band [w0, w1] rad/s: */
typedef struct stv_band_stats {
    double peak;       /* max |Y| over the band, m (a root of d|Y|²/dω, or an end) */
    double peak_omega; /* rad/s */
    double rms;        /* √( ∫ |Y|² dω / (w1 − w0) ): band-averaged mean square
                        * (Simpson on the uniform grid), i.e. the RMS response
                        * to a force with a flat spectrum over the band */
} stv_band_stats;

/* amp (may be NULL) receives |Y| on the grid of `points` equal steps
 * (made odd) over [w0, w1]; omega likewise (may be NULL). */
int stv_absorber_band(const stv_vehicle *v, const stv_absorber *a, double force, double w0,
                      double w1, size_t points, stv_band_stats *out, double *omega, double *amp,
                      stv_error *err);

/* The highest bounce peak |Y| over [0, w1] of the vehicle with absorber a
 * under F0 at the CG: every maximum of a grid of `points` carrying the poles,
 * refined as a root of d|Y|²/dω (the ends count too); *at (may be NULL) its
 * ω. INFINITY if the system is unstable or a grid point hits an undamped
 * resonance. */
double stv_absorber_highest_peak(const stv_vehicle *v, const stv_absorber *a, double force,
                                 double w1, size_t points, double *at);

/* The damper that minimises that highest peak over (kA, cA), mA and e held,
 * from `start` (Den Hartog's tuning): the point where two peaks are equal and
 * their gradients opposite, found as a root (docs/peaks-and-absorber.md §3);
 * where the optimum is not of that kind, GSL nmsimplex2 in (ln kA, ln cA),
 * restarted until a restart no longer improves. On the vehicle the body's
 * damping and its second mode, which Den Hartog's single-mass rule ignores,
 * both move the optimum. *evaluations (may be NULL) counts the peak searches. */
int stv_absorber_minmax(const stv_vehicle *v, double force, const stv_absorber *start, double w1,
                        stv_absorber *out, int *evaluations, stv_error *err);

/* The thesis's undamped absorber (kA = mA ω_exc², cA = 0) against the
 * Den Hartog-tuned damper of the same mass and position, the numerical
 * min-max damper, and no absorber. Curves on a common grid, owned by the
 * struct. */
typedef struct stv_absorber_comparison {
    stv_absorber_tuning tuned;
    stv_absorber undamped; /* the thesis's */
    stv_absorber optimum;  /* min-max of the highest bounce peak, from Den Hartog */
    int optimum_evaluations;
    stv_band_stats none_stats, undamped_stats, tuned_stats, optimum_stats;
    size_t points;
    double *omega;                               /* rad/s */
    double *amp_none, *amp_undamped, *amp_tuned; /* |Y|, m */
    double *amp_optimum;                         /* |Y|, m */
} stv_absorber_comparison;

/* mass = mA, position = e, omega_exc = the thesis's tuning frequency. */
int stv_absorber_compare(const stv_vehicle *v, double force, double mass, double position,
                         double omega_exc, double w0, double w1, size_t points,
                         stv_absorber_comparison *out, stv_error *err);
void stv_absorber_comparison_free(stv_absorber_comparison *c); /* NULL/zeroed: no-op */

#endif
