/* test_study.c: the pipeline's stages wired correctly: sweeps, absorber, results.json. */
#include <cjson/cJSON.h>

#include "check.h"
#include "stv/freqresp.h"
#include "stv/modal.h"
#include "stv/results_json.h"
#include "stv/study.h"

static stv_study run_default(void)
{
    stv_config c;
    stv_config_default(&c);
    stv_study s;
    stv_error e = {0};
    int rc = stv_study_run(&c, &s, &e);
    CHECK_MSG(rc == 0, "%s", e.msg);
    return s;
}

static void excitation_auto_should_be_the_first_undamped_frequency(void)
{
    stv_study s = run_default();
    CHECK_NEAR(s.omega, s.modal.undamped_wn[0], 0);
    CHECK_NEAR(s.omega, 2.0481, 1e-4);
    /* 3 × the highest natural frequency of either model. */
    CHECK(s.wmax > 3 * 2.79 && s.wmax < 3 * 2.80);
    stv_study_free(&s);
}

static void sweeps_should_start_at_nominal_and_step_equally(void)
{
    stv_study s = run_default();
    const stv_sweep *m = &s.sweep[STV_SWEEP_MASS];
    CHECK(m->nlevels == 5);
    CHECK_NEAR(m->level[0].factor, 1.0, 0);
    CHECK_NEAR(m->level[4].factor, 1.5, 1e-15);
    CHECK_NEAR(m->level[1].factor, 1.125, 1e-15);
    /* Constant radius of gyration: I scales with m. */
    CHECK_REL(m->level[4].model.M[1][1] / m->level[4].model.M[0][0], 2051.1 / 570.0, 1e-14);
    CHECK_NEAR(s.sweep[STV_SWEEP_FRONT_STIFFNESS].level[4].factor, 2.0, 1e-15);
    /* The nominal level reproduces the nominal poles. */
    for (int k = 0; k < 4; k++)
        CHECK_NEAR(cabs(m->level[0].modal.pole[k].s - s.modal.pole[k].s), 0, 1e-12);
    /* More mass: lower frequencies, level after level. */
    for (int i = 1; i < 5; i++)
        CHECK(m->level[i].modal.pole[0].wn < m->level[i - 1].modal.pole[0].wn);
    stv_study_free(&s);
}

/* Every level's response as if made on its own: the levels that are the
 * study's own model (copied from its response, not made again) and the
 * others alike, bit for bit against stv_study_frf on the level's model. */
static void every_sweep_level_should_be_its_own_response(void)
{
    stv_study s = run_default();
    int copies = 0;
    for (int k = 0; k < STV_NSWEEPS; k++)
        for (int i = 0; i < s.sweep[k].nlevels; i++) {
            const stv_sweep_level *lv = &s.sweep[k].level[i];
            stv_modal md;
            stv_frf f;
            CHECK(stv_modal_analyze(&lv->model, &md, NULL) == 0);
            CHECK(!memcmp(&md, &lv->modal, sizeof md));
            CHECK(stv_study_frf(&lv->model, &md, s.wmax, s.cfg.frequency.points, &f, NULL) == 0);
            int same = f.n == lv->frf.n && f.points == lv->frf.points &&
                       !memcmp(f.omega, lv->frf.omega, f.points * sizeof *f.omega) &&
                       !memcmp(f.npeaks, lv->frf.npeaks, sizeof f.npeaks) &&
                       !memcmp(f.peaks, lv->frf.peaks, sizeof f.peaks);
            for (int j = 0; j < f.n && same; j++)
                same = !memcmp(f.amp[j], lv->frf.amp[j], f.points * sizeof(double)) &&
                       !memcmp(f.phase_deg[j], lv->frf.phase_deg[j], f.points * sizeof(double));
            CHECK_MSG(same, "sweep %s level %d", s.sweep[k].key, i + 1);
            const stv_frf *own = k >= STV_SWEEP_ABSORBER_STIFFNESS ? &s.frf_abs : &s.frf;
            copies += lv->frf.amp[0] != own->amp[0] &&
                      !memcmp(lv->frf.amp[0], own->amp[0], own->points * sizeof(double));
            stv_frf_free(&f);
        }
    /* m, kF, cF at × 1, kA at × 1, μ = 0.10: the study's own. */
    CHECK_MSG(copies == 5, "%d levels equal the study's own response", copies);
    stv_study_free(&s);
}

