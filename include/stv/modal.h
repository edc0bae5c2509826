/* modal.h: poles, damping, eigenvectors and mode shapes of a stv_model. */
#ifndef STV_MODAL_H
#define STV_MODAL_H

#include <complex.h>

#include "stv/error.h"
#include "stv/model.h"

/* Flags describing what kind of system this is (any combination). */
enum {
    STV_MODAL_UNSTABLE = 1 << 0,   /* a pole with Re s > 0 */
    STV_MODAL_RIGID = 1 << 1,      /* a zero pole (rigid-body mode) */
    STV_MODAL_OVERDAMPED = 1 << 2, /* a real non-zero pole */
    STV_MODAL_REPEATED = 1 << 3,   /* two poles coincide: V is (nearly) singular */
    STV_MODAL_UNDAMPED = 1 << 4,   /* a pole on the imaginary axis: unbounded peak */
};

/* One pole with the columns MATLAB's damp prints and more. */
typedef struct stv_pole {
    double complex s;     /* rad/s */
    double wn;            /* |s|, rad/s */
    double zeta;          /* −Re s / |s|; NaN for s = 0 */
    double wd;            /* |Im s|, rad/s */
    double tau;           /* 1 / |Re s|, s; inf when Re s = 0 */
    double complex shape; /* r_y / r_θ, m/rad (normalization-free); inf if r_θ = 0 */
    stv_dof_kind kind;    /* the coordinate holding most of the mode's kinetic energy
                             (M_jj |r_j|²): bounce, pitch, a wheel (wheel hop), absorber */
} stv_pole;

typedef struct stv_modal {
    int n;                        /* coordinates */
    int npoles;                   /* 2n */
    stv_pole pole[STV_MAX_STATE]; /* sorted by |s|, Im > 0 first */
    /* Eigenvectors of the first-order form, components (x, ẋ) = (r, s r),
     * scaled as LAPACK scales generalized eigenvectors (largest component
     * has |Re| + |Im| = 1) with that component's phase made real positive,
     * so the result is deterministic. v[j] belongs to pole[j]. */
    double complex v[STV_MAX_STATE][STV_MAX_STATE];
    int nmodes;                      /* poles with Im s > 0 */
    int mode_pole[STV_MAX_STATE];    /* mode k -> index into pole[] */
    double undamped_wn[STV_MAX_DOF]; /* from K r = ω² M r, ascending; NaN if ω² < 0 */
    unsigned flags;                  /* STV_MODAL_* */
} stv_modal;

/* Poles from A = [[0, I], [−M⁻¹K, −M⁻¹C]] with GSL's nonsymmetric solver. */
int stv_modal_analyze(const stv_model *m, stv_modal *out, stv_error *err);

/* The 2n poles alone (no vectors, no order), parts under 1e-9 max |s| set
 * to zero as stv_modal_analyze does; *unstable = 1 when one has Re s > 0.
 * For searches that only place grid points at the poles: a quarter of the
 * cost. Returns 0 or STV_ERR_*. */
int stv_modal_poles(const stv_model *m, double complex *s, int *unstable);

/* "bounce", "pitch", "front wheel hop", "rear wheel hop", "absorber". */
const char *stv_mode_kind_name(stv_dof_kind kind);

/* Pole of mode k (0-based), or NULL when the system has fewer modes. */
const stv_pole *stv_modal_mode(const stv_modal *md, int k);

#endif
