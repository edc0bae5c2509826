/* sensitivity.c: eigenvalue and peak-amplitude derivatives, checked by central differences. */
#include "stv/sensitivity.h"

#include <math.h>
#include <stdlib.h>
#include <stdio.h>
#include <string.h>

#include "stv/freqresp.h"

static const struct {
    const char *key, *symbol, *unit;
} params[STV_NPARAMS] = {
    [STV_P_MASS] = {"mass", "m", "kg"},
    [STV_P_INERTIA] = {"pitch_inertia", "I", "kg m²"},
    [STV_P_A] = {"cg_to_front", "a", "m"},
    [STV_P_B] = {"cg_to_rear", "b", "m"},
    [STV_P_KF] = {"front_stiffness", "k_F", "N/m"},
    [STV_P_KR] = {"rear_stiffness", "k_R", "N/m"},
    [STV_P_CF] = {"front_damping", "c_F", "N s/m"},
    [STV_P_CR] = {"rear_damping", "c_R", "N s/m"},
};

const char *stv_param_key(stv_param p)
{
    return params[p].key;
}
const char *stv_param_symbol(stv_param p)
{
    return params[p].symbol;
}
const char *stv_param_unit(stv_param p)
{
    return params[p].unit;
}

static double *param_field(stv_vehicle *v, stv_param p)
{
    switch (p) {
    case STV_P_MASS:
        return &v->mass;
    case STV_P_INERTIA:
        return &v->pitch_inertia;
    case STV_P_A:
        return &v->cg_to_front;
    case STV_P_B:
        return &v->cg_to_rear;
    case STV_P_KF:
        return &v->front_stiffness;
    case STV_P_KR:
        return &v->rear_stiffness;
    case STV_P_CF:
        return &v->front_damping;
    default:
        return &v->rear_damping;
    }
}

double stv_param_get(const stv_vehicle *v, stv_param p)
{
    return *param_field((stv_vehicle *)v, p);
}

void stv_param_set(stv_vehicle *v, stv_param p, double value)
{
    *param_field(v, p) = value;
}

void stv_model_derivative(const stv_vehicle *v, stv_param p, stv_model *d)
{
    memset(d, 0, sizeof *d);
    d->n = 2;
    const double a = v->cg_to_front, b = v->cg_to_rear;
    switch (p) {
    case STV_P_MASS:
        d->M[0][0] = 1;
        break;
    case STV_P_INERTIA:
        d->M[1][1] = 1;
        break;
    case STV_P_KF: /* ∂/∂kF of [[kF+kR, −a kF + b kR], [., a² kF + b² kR]] */
        d->K[0][0] = 1;
        d->K[0][1] = d->K[1][0] = -a;
        d->K[1][1] = a * a;
        break;
    case STV_P_KR:
        d->K[0][0] = 1;
        d->K[0][1] = d->K[1][0] = b;
        d->K[1][1] = b * b;
        break;
    case STV_P_CF:
        d->C[0][0] = 1;
        d->C[0][1] = d->C[1][0] = -a;
        d->C[1][1] = a * a;
        break;
    case STV_P_CR:
        d->C[0][0] = 1;
        d->C[0][1] = d->C[1][0] = b;
        d->C[1][1] = b * b;
        break;
    case STV_P_A:
        d->K[0][1] = d->K[1][0] = -v->front_stiffness;
        d->K[1][1] = 2 * a * v->front_stiffness;
        d->C[0][1] = d->C[1][0] = -v->front_damping;
        d->C[1][1] = 2 * a * v->front_damping;
        break;
    case STV_P_B:
        d->K[0][1] = d->K[1][0] = v->rear_stiffness;
        d->K[1][1] = 2 * b * v->rear_stiffness;
        d->C[0][1] = d->C[1][0] = v->rear_damping;
        d->C[1][1] = 2 * b * v->rear_damping;
        break;
    default:
        break;
    }
    if (!stv_vehicle_has_wheels(v)) return;
    /* The wheel rows of k r rᵀ, r = (1, −a, −1, 0) front, (1, b, 0, −1) rear
     * (model.c); masses and tyres are no parameter here. */
    d->n = 4;
    switch (p) {
    case STV_P_KF:
    case STV_P_CF: {
        double(*X)[STV_MAX_DOF] = p == STV_P_KF ? d->K : d->C;
        X[0][2] = X[2][0] = -1;
        X[1][2] = X[2][1] = a;
        X[2][2] = 1;
        break;
    }
    case STV_P_KR:
    case STV_P_CR: {
        double(*X)[STV_MAX_DOF] = p == STV_P_KR ? d->K : d->C;
        X[0][3] = X[3][0] = -1;
        X[1][3] = X[3][1] = -b;
        X[3][3] = 1;
        break;
    }
    case STV_P_A:
        d->K[1][2] = d->K[2][1] = v->front_stiffness;
        d->C[1][2] = d->C[2][1] = v->front_damping;
        break;
    case STV_P_B:
        d->K[1][3] = d->K[3][1] = -v->rear_stiffness;
        d->C[1][3] = d->C[3][1] = -v->rear_damping;
        break;
    default:
        break;
    }
}