static void retuned_absorbers_should_each_cancel_the_primary(void)
{
    stv_study s = run_default();
    const stv_sweep *mu = &s.sweep[STV_SWEEP_ABSORBER_MASS];
    CHECK_NEAR(mu->level[0].factor, 0.05, 1e-15);
    CHECK_NEAR(mu->level[4].factor, 0.25, 1e-15);
    double bare = stv_frf_amplitude(&s.model, 0, s.omega);
    for (int i = 0; i < mu->nlevels; i++)
        CHECK(stv_frf_amplitude(&mu->level[i].model, 0, s.omega) < 1e-9 * bare);
    /* Detuned springs do not cancel. */
    const stv_sweep *ka = &s.sweep[STV_SWEEP_ABSORBER_STIFFNESS];
    CHECK(stv_frf_amplitude(&ka->level[0].model, 0, s.omega) > 1e-3 * bare);
    /* Two new resonances: the 3-DOF bounce response has one more peak. */
    CHECK(s.frf_abs.npeaks[0] >= s.frf.npeaks[0] + 1);
    stv_study_free(&s);
}

static void time_response_should_agree_with_its_ode_cross_check(void)
{
    stv_study s = run_default();
    CHECK(s.time.method == STV_TIME_ANALYTIC);
    CHECK(s.time.ode_deviation < 1e-6);
    CHECK(s.time_abs.ode_deviation < 1e-6);
    CHECK_NEAR(s.time_abs.x[2][0], 0.1, 1e-12); /* unstretched start: xA(0) = y0 − e θ0 */
    stv_study_free(&s);
}

static void sensitivity_sweeps_should_pass_through_nominal_with_slope_theta(void)
{
    stv_study s = run_default();
    for (int q = 0; q < 2; q++) {
        const stv_param_sweep *ps = &s.psweep[q];
        CHECK(ps->points == 41);
        CHECK_REL(ps->x[20], stv_param_get(&s.cfg.vehicle, ps->param), 1e-14);
        for (int i = 0; i < s.sens.nresults; i++) {
            const stv_sens_result *r = &s.sens.r[i];
            CHECK_REL(ps->R[i][20], r->value, 1e-8);
            /* The sweep's own central differences over ±2.5 % and ±5 %, Richardson-
             * extrapolated (error O(h⁴)), against the analytic θ. */
            double d1 = (ps->R[i][21] - ps->R[i][19]) / (ps->x[21] - ps->x[19]);
            double d2 = (ps->R[i][22] - ps->R[i][18]) / (ps->x[22] - ps->x[18]);
            double slope = (4 * d1 - d2) / 3;
            CHECK_MSG(fabs(slope - r->theta[ps->param]) <= 5e-3 * fabs(r->theta[ps->param]) + 1e-12,
                      "%s wrt %s: sweep slope %g, theta %g", r->key, stv_param_key(ps->param),
                      slope, r->theta[ps->param]);
        }
    }
    stv_study_free(&s);
}

/* With wheels (4 DOF: eight ωn/ζ results) the sweeps still carry both peaks,
 * and at the nominal they are the peaks the key results quote: the highest
 * peak of the figure FRF, refined. */
static void sensitivity_sweeps_should_keep_the_peaks_of_a_four_dof_vehicle(void)
{
    stv_config c;
    stv_error e = {0};
    CHECK_MSG(stv_config_load(&c, STV_TEST_DATA "/../../templates/vehicles/yamaha-mt07.ini", &e) ==
                  0,
              "%s", e.msg);
    stv_study s;
    CHECK_MSG(stv_study_run(&c, &s, &e) == 0, "%s", e.msg);
    CHECK(s.model.n == 4);
    for (int j = 0; j < 2; j++) {
        const char *key = j == 0 ? "peak_bounce" : "peak_pitch";
        int i = 0;
        while (i < s.sens.nresults && strcmp(s.sens.r[i].key, key)) i++;
        CHECK_MSG(i < s.sens.nresults, "%s missing from the sensitivities", key);
        if (i == s.sens.nresults) continue;
        const stv_peak *pk = stv_frf_highest_peak(&s.frf, j);
        CHECK(pk != NULL);
        if (!pk) continue;
        CHECK_REL(s.sens.r[i].value, pk->amplitude, 1e-9);
        for (int q = 0; q < 2; q++) {
            CHECK(s.psweep[q].R[i] != NULL);
            if (s.psweep[q].R[i]) CHECK_REL(s.psweep[q].R[i][20], pk->amplitude, 1e-8);
        }
    }
    stv_study_free(&s);
}

