/* test_absorber.c: Den Hartog closed forms, the min-max search and vehicle tuning, checked
 * independently. */
#include <complex.h>
#include <gsl/gsl_math.h> /* M_PI (not in strict C11) */
#include <gsl/gsl_integration.h>

#include "check.h"
#include "core/absorber_minmax.h"
#include "stv/absorber.h"
#include "stv/config.h"
#include "stv/freqresp.h"
#include "stv/modal.h"
#include "vehicles.h"

/* |X1/x_st| from a direct complex solve of the 2-DOF primary + absorber
 * (m = 1, k = 1 so ωp = 1 and x_st = 1), built here by hand. */
static double direct_ratio(double mu, double f, double zeta, double g)
{
    stv_model m = {0};
    m.n = 2;
    m.M[0][0] = 1;
    m.M[1][1] = mu;
    double kA = mu * f * f, cA = 2 * zeta * mu;
    m.K[0][0] = 1 + kA;
    m.K[0][1] = m.K[1][0] = -kA;
    m.K[1][1] = kA;
    m.C[0][0] = cA;
    m.C[0][1] = m.C[1][0] = -cA;
    m.C[1][1] = cA;
    double complex F[2] = {1, 0}, X[2];
    if (stv_frf_solve(&m, g, F, X)) return NAN;
    return cabs(X[0]);
}

static void closed_form_should_match_a_direct_two_dof_solve(void)
{
    const double mus[3] = {0.05, 0.1, 0.25}, zetas[4] = {0, 0.03, 0.1, 0.5};
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 4; j++)
            for (double g = 0.1; g < 3; g += 0.0731) {
                double f = 1 / (1 + mus[i]) * (0.9 + 0.05 * j);
                CHECK_REL(stv_tmd_amplitude_ratio(mus[i], f, zetas[j], g),
                          direct_ratio(mus[i], f, zetas[j], g), 1e-10);
            }
}

static void limits_should_be_the_primary_alone_and_the_locked_absorber(void)
{
    for (double g = 0.1; g < 3; g += 0.17) {
        CHECK_REL(stv_tmd_amplitude_ratio(0, 0.9, 0.1, g), 1 / fabs(1 - g * g), 1e-12);
        CHECK_REL(stv_tmd_amplitude_ratio(0.1, 0.9, INFINITY, g), 1 / fabs(1 - 1.1 * g * g), 1e-12);
        CHECK_REL(stv_tmd_amplitude_ratio(0.1, 0.9, 1e7, g), 1 / fabs(1 - 1.1 * g * g), 1e-6);
    }
    /* Undamped absorber: the primary stands still at g = f. */
    CHECK(stv_tmd_amplitude_ratio(0.1, 0.9, 0, 0.9) < 1e-14);
}

static void every_damping_should_pass_through_den_hartogs_fixed_points(void)
{
    /* With f = 1/(1+μ) all curves cross at g² = (1 ∓ √(μ/(2+μ)))/(1+μ)
     * at height √(1 + 2/μ) (Den Hartog §3.3). */
    const double mus[3] = {0.05, 0.1, 0.25};
    for (int i = 0; i < 3; i++) {
        double mu = mus[i], f = 1 / (1 + mu), s = sqrt(mu / (2 + mu));
        double gp = sqrt((1 - s) / (1 + mu)), gq = sqrt((1 + s) / (1 + mu));
        for (double z = 0.01; z < 2; z *= 1.9) {
            CHECK_REL(stv_tmd_amplitude_ratio(mu, f, z, gp), stv_den_hartog_peak(mu), 1e-10);
            CHECK_REL(stv_tmd_amplitude_ratio(mu, f, z, gq), stv_den_hartog_peak(mu), 1e-10);
        }
        double fo, zo;
        stv_den_hartog_optimum(mu, &fo, &zo);
        CHECK_REL(fo, f, 1e-15);
        CHECK_REL(zo * zo, 3 * mu / (8 * pow(1 + mu, 3)), 1e-14);
        /* At the optimum the curve is (nearly) flat at the fixed points and
         * nowhere far above them. */
        double peak, g_at;
        CHECK(stv_tmd_peak(mu, fo, zo, 0.3, 2.0, &peak, &g_at, NULL) == 0);
        CHECK(peak >= stv_den_hartog_peak(mu) * (1 - 1e-9));
        CHECK_MSG(peak < stv_den_hartog_peak(mu) * 1.02, "mu %g: peak %g vs %g", mu, peak,
                  stv_den_hartog_peak(mu));
    }
}

