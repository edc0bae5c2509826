/* timeresp.c: transient plus steady-state response, closed form and odeiv2. */
#include "stv/timeresp.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_odeiv2.h>
#include <float.h>
#include <math.h>
#include <stdio.h>

#include "stv/freqresp.h"

/* sincos is glibc's (not declared in strict C11). */
void sincos(double x, double *s, double *c);

/* e^z as glibc's cexp computes it for Re z <= 709 and finite Im z:
 * exp(Re z) times sincos(Im z), or times (1, Im z) when |Im z| <= DBL_MIN.
 * The same calls in the same order, so the same bits, without cexp's
 * classification of both parts (a third of the closed form's time). */
static inline double complex exp_of(double complex z)
{
    const double re = creal(z), im = cimag(z);
    if (!(re <= 700) || !isfinite(im)) return cexp(z);
    double sn = im, cs = 1;
    if (fabs(im) > DBL_MIN) sincos(im, &sn, &cs);
    const double ev = exp(re);
    double complex w;
    ((double *)&w)[0] = ev * cs; /* C11 6.2.5p13: laid out as double[2] */
    ((double *)&w)[1] = ev * sn;
    return w;
}

int stv_time_analytic(const stv_model *m, const stv_modal *md, const stv_time_case *c,
                      const double *t, size_t ns, double *x[STV_MAX_DOF], stv_error *err)
{
    const int n = m->n, nn = 2 * n;
    double zero[STV_MAX_DOF] = {0}, p[STV_MAX_DOF], q[STV_MAX_DOF];
    if (stv_frf_solve_block(m, c->omega, zero, m->f, p, q))
        return stv_error_set(err, STV_ERR_NUMERIC,
                             "no steady state: forcing at an undamped resonance");

    /* V a = (x0 − p, v0 − ω q), V's columns the eigenvectors (r_j, s_j r_j). */
    double V[2 * STV_MAX_STATE * STV_MAX_STATE], b[2 * STV_MAX_STATE], a[2 * STV_MAX_STATE];
    size_t pd[STV_MAX_STATE];
    double vmax = 0;
    for (int i = 0; i < nn; i++)
        for (int j = 0; j < nn; j++) {
            V[2 * (i * nn + j)] = creal(md->v[j][i]);
            V[2 * (i * nn + j) + 1] = cimag(md->v[j][i]);
            vmax = fmax(vmax, cabs(md->v[j][i]));
        }
    for (int i = 0; i < n; i++) {
        b[2 * i] = c->x0[i] - p[i];
        b[2 * i + 1] = 0;
        b[2 * (n + i)] = c->v0[i] - c->omega * q[i];
        b[2 * (n + i) + 1] = 0;
    }
    gsl_matrix_complex_view Vv = gsl_matrix_complex_view_array(V, (size_t)nn, (size_t)nn);
    gsl_vector_complex_view bv = gsl_vector_complex_view_array(b, (size_t)nn);
    gsl_vector_complex_view av = gsl_vector_complex_view_array(a, (size_t)nn);
    gsl_permutation perm = {(size_t)nn, pd};
    int signum;
    if (gsl_linalg_complex_LU_decomp(&Vv.matrix, &perm, &signum))
        return stv_error_set(err, STV_ERR_NUMERIC, "eigenvector matrix LU failed");
    /* Repeated poles give (nearly) parallel eigenvectors: a tiny pivot. The
     * closed form then loses all accuracy, so refuse and let ODE take over. */
    double umin = INFINITY;
    for (int i = 0; i < nn; i++) {
        gsl_complex u = gsl_matrix_complex_get(&Vv.matrix, (size_t)i, (size_t)i);
        umin = fmin(umin, hypot(GSL_REAL(u), GSL_IMAG(u)));
    }
    if (!(umin > 1e-8 * vmax))
        return stv_error_set(err, STV_ERR_NUMERIC,
                             "eigenvector matrix is singular (repeated poles)");
    if (gsl_linalg_complex_LU_solve(&Vv.matrix, &perm, &bv.vector, &av.vector))
        return stv_error_set(err, STV_ERR_NUMERIC, "eigenvector matrix solve failed");

    /* a_j r_j once, not per sample: (a_j r_j) e^{s_j t} multiplies in the
     * order the product was written in, so the same bits. */
    double complex ar[STV_MAX_DOF][STV_MAX_STATE];
    for (int i = 0; i < n; i++)
        for (int j = 0; j < nn; j++) ar[i][j] = (a[2 * j] + I * a[2 * j + 1]) * md->v[j][i];
    for (size_t k = 0; k < ns; k++) {
        double wt = c->omega * t[k], cw = cos(wt), sw = sin(wt);
        double complex e[STV_MAX_STATE]; /* e^{s_j t}, once per pole, not per coordinate */
        for (int j = 0; j < nn; j++) e[j] = exp_of(md->pole[j].s * t[k]);
        for (int i = 0; i < n; i++) {
            double complex h = 0;
            for (int j = 0; j < nn; j++) h += ar[i][j] * e[j];
            /* The homogeneous part is real in exact arithmetic; drop the rounding residue. */
            x[i][k] = p[i] * cw + q[i] * sw + creal(h);
        }
    }
    return 0;
}

typedef struct ode_params {
    const stv_model *m;
    double minv[STV_MAX_DOF]; /* M is diagonal for every model stv assembles */
    double omega;
} ode_params;

static inline __attribute__((always_inline)) int rhs_n(double t, const double y[], double dydt[],
                                                       const ode_params *P, const int n)
{
    const stv_model *m = P->m;
    double s = sin(P->omega * t);
    for (int i = 0; i < n; i++) {
        double f = m->f[i] * s;
        for (int j = 0; j < n; j++) f -= m->C[i][j] * y[n + j] + m->K[i][j] * y[j];
        dydt[i] = y[n + i];
        dydt[n + i] = f * P->minv[i];
    }
    return GSL_SUCCESS;
}