double complex stv_pole_derivative(const stv_model *m, const stv_model *dm, double complex s,
                                   const double complex *r)
{
    double complex num = 0, den = 0;
    for (int i = 0; i < m->n; i++)
        for (int j = 0; j < m->n; j++) {
            num += r[i] * (s * s * dm->M[i][j] + s * dm->C[i][j] + dm->K[i][j]) * r[j];
            den += r[i] * (2 * s * m->M[i][j] + m->C[i][j]) * r[j];
        }
    return -num / den;
}

/* The peak of coordinate j near w0 (a slightly perturbed system's peak moves
 * little): refined inside ±2 % of w0. */
static int peak_near(const stv_model *m, int j, double w0, double *w_out, double *a_out)
{
    int rc = stv_frf_refine_peak(m, j, 0.98 * w0, w0, 1.02 * w0, w_out);
    *a_out = stv_frf_peak_amplitude(m, j, *w_out);
    return rc ? -1 : 0;
}

/* Highest finite refined peak of coordinate j of the response f; -1 if none. */
static int highest_peak(const stv_frf *f, int j, double *w, double *amp)
{
    const stv_peak *best = stv_frf_highest_peak(f, j);
    if (best) {
        *w = best->omega;
        *amp = best->amplitude;
    }
    return best ? 0 : -1;
}

/* d|X_j|/dx at the peak frequency: envelope theorem (∂|X|/∂ω = 0 there), so
 * only the explicit dependence counts: ∂X = −D⁻¹ ∂D X, D = K − ω²M + iωC. */
static double peak_derivative(const stv_model *m, const stv_model *dm, int j, double w)
{
    double complex F[STV_MAX_DOF], X[STV_MAX_DOF], G[STV_MAX_DOF], dX[STV_MAX_DOF];
    for (int i = 0; i < m->n; i++) F[i] = m->f[i];
    if (stv_frf_solve(m, w, F, X)) return NAN;
    for (int i = 0; i < m->n; i++) {
        G[i] = 0;
        for (int k = 0; k < m->n; k++)
            G[i] -= (dm->K[i][k] - w * w * dm->M[i][k] + I * w * dm->C[i][k]) * X[k];
    }
    if (stv_frf_solve(m, w, G, dX)) return NAN;
    return creal(conj(X[j]) * dX[j]) / cabs(X[j]);
}

typedef struct result_def {
    int kind, index; /* index: mode number (STV_RESULT_WN, STV_RESULT_ZETA) or coordinate
                        (STV_RESULT_PEAK) */
    double w_peak;   /* where the nominal peak sits (STV_RESULT_PEAK) */
} result_def;