static void numerical_min_max_should_reach_den_hartogs_peak(void)
{
    const double mus[3] = {0.05, 0.1, 0.25};
    for (int i = 0; i < 3; i++) {
        stv_tmd_minmax r;
        CHECK(stv_tmd_minmax_search(mus[i], &r, NULL) == 0);
        double fo, zo, pdh;
        stv_den_hartog_optimum(mus[i], &fo, &zo);
        stv_tmd_peak(mus[i], fo, zo, 0.3, 2.0, &pdh, NULL, NULL);
        fprintf(stderr,
                "  mu %.2f: search f %.6f zeta %.6f peak %.6f (restarts %d); DH f %.6f "
                "zeta %.6f peak %.6f; sqrt(1+2/mu) %.6f\n",
                mus[i], r.f, r.zeta, r.peak, r.starts_used, fo, zo, pdh,
                stv_den_hartog_peak(mus[i]));
        CHECK_REL(r.peak, stv_den_hartog_peak(mus[i]), 0.01);
        /* A true min-max can only do as well as Den Hartog's rule or better. */
        CHECK(r.peak <= pdh * (1 + 1e-9));
        CHECK_REL(r.f, fo, 0.02);
        CHECK_REL(r.zeta, zo, 0.15);
        /* Equal peaks at the optimum. */
        double a0 = stv_tmd_amplitude_ratio(mus[i], r.f, r.zeta, r.g_peak[0]);
        double a1 = stv_tmd_amplitude_ratio(mus[i], r.f, r.zeta, r.g_peak[1]);
        CHECK_REL(a0, a1, 1e-4);
    }
    stv_tmd_minmax r;
    CHECK(stv_tmd_minmax_search(0, &r, NULL) == STV_ERR_INPUT);
}

static void tuning_on_a_decoupled_vehicle_should_be_the_single_mass_problem(void)
{
    /* a = b, kF = kR, no damping: bounce is a single mass m on 2k (first mode
     * when 2k/m < 2ka²/I). An absorber at the CG tuned by Den Hartog must
     * give exactly the closed-form curve × F0/(2k). */
    stv_vehicle v = {.mass = 200,
                     .pitch_inertia = 30,
                     .cg_to_front = 0.7,
                     .cg_to_rear = 0.7,
                     .front_stiffness = 10000,
                     .rear_stiffness = 10000};
    stv_absorber_tuning t;
    CHECK(stv_absorber_tune_den_hartog(&v, 20, 0.0, &t, NULL) == 0);
    CHECK_REL(t.omega1, sqrt(20000.0 / 200), 1e-12);
    CHECK_REL(t.modal_mass, 200, 1e-12);
    CHECK_REL(t.mu, 0.1, 1e-12);
    /* Attached off the CG, a pure bounce mode still moves it by φ_y. */
    stv_absorber_tuning t2;
    CHECK(stv_absorber_tune_den_hartog(&v, 20, 0.4, &t2, NULL) == 0);
    CHECK_REL(t2.modal_mass, 200, 1e-10);
    stv_model m;
    stv_model_with_absorber(&m, &v, &t.absorber, 10.0);
    for (double g = 0.5; g < 1.6; g += 0.01) {
        double complex X[3];
        double complex F[3] = {10, 0, 0};
        CHECK(stv_frf_solve(&m, g * t.omega1, F, X) == 0);
        CHECK_REL(cabs(X[0]), 10.0 / 20000 * stv_tmd_amplitude_ratio(0.1, t.f, t.zeta, g), 1e-9);
    }
    /* A pitch-first vehicle: modal mass at e is I/e². */
    stv_vehicle p = v;
    p.pitch_inertia = 200;
    CHECK(stv_absorber_tune_den_hartog(&p, 5, 0.5, &t, NULL) == 0);
    CHECK_REL(t.omega1, sqrt(2 * 10000 * 0.49 / 200), 1e-12);
    CHECK_REL(t.modal_mass, 200 / 0.25, 1e-10);
    stv_error err = {0};
    CHECK(stv_absorber_tune_den_hartog(&p, 5, 0.0, &t, &err) == STV_ERR_NUMERIC);
    CHECK_STR_CONTAINS(err.msg, "node");
}