static void ride_should_be_analysed_and_references_compared(void)
{
    stv_study s = run_default();
    CHECK(s.ride.ok);
    CHECK(s.ride.response.rms_wk > 0 && isfinite(s.ride.response.rms_wk));
    /* The speed sweep at the configured speed reproduces the spectral RMS. */
    int iv = (int)s.cfg.road.speeds[0] - 1;
    int cls = s.cfg.road.road_class - 'A';
    CHECK_REL(s.ride.sweep.rms_wk[cls][iv], s.ride.response.rms_wk, 1e-9);
    /* The tuned damper beats the thesis's undamped absorber on the peak. */
    CHECK(s.ride.absorber_cmp.tuned_stats.peak < s.ride.absorber_cmp.undamped_stats.peak);
    /* The thesis vehicle is the study's own: only the other vehicles are references. */
    CHECK(s.nreferences >= 1);
    for (int i = 0; i < s.nreferences; i++)
        CHECK(strcmp(s.reference[i].file, "(built-in thesis case)") != 0);
    stv_study_free(&s);

    stv_config c;
    stv_config_default(&c);
    c.vehicle.rear_stiffness = -3000;
    stv_error e = {0};
    CHECK(stv_study_run(&c, &s, &e) == 0);
    CHECK(!s.ride.ok && strstr(s.ride.note, "unstable"));
    CHECK(!strcmp(s.reference[0].file, "(built-in thesis case)")); /* another vehicle now */
    stv_study_free(&s);
}

static void odd_systems_should_run_the_whole_study(void)
{
    static const struct {
        const char *what;
        double kf, cf, cr, mu;
    } cases[] = {
        {"zero front spring", 0, 45, 72, 0.1},      {"zero damping", 1062.8, 0, 0, 0.1},
        {"over-damped", 1062.8, 20000, 20000, 0.1}, {"no absorber", 1062.8, 45, 72, 0},
        {"negative spring", -3000, 45, 72, 0.1},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        stv_config c;
        stv_config_default(&c);
        c.vehicle.front_stiffness = cases[i].kf;
        c.vehicle.front_damping = cases[i].cf;
        c.vehicle.rear_damping = cases[i].cr;
        c.absorber.mass_ratio = cases[i].mu;
        stv_study s;
        stv_error e = {0};
        int rc = stv_study_run(&c, &s, &e);
        CHECK_MSG(rc == 0, "%s: %s", cases[i].what, e.msg);
        if (!rc) {
            stv_buf j = {0};
            CHECK(stv_results_json(&s, NULL, &j, NULL) == 0);
            cJSON *p = cJSON_Parse(j.data);
            CHECK_MSG(p != NULL, "%s: results.json does not parse", cases[i].what);
            cJSON_Delete(p);
            stv_buf_free(&j);
            stv_study_free(&s);
        }
    }
}