static int define_results(const stv_vehicle *v, double force, const double *grid, size_t npts,
                          result_def *defs, double *values, int max)
{
    stv_model m;
    stv_modal md;
    stv_model_vehicle(&m, v, force);
    if (stv_modal_analyze(&m, &md, NULL)) return -1;
    int n = 0;
    /* Two slots stay free for the peaks (bounce and pitch). */
    for (int k = 0; k < md.nmodes && n + 2 <= max - 2; k++) {
        defs[n] = (result_def){STV_RESULT_WN, k, 0};
        values[n++] = stv_modal_mode(&md, k)->wn;
        defs[n] = (result_def){STV_RESULT_ZETA, k, 0};
        values[n++] = stv_modal_mode(&md, k)->zeta;
    }
    /* One response gives both coordinates' peaks. */
    stv_frf f;
    if (stv_frf_compute_peaks(&m, grid, npts, &f, NULL)) return n;
    for (int j = 0; j < 2 && n < max; j++) {
        double w, a;
        if (highest_peak(&f, j, &w, &a) || !isfinite(a)) continue;
        defs[n] = (result_def){STV_RESULT_PEAK, j, w};
        values[n++] = a;
    }
    stv_frf_free(&f);
    return n;
}

/* Value of each defined result for vehicle v, modes matched by index. Peaks
 * are tracked from the nominal peak frequency (grid NULL: the central
 * differences), or are the highest finite peak bracketed on a uniform grid
 * over [0, grid[npts−1]] merged with v's own |s| and ωd (the sweeps: a plain
 * grid may straddle a sharp peak entirely). Missing results are NaN. */
static void evaluate(const stv_vehicle *v, double force, const result_def *defs, int nres,
                     const double *grid, size_t npts, double *values)
{
    stv_model m;
    stv_modal md;
    stv_model_vehicle(&m, v, force);
    int modal_ok = stv_modal_analyze(&m, &md, NULL) == 0;
    double *own = NULL;
    size_t nown = 0;
    if (grid && npts >= 2 && modal_ok &&
        stv_frf_modal_grid(&md, grid[npts - 1], npts, &own, &nown, NULL))
        own = NULL;
    /* The response on v's own grid, made once for every peak asked for. */
    stv_frf f;
    int have_f = 0;
    for (int i = 0; i < nres; i++) {
        const stv_pole *p = modal_ok ? stv_modal_mode(&md, defs[i].index) : NULL;
        double w, a;
        switch (defs[i].kind) {
        case STV_RESULT_WN:
            values[i] = p ? p->wn : NAN;
            break;
        case STV_RESULT_ZETA:
            values[i] = p ? p->zeta : NAN;
            break;
        default:
            if (grid) {
                if (own && !have_f)
                    have_f = stv_frf_compute_peaks(&m, own, nown, &f, NULL) ? -1 : 1;
                values[i] = have_f > 0 && !highest_peak(&f, defs[i].index, &w, &a) ? a : NAN;
            } else
                values[i] = peak_near(&m, defs[i].index, defs[i].w_peak, &w, &a) ? NAN : a;
        }
    }
    if (have_f > 0) stv_frf_free(&f);
    free(own);
}

void stv_sensitivity_evaluate(const stv_sensitivity *nominal, const stv_vehicle *v, double force,
                              const double *grid, size_t npts, double *values)
{
    result_def defs[STV_MAX_RESULTS];
    for (int i = 0; i < nominal->nresults; i++)
        defs[i] = (result_def){nominal->r[i].kind, nominal->r[i].index, 0};
    evaluate(v, force, defs, nominal->nresults, grid, npts, values);
}