struct qp {
    const stv_model *m;
};

static double qag_y2(double w, void *p_)
{
    const struct qp *p = p_;
    double complex F[3] = {p->m->f[0], p->m->f[1], p->m->f[2]}, X[3];
    stv_frf_solve(p->m, w, F, X);
    return cabs(X[0]) * cabs(X[0]);
}

static void tuned_damper_on_the_thesis_vehicle_should_beat_the_undamped_absorber(void)
{
    stv_vehicle v = stv_vehicle_thesis();
    const double w_exc = 2.0481, mA = 0.1 * v.mass, w1 = 3 * 2.7512;
    stv_absorber_comparison c;
    CHECK(stv_absorber_compare(&v, 10.0, mA, 0.0, w_exc, 0.0, w1, 3001, &c, NULL) == 0);
    fprintf(stderr,
            "  tuned: omega1 %.5f modal mass %.2f kg mu %.4f f %.4f zeta %.4f kA %.2f cA %.2f\n",
            c.tuned.omega1, c.tuned.modal_mass, c.tuned.mu, c.tuned.f, c.tuned.zeta,
            c.tuned.absorber.stiffness, c.tuned.absorber.damping);
    fprintf(stderr, "  peak |Y| (m): none %.5g @%.4f, undamped %.5g @%.4f, tuned %.5g @%.4f\n",
            c.none_stats.peak, c.none_stats.peak_omega, c.undamped_stats.peak,
            c.undamped_stats.peak_omega, c.tuned_stats.peak, c.tuned_stats.peak_omega);
    fprintf(stderr, "  band rms |Y| (m): none %.5g, undamped %.5g, tuned %.5g\n", c.none_stats.rms,
            c.undamped_stats.rms, c.tuned_stats.rms);
    CHECK(c.tuned_stats.peak < c.undamped_stats.peak);
    CHECK(c.tuned_stats.peak < c.none_stats.peak);
    CHECK(c.tuned_stats.rms < c.undamped_stats.rms);
    /* The undamped absorber cancels bounce at its tuning (the thesis). */
    {
        stv_model m;
        stv_model_with_absorber(&m, &v, &c.undamped, 10.0);
        struct qp p = {&m};
        CHECK(sqrt(qag_y2(w_exc, &p)) < 1e-12 * c.none_stats.peak);
    }
    /* Peaks are maxima: neighbours 1e-5 away are not higher; and they are
     * no lower than any grid point. */
    const stv_absorber *abs_[3] = {NULL, &c.undamped, &c.tuned.absorber};
    const stv_band_stats *st[3] = {&c.none_stats, &c.undamped_stats, &c.tuned_stats};
    double *amps[3] = {c.amp_none, c.amp_undamped, c.amp_tuned};
    gsl_integration_workspace *ws = gsl_integration_workspace_alloc(1000);
    for (int k = 0; k < 3; k++) {
        stv_model m;
        stv_absorber none = {0};
        stv_model_with_absorber(&m, &v, abs_[k] ? abs_[k] : &none, 10.0);
        struct qp p = {&m};
        double w = st[k]->peak_omega;
        CHECK(sqrt(qag_y2(w * (1 + 1e-5), &p)) <= st[k]->peak);
        CHECK(sqrt(qag_y2(w * (1 - 1e-5), &p)) <= st[k]->peak);
        for (size_t i = 0; i < c.points; i++) CHECK(amps[k][i] <= st[k]->peak * (1 + 1e-12));
        /* Band RMS against adaptive quadrature. */
        gsl_function F = {qag_y2, &p};
        double ms, e;
        CHECK(gsl_integration_qag(&F, 0, w1, 0, 1e-10, 1000, GSL_INTEG_GAUSS61, ws, &ms, &e) == 0);
        CHECK_REL(st[k]->rms, sqrt(ms / w1), 1e-6);
    }
    gsl_integration_workspace_free(ws);
    stv_absorber_comparison_free(&c);
    stv_absorber_comparison_free(&c);
}