static void optimize_in_report_should_put_the_optimization_in_results_json(void)
{
    stv_config c;
    stv_error e = {0};
    CHECK_MSG(stv_config_load(&c, STV_TEST_DATA "/good/optimize_in_report.ini", &e) == 0, "%s",
              e.msg);
    CHECK(c.optimize.in_report == 1 && c.optimize.free_mask == 1u && c.optimize.starts == 2);
    CHECK(c.perturbation.absorber_retune == 1); /* the bool went to its own key */
    stv_study s;
    if (stv_study_run(&c, &s, &e)) {
        CHECK_MSG(0, "%s", e.msg);
        return;
    }
    CHECK(s.opt.run == 1 && s.opt.result.starts == 2 && s.opt.nscans == 1);
    /* Only kF moved. The nominal meets every constraint, so the optimum must
     * too, and be strictly better; it is interior in kF with no active
     * constraint, so J rises on either side of it. */
    const stv_opt_result *r = &s.opt.result;
    for (int k = 1; k < STV_OPT_NPARAM; k++) CHECK(r->params[k] == r->params0[k]);
    for (int k = 0; k < STV_OPT_NCON; k++) {
        if (!r->before.con_on[k]) continue;
        CHECK_MSG(r->before.g[k] <= 0, "nominal breaks constraint %d: g %g", k, r->before.g[k]);
        CHECK_MSG(r->after.g[k] <= 1e-6, "optimum breaks constraint %d: g %g", k, r->after.g[k]);
    }
    CHECK(r->feasible == 1);
    CHECK(r->after.objective < 0.99 * r->before.objective && r->improvement_pct > 1);
    CHECK(r->at_bound[0] == 0 && r->params[0] != r->params0[0]);
    for (int side = -1; side <= 1; side += 2) {
        stv_vehicle v = r->best;
        stv_opt_eval ev;
        stv_opt_param_set(&v, 0, r->params[0] * (1 + 0.02 * side));
        CHECK(stv_opt_evaluate(&s.opt.problem, &v, &ev, NULL) == 0);
        CHECK_MSG(ev.objective > r->after.objective, "J %.9g beside the optimum's %.9g",
                  ev.objective, r->after.objective);
    }
    CHECK(s.opt.after.points > 0 && s.opt.after.rms_wk > 0);
    stv_buf j = {0};
    CHECK(stv_results_json(&s, NULL, &j, NULL) == 0);
    cJSON *root = cJSON_Parse(j.data);
    const cJSON *o = cJSON_GetObjectItemCaseSensitive(root, "optimization");
    CHECK(cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(o, "run")));
    const cJSON *best = cJSON_GetObjectItemCaseSensitive(o, "best");
    const cJSON *kf = cJSON_GetObjectItemCaseSensitive(best, "front_stiffness");
    CHECK(cJSON_IsNumber(kf) &&
          fabs(kf->valuedouble - s.opt.result.params[0]) <= 1e-9 * s.opt.result.params[0]);
    CHECK(cJSON_IsNumber(cJSON_GetObjectItemCaseSensitive(o, "improvement_pct")));
    const cJSON *cfg = cJSON_GetObjectItemCaseSensitive(
        cJSON_GetObjectItemCaseSensitive(root, "config"), "optimize");
    CHECK(cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(cfg, "in_report")));
    cJSON_Delete(root);
    stv_buf_free(&j);
    stv_study_free(&s);

    /* Off (the default): a note saying how to turn it on, no best point. */
    stv_config_default(&c);
    if (stv_study_run(&c, &s, &e)) return;
    stv_buf k = {0};
    CHECK(stv_results_json(&s, NULL, &k, NULL) == 0);
    root = cJSON_Parse(k.data);
    o = cJSON_GetObjectItemCaseSensitive(root, "optimization");
    CHECK(cJSON_IsFalse(cJSON_GetObjectItemCaseSensitive(o, "run")));
    CHECK(!cJSON_GetObjectItemCaseSensitive(o, "best"));
    CHECK_STR_CONTAINS(cJSON_GetStringValue(cJSON_GetObjectItemCaseSensitive(o, "note")),
                       "in_report");
    cJSON_Delete(root);
    stv_buf_free(&k);
    stv_study_free(&s);
}

int main(void)
{
    stv_gsl_quiet();
    RUN(excitation_auto_should_be_the_first_undamped_frequency);
    RUN(sweeps_should_start_at_nominal_and_step_equally);
    RUN(every_sweep_level_should_be_its_own_response);
    RUN(retuned_absorbers_should_each_cancel_the_primary);
    RUN(time_response_should_agree_with_its_ode_cross_check);
    RUN(sensitivity_sweeps_should_pass_through_nominal_with_slope_theta);
    RUN(sensitivity_sweeps_should_keep_the_peaks_of_a_four_dof_vehicle);
    RUN(ride_should_be_analysed_and_references_compared);
    RUN(odd_systems_should_run_the_whole_study);
    RUN(optimize_in_report_should_put_the_optimization_in_results_json);
    return check_finish();
}