int stv_sensitivity_compute(const stv_vehicle *v, double force, const double *grid, size_t npts,
                            double uncertainty, stv_sensitivity *out, stv_error *err)
{
    memset(out, 0, sizeof *out);
    result_def defs[STV_MAX_RESULTS];
    double nominal[STV_MAX_RESULTS];
    int nres = define_results(v, force, grid, npts, defs, nominal, STV_MAX_RESULTS);
    if (nres < 0) return stv_error_set(err, STV_ERR_NUMERIC, "sensitivity: modal analysis failed");
    out->nresults = nres;

    stv_model m;
    stv_modal md;
    stv_model_vehicle(&m, v, force);
    if (stv_modal_analyze(&m, &md, err)) return STV_ERR_NUMERIC;

    static const char *coord_name[2] = {"bounce", "pitch"}, *coord_unit[2] = {"m", "rad"};
    for (int i = 0; i < nres; i++) {
        stv_sens_result *r = &out->r[i];
        r->value = nominal[i];
        r->kind = defs[i].kind;
        r->index = defs[i].index;
        int k = defs[i].index;
        switch (defs[i].kind) {
        case STV_RESULT_WN:
            snprintf(r->name, sizeof r->name, "ω_n mode %d", k + 1);
            snprintf(r->key, sizeof r->key, "wn%d", k + 1);
            snprintf(r->unit, sizeof r->unit, "rad/s");
            break;
        case STV_RESULT_ZETA:
            snprintf(r->name, sizeof r->name, "ζ mode %d", k + 1);
            snprintf(r->key, sizeof r->key, "zeta%d", k + 1);
            snprintf(r->unit, sizeof r->unit, "1");
            break;
        default:
            snprintf(r->name, sizeof r->name, "peak %s amplitude", coord_name[k]);
            snprintf(r->key, sizeof r->key, "peak_%s", coord_name[k]);
            snprintf(r->unit, sizeof r->unit, "%s", coord_unit[k]);
        }
    }

    for (int p = 0; p < STV_NPARAMS; p++) {
        double x = stv_param_get(v, (stv_param)p);
        out->x[p] = x;
        out->ux[p] = uncertainty * fabs(x);
        stv_model dm;
        stv_model_derivative(v, (stv_param)p, &dm);
        for (int i = 0; i < nres; i++) {
            stv_sens_result *r = &out->r[i];
            if (defs[i].kind == STV_RESULT_PEAK) {
                r->theta[p] = peak_derivative(&m, &dm, defs[i].index, defs[i].w_peak);
                continue;
            }
            int pk = md.mode_pole[defs[i].index];
            double complex s = md.pole[pk].s, ds = stv_pole_derivative(&m, &dm, s, md.v[pk]);
            double wn = cabs(s), dwn = creal(conj(s) * ds) / wn;
            /* ζ = −Re s / |s|  =>  dζ = −Re ds / |s| + Re s · d|s| / |s|². */
            r->theta[p] =
                defs[i].kind == STV_RESULT_WN ? dwn : -creal(ds) / wn + creal(s) * dwn / (wn * wn);
        }
        /* Central differences, one step per kind of result: the error is
         * ~h² |R'''| + η |R| / h for a result evaluated to relative noise η, least
         * at h ≈ (3η)^(1/3) relative. ωn and ζ come from a nonsymmetric
         * eigensolver (η ≈ 1e-14); a peak is a root of d|X|²/dω with a refined
         * amplitude, flat in ω (η ≈ 1e-16). */
        double fp[STV_MAX_RESULTS], fm[STV_MAX_RESULTS];
        for (int i0 = 0, i1; i0 < nres; i0 = i1) {
            const int peak = defs[i0].kind == STV_RESULT_PEAK;
            for (i1 = i0; i1 < nres && (defs[i1].kind == STV_RESULT_PEAK) == peak; i1++) continue;
            const double h = cbrt(3 * (peak ? 1e-16 : 1e-14)) * (fabs(x) > 0 ? fabs(x) : 1.0);
            stv_vehicle vp = *v, vm = *v;
            stv_param_set(&vp, (stv_param)p, x + h);
            stv_param_set(&vm, (stv_param)p, x - h);
            evaluate(&vp, force, defs + i0, i1 - i0, NULL, 0, fp + i0);
            evaluate(&vm, force, defs + i0, i1 - i0, NULL, 0, fm + i0);
            /* (x + h) − (x − h), not 2h: the step the doubles actually took. */
            for (int i = i0; i < i1; i++)
                out->r[i].theta_fd[p] = (fp[i] - fm[i]) / ((x + h) - (x - h));
        }
    }
    for (int i = 0; i < nres; i++) {
        stv_sens_result *r = &out->r[i];
        double u2 = 0;
        for (int p = 0; p < STV_NPARAMS; p++) {
            r->S[p] = r->value != 0 ? out->x[p] / r->value * r->theta[p] : NAN;
            u2 += (r->theta[p] * out->ux[p]) * (r->theta[p] * out->ux[p]);
        }
        r->u = sqrt(u2);
    }
    return 0;
}
