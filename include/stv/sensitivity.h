/* sensitivity.h: sensitivity indices θ_i = ∂R/∂x_i, analytic and by central differences. */
#ifndef STV_SENSITIVITY_H
#define STV_SENSITIVITY_H

#include <complex.h>
#include <stddef.h>

#include "stv/error.h"
#include "stv/modal.h"
#include "stv/model.h"

/* The physical parameters x_i of docs/model.md §2 (sensitivity). */
typedef enum stv_param {
    STV_P_MASS,
    STV_P_INERTIA,
    STV_P_A,
    STV_P_B,
    STV_P_KF,
    STV_P_KR,
    STV_P_CF,
    STV_P_CR,
    STV_NPARAMS
} stv_param;

const char *stv_param_key(stv_param p);    /* study-file key, e.g. "front_stiffness" */
const char *stv_param_symbol(stv_param p); /* e.g. "k_F" (figure markup) */
const char *stv_param_unit(stv_param p);   /* e.g. "N/m" */
double stv_param_get(const stv_vehicle *v, stv_param p);
void stv_param_set(stv_vehicle *v, stv_param p, double value);

/* ∂M/∂x, ∂C/∂x, ∂K/∂x of the 2-DOF model, exact (K and C are quadratic in a, b). */
void stv_model_derivative(const stv_vehicle *v, stv_param p, stv_model *d);

/* Derivative of pole s (with displacement eigenvector r) of the quadratic
 * problem (s²M + sC + K) r = 0: ds = −rᵀ(s²M' + sC' + K')r / rᵀ(2sM + C)r.
 * M, C, K are symmetric, so the left eigenvector is r itself (no conjugate). */
double complex stv_pole_derivative(const stv_model *m, const stv_model *dm, double complex s,
                                   const double complex *r);

/* ωn and ζ of each mode of the vehicle without absorber (at most 4 with
 * wheels) and the two peaks: sized so the peaks always fit. */
#define STV_MAX_RESULTS (2 * (STV_MAX_DOF - 1) + 2)
enum { STV_RESULT_WN, STV_RESULT_ZETA, STV_RESULT_PEAK };

typedef struct stv_sens_result {
    char name[48]; /* e.g. "ω_n mode 1" (figure markup) */
    char key[32];  /* e.g. "wn1": JSON/CSV key */
    char unit[16];
    int kind;                     /* STV_RESULT_WN, _ZETA or _PEAK */
    int index;                    /* mode number (0-based) or coordinate */
    double value;                 /* R at nominal */
    double theta[STV_NPARAMS];    /* ∂R/∂x_i, analytic */
    double theta_fd[STV_NPARAMS]; /* central differences */
    double S[STV_NPARAMS];        /* (x_i / R) θ_i */
    double u;                     /* ±sqrt(Σ (θ_i u_i)²) */
} stv_sens_result;

typedef struct stv_sensitivity {
    int nresults;
    stv_sens_result r[STV_MAX_RESULTS];
    double x[STV_NPARAMS];  /* nominal parameter values */
    double ux[STV_NPARAMS]; /* their uncertainties */
} stv_sensitivity;

/* Results R: ωn and ζ of each mode (over-damped modes are skipped), and the
 * highest peak of the bounce and pitch amplitude (located on `grid`,
 * refined). `uncertainty` is the relative u_i of every parameter. */
int stv_sensitivity_compute(const stv_vehicle *v, double force, const double *grid, size_t npts,
                            double uncertainty, stv_sensitivity *out, stv_error *err);

/* The results R of `nominal` (same order) evaluated for another vehicle v:
 * ωn and ζ of the same mode number, the highest finite peak of the same
 * coordinate located on a uniform grid over [0, grid[npts−1]] of npts points
 * merged with v's own pole frequencies, and refined. A result v does not have (a mode
 * turned over-damped, no finite peak) is NaN. Figures 40 and 41 sweep with it. */
void stv_sensitivity_evaluate(const stv_sensitivity *nominal, const stv_vehicle *v, double force,
                              const double *grid, size_t npts, double *values);

#endif