/* The highest bounce peak over [0, w1] on a fine uniform grid (the band
 * statistics, maxima refined): a path apart from the min-max's own search. */
static double band_peak(const stv_vehicle *v, const stv_absorber *a, double w1)
{
    stv_band_stats st;
    CHECK(stv_absorber_band(v, a, 10.0, 0.0, w1, 20001, &st, NULL, NULL, NULL) == 0);
    return st.peak;
}

static void minmax_damper_on_the_thesis_vehicle_should_be_a_local_min_max(void)
{
    stv_vehicle v = stv_vehicle_thesis();
    const double mA = 0.1 * v.mass, w1 = 3 * 2.7512;
    stv_absorber_tuning dh;
    CHECK(stv_absorber_tune_den_hartog(&v, mA, 0.0, &dh, NULL) == 0);
    stv_absorber opt;
    int evals = 0;
    CHECK(stv_absorber_minmax(&v, 10.0, &dh.absorber, w1, &opt, &evals, NULL) == 0);
    const double p_opt = band_peak(&v, &opt, w1), p_dh = band_peak(&v, &dh.absorber, w1);
    fprintf(stderr, "  min-max: kA %.6g cA %.6g peak %.6g mm (%d evaluations); DH %.6g mm\n",
            opt.stiffness, opt.damping, p_opt * 1e3, evals, p_dh * 1e3);
    /* An independent min-max of this vehicle found 12.85 mm against Den
     * Hartog's 14.19 mm (bounce under 10 N at the CG, mA = 57 kg at e = 0). */
    CHECK_NEAR(p_opt * 1e3, 12.85, 0.005);
    CHECK_NEAR(p_dh * 1e3, 14.19, 0.005);
    /* ±1 % of kA or cA (and both together) does not lower the highest peak. */
    for (int k = 0; k < 8; k++) {
        static const double dk[8] = {1.01, 0.99, 1, 1, 1.01, 1.01, 0.99, 0.99};
        static const double dc[8] = {1, 1, 1.01, 0.99, 1.01, 0.99, 1.01, 0.99};
        stv_absorber moved = opt;
        moved.stiffness *= dk[k];
        moved.damping *= dc[k];
        const double p = band_peak(&v, &moved, w1);
        CHECK_MSG(p >= p_opt * (1 - 1e-9), "kA × %g, cA × %g: peak %.9g < %.9g", dk[k], dc[k], p,
                  p_opt);
    }
}

/* With the primary's damping and its second mode removed (a = b, kF = kR,
 * cF = cR = 0: bounce alone is excited, pitch far above the band), the vehicle
 * is Den Hartog's undamped single-mass primary: the min-max must be the
 * single-mass min-max of the closed form, and close to Den Hartog's rule,
 * closer as μ shrinks. */