/* One body per model size, the loops unrolled for n a constant (the same
 * operations in the same order, so the same bits): rk8pd calls this 13 times
 * a step, and the loop overhead was half of its cost. */
static int rhs(double t, const double y[], double dydt[], void *params)
{
    const ode_params *P = params;
    return rhs_n(t, y, dydt, P, P->m->n);
}
#define RHS_OF(k)                                                                                  \
    static int rhs##k(double t, const double y[], double dydt[], void *params)                     \
    {                                                                                              \
        return rhs_n(t, y, dydt, params, k);                                                       \
    }
RHS_OF(2)
RHS_OF(3)
RHS_OF(4)
RHS_OF(5)
#undef RHS_OF

int stv_time_integrate(const stv_model *m, const stv_time_case *c, const double *t, size_t ns,
                       double *x[STV_MAX_DOF], stv_error *err)
{
    const int n = m->n;
    ode_params P = {.m = m, .omega = c->omega};
    for (int i = 0; i < n; i++) {
        for (int j = 0; j < n; j++)
            if (i != j && m->M[i][j] != 0)
                return stv_error_set(err, STV_ERR_NUMERIC,
                                     "integrator expects a diagonal mass matrix");
        P.minv[i] = 1.0 / m->M[i][i];
    }
    int (*const f)(double, const double[], double[], void *) = n == 2   ? rhs2
                                                               : n == 3 ? rhs3
                                                               : n == 4 ? rhs4
                                                               : n == 5 ? rhs5
                                                                        : rhs;
    gsl_odeiv2_system sys = {f, NULL, (size_t)(2 * n), &P};
    gsl_odeiv2_driver *d =
        gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-3, 1e-12, 1e-12);
    if (!d) return stv_error_set(err, STV_ERR_NOMEM, "out of memory for the ODE driver");
    double y[STV_MAX_STATE], tc = ns ? t[0] : 0;
    for (int i = 0; i < n; i++) {
        y[i] = c->x0[i];
        y[n + i] = c->v0[i];
    }
    int rc = 0;
    unsigned long steps = 0; /* all calls together: nmax counts one call's steps */
    for (size_t k = 0; k < ns; k++) {
        gsl_odeiv2_driver_set_nmax(d, STV_ODE_MAX_STEPS - steps);
        if (t[k] > tc && (rc = gsl_odeiv2_driver_apply(d, &tc, t[k], y)) != GSL_SUCCESS) break;
        steps += d->n;
        if (steps >= STV_ODE_MAX_STEPS) {
            rc = GSL_EMAXITER;
            break;
        }
        for (int i = 0; i < n; i++) x[i][k] = y[i];
    }
    gsl_odeiv2_driver_free(d);
    /* An explicit step must resolve the model's fastest rate too (Gershgorin:
     * no pole is faster than the largest row sum of M⁻¹C, or of √|M⁻¹K|):
     * a damper of 1e15 N s/m on 570 kg decays in 1e-12 s, and then it is
     * that, not the forcing, which the steps run out on. */
    double rate = 0;
    for (int i = 0; i < n; i++) {
        double rc_ = 0, rk = 0;
        for (int j = 0; j < n; j++) {
            rc_ += fabs(m->C[i][j]) * P.minv[i];
            rk += fabs(m->K[i][j]) * P.minv[i];
        }
        rate = fmax(rate, fmax(rc_, sqrt(rk)));
    }
    const double span = ns ? t[ns - 1] - t[0] : 0;
    if (rc == GSL_EMAXITER && rate > 10 * c->omega)
        return stv_error_set(err, STV_ERR_NUMERIC,
                             "the time response needs more than %d integration steps: the "
                             "model's fastest rate, up to %.3g 1/s, over [time] duration = %g s "
                             "is %.3g of its periods; shorten the duration, or check [vehicle] "
                             "and [absorber] for a damper or spring extreme for its mass",
                             STV_ODE_MAX_STEPS, rate, span, rate * span / (2 * M_PI));
    if (rc == GSL_EMAXITER)
        return stv_error_set(err, STV_ERR_NUMERIC,
                             "the time response needs more than %d integration steps (the forcing "
                             "at %g rad/s over %g s is %.3g periods); lower the excitation "
                             "frequency or the duration",
                             STV_ODE_MAX_STEPS, c->omega, ns ? t[ns - 1] - t[0] : 0,
                             ns ? c->omega * (t[ns - 1] - t[0]) / (2 * M_PI) : 0);
    if (rc)
        return stv_error_set(err, STV_ERR_NUMERIC, "ODE integration failed: %s", gsl_strerror(rc));
    return 0;
}

int stv_time_response(const stv_model *m, const stv_modal *md, const stv_time_case *c,
                      const double *t, size_t ns, double *x[STV_MAX_DOF], stv_time_method *used,
                      stv_error *err)
{
    stv_error why = {0};
    if (stv_time_analytic(m, md, c, t, ns, x, &why) == 0) {
        *used = STV_TIME_ANALYTIC;
        return 0;
    }
    *used = STV_TIME_ODE;
    const int rc = stv_time_integrate(m, c, t, ns, x, err);
    /* Why the ODE had to carry it (forcing at an undamped resonance, say). */
    if (rc == STV_ERR_NUMERIC && err && why.msg[0]) {
        char own[sizeof err->msg];
        snprintf(own, sizeof own, "%s", err->msg);
        stv_error_set(err, rc, "%.600s (the closed form does not apply: %.200s)", own, why.msg);
    }
    return rc;
}