static void minmax_without_primary_damping_and_second_mode_should_tend_to_den_hartog(void)
{
    const double m = 200, k = 10000, a = 0.7, w1p = sqrt(2 * k / m);
    stv_vehicle v = {.mass = m,
                     .pitch_inertia = 2 * k * a * a / (100 * w1p * w1p), /* ωθ = 10 ω1 */
                     .cg_to_front = a,
                     .cg_to_rear = a,
                     .front_stiffness = k,
                     .rear_stiffness = k};
    const double mus[3] = {0.1, 0.05, 0.02};
    double prev_gap = INFINITY;
    for (int i = 0; i < 3; i++) {
        const double mu = mus[i], w1 = 3 * w1p, x_st = 10.0 / (2 * k);
        stv_absorber_tuning dh;
        CHECK(stv_absorber_tune_den_hartog(&v, mu * m, 0.0, &dh, NULL) == 0);
        CHECK_REL(dh.mu, mu, 1e-12);
        stv_absorber opt;
        CHECK(stv_absorber_minmax(&v, 10.0, &dh.absorber, w1, &opt, NULL, NULL) == 0);
        const double f = sqrt(opt.stiffness / (mu * m)) / w1p;
        const double zeta = opt.damping / (2 * mu * m * w1p);
        const double peak = band_peak(&v, &opt, w1) / x_st;
        stv_tmd_minmax r;
        CHECK(stv_tmd_minmax_search(mu, &r, NULL) == 0);
        fprintf(stderr,
                "  mu %.2f: vehicle min-max f %.6f zeta %.6f peak %.6f; closed-form min-max f "
                "%.6f zeta %.6f peak %.6f; DH f %.6f zeta %.6f, sqrt(1+2/mu) %.6f\n",
                mu, f, zeta, peak, r.f, r.zeta, r.peak, dh.f, dh.zeta, stv_den_hartog_peak(mu));
        CHECK_REL(peak, r.peak, 1e-6);
        CHECK_REL(f, r.f, 1e-4);
        CHECK_REL(zeta, r.zeta, 1e-3);
        /* Every curve passes through Den Hartog's fixed points: no tuning
         * goes below √(1 + 2/μ); Den Hartog's own is no lower than the optimum. */
        CHECK(peak >= stv_den_hartog_peak(mu) * (1 - 1e-9));
        CHECK(peak <= band_peak(&v, &dh.absorber, w1) / x_st * (1 + 1e-9));
        const double gap = fabs(f / dh.f - 1) + fabs(zeta / dh.zeta - 1) +
                           fabs(peak / stv_den_hartog_peak(mu) - 1);
        CHECK_MSG(gap < 0.15 && gap < prev_gap, "mu %g: distance to Den Hartog %g (before %g)", mu,
                  gap, prev_gap);
        prev_gap = gap;
    }
}

/* One vehicle's min-max by stv_absorber_minmax (the equal-peak root) and by
 * the simplex alone: the same optimum, the simplex's no lower. */
static void same_optimum_as_the_simplex(const char *name, const stv_vehicle *v, double mu, double e)
{
    stv_model m;
    stv_modal md;
    stv_model_vehicle(&m, v, 10.0);
    CHECK(stv_modal_analyze(&m, &md, NULL) == 0);
    double w1 = 0;
    for (int k = 0; k < md.npoles; k++) w1 = fmax(w1, 3 * md.pole[k].wn);
    stv_absorber_tuning dh;
    if (stv_absorber_tune_den_hartog(v, mu * v->mass, e, &dh, NULL)) return; /* a node */
    stv_absorber fast, slow;
    int nf = 0, ns = 0;
    CHECK(stv_absorber_minmax(v, 10.0, &dh.absorber, w1, &fast, &nf, NULL) == 0);
    CHECK(stv__absorber_minmax_simplex(v, 10.0, &dh.absorber, w1, &slow, &ns, NULL) == 0);
    const double pf = stv_absorber_highest_peak(v, &fast, 10.0, w1, 201, NULL);
    const double ps = stv_absorber_highest_peak(v, &slow, 10.0, w1, 201, NULL);
    fprintf(stderr,
            "  %-24s mu %.2f e %+.2f: kA %.12g / %.12g, cA %.12g / %.12g, peak %.15g / %.15g "
            "(%d / %d searches)\n",
            name, mu, e, fast.stiffness, slow.stiffness, fast.damping, slow.damping, pf, ps, nf,
            ns);
    /* The simplex stops where the flat top of the highest peak no longer
     * tells (about 1e-8 in cA); the root is the optimum to rounding. */
    CHECK_REL(fast.stiffness, slow.stiffness, 1e-6);
    CHECK_REL(fast.damping, slow.damping, 1e-6);
    CHECK_MSG(pf <= ps * (1 + 1e-13), "%s: %.17g above the simplex's %.17g", name, pf, ps);
    /* With a vehicle whose Den Hartog tuning shows one peak, a coarse
     * simplex comes first; a full simplex is ~350 searches. */
    CHECK_MSG(nf < 150 || !strncmp(name, "random", 6), "%s: %d searches", name, nf);
}

static void minmax_should_find_the_simplexs_optimum_faster(void)
{
    const stv_vehicle thesis = stv_vehicle_thesis(), bike = test_bike();
    same_optimum_as_the_simplex("thesis", &thesis, 0.1, 0);
    same_optimum_as_the_simplex("test bike", &bike, 0.1, 0);
    static const char *files[] = {STV_TEST_DATA "/vehicles/heavy-2000kg.ini",
                                  STV_TEST_DATA "/vehicles/light-50kg.ini",
                                  STV_TEMPLATE_DIR "/vehicles/yamaha-mt07.ini"};
    for (int i = 0; i < 3; i++) {
        stv_config cfg;
        stv_error err = {0};
        CHECK_MSG(stv_config_load(&cfg, files[i], &err) == 0, "%s: %s", files[i], err.msg);
        same_optimum_as_the_simplex(strrchr(files[i], '/') + 1, &cfg.vehicle, 0.1, 0);
    }
    /* The thesis vehicle's parts scaled at random (a fixed seed), with other
     * absorber masses and positions. */
    unsigned seed = 12345;
    for (int t = 0; t < 12; t++) {
        stv_vehicle v = thesis;
        double *parts[] = {&v.mass,          &v.pitch_inertia,   &v.cg_to_front,
                           &v.cg_to_rear,    &v.front_stiffness, &v.rear_stiffness,
                           &v.front_damping, &v.rear_damping};
        for (int k = 0; k < 8; k++) {
            seed = seed * 1103515245u + 12345u;
            *parts[k] *= 0.6 + 0.8 * (double)((seed >> 8) & 0xffff) / 65535.0;
        }
        static const double mus[3] = {0.05, 0.1, 0.2}, es[3] = {0, 0.4, -0.3};
        char name[32];
        snprintf(name, sizeof name, "random %d", t);
        same_optimum_as_the_simplex(name, &v, mus[t % 3], es[(t / 3) % 3]);
    }
}

int main(void)
{
    stv_gsl_quiet();
    RUN(closed_form_should_match_a_direct_two_dof_solve);
    RUN(limits_should_be_the_primary_alone_and_the_locked_absorber);
    RUN(every_damping_should_pass_through_den_hartogs_fixed_points);
    RUN(numerical_min_max_should_reach_den_hartogs_peak);
    RUN(tuning_on_a_decoupled_vehicle_should_be_the_single_mass_problem);
    RUN(tuned_damper_on_the_thesis_vehicle_should_beat_the_undamped_absorber);
    RUN(minmax_damper_on_the_thesis_vehicle_should_be_a_local_min_max);
    RUN(minmax_without_primary_damping_and_second_mode_should_tend_to_den_hartog);
    RUN(minmax_should_find_the_simplexs_optimum_faster);
    return check_finish();
}
