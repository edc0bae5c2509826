/* results_json.c: results.json and the config echo, built with cJSON. */
#include "stv/results_json.h"

#include "stv/optimize.h"

#include "report/json_print.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* cJSON writes NaN and inf as null; say it on purpose, not by accident. */
static cJSON *num(double x)
{
    return isfinite(x) ? cJSON_CreateNumber(x) : cJSON_CreateNull();
}

static void add_num(cJSON *o, const char *k, double x)
{
    cJSON_AddItemToObject(o, k, num(x));
}

static cJSON *complex_pair(double complex z)
{
    cJSON *a = cJSON_CreateArray();
    cJSON_AddItemToArray(a, num(creal(z)));
    cJSON_AddItemToArray(a, num(cimag(z)));
    return a;
}

/* The config echo walks the study file's key table (src/study/config_keys.c),
 * so every key the reader knows is echoed, under its own name, with no
 * second list to keep in step. Values are SI as stored; a key read in the
 * axis unit (frequency max) says so in its name. */
static cJSON *key_json(const stv_config *c, const stv_config_key *k)
{
    const char *base = (const char *)c + k->offset;
    if (k->auto_offset >= 0 && *(const int *)((const char *)c + k->auto_offset))
        return cJSON_CreateString("auto");
    cJSON *a;
    switch (k->type) {
    case STV_CFG_DOUBLE:
        return num(*(const double *)base);
    case STV_CFG_INT:
        return num(*(const int *)base);
    case STV_CFG_UINT:
        return num(*(const unsigned *)base);
    case STV_CFG_NAME:
        return cJSON_CreateString(base);
    case STV_CFG_BOOL:
        return cJSON_CreateBool(*(const int *)base);
    case STV_CFG_UNIT:
        return cJSON_CreateString(*(const stv_freq_unit *)base == STV_UNIT_HZ ? "Hz" : "rad/s");
    case STV_CFG_CLASS: {
        char cls[2] = {*base, 0};
        return cJSON_CreateString(cls);
    }
    case STV_CFG_SPEEDS:
    case STV_CFG_WEIGHTS:
        a = cJSON_CreateArray();
        for (int i = 0; a && i < c->road.nspeeds; i++)
            cJSON_AddItemToArray(a, num(((const double *)base)[i]));
        return a;
    case STV_CFG_SPEED_LIST:
        a = cJSON_CreateArray();
        for (int i = 0; a && i < c->stability.nspeeds; i++)
            cJSON_AddItemToArray(a, num(((const double *)base)[i]));
        return a;
    case STV_CFG_FIGURES:
        return cJSON_CreateString(base);
    case STV_CFG_PAPER:
        return cJSON_CreateString(*(const int *)base ? "letter" : "A4");
    case STV_CFG_FORMATS: {
        char names[16];
        stv_config_formats_name(*(const int *)base, names);
        return cJSON_CreateString(names);
    }
    case STV_CFG_FREE:
        a = cJSON_CreateArray();
        for (int i = 0; a && i < STV_OPT_NPARAM; i++)
            if (*(const unsigned *)base & (1u << i))
                cJSON_AddItemToArray(a, cJSON_CreateString(stv_config_free_name(i)));
        return a;
    }
    return cJSON_CreateNull();
}

void *stv_config_to_json(const stv_config *c)
{
    stv_config defaults; /* for the keys echoed only when set (STV_CFG_QUIET_DEFAULT) */
    stv_config_default(&defaults);
    cJSON *root = cJSON_CreateObject(), *sec = NULL;
    const char *section = "";
    for (size_t i = 0; root && i < stv_config_key_count(); i++) {
        const stv_config_key *k = stv_config_key_at(i);
        /* An opt-in section is echoed (and digested) only when present, so a
         * study without it keeps its digest and results.json. */
        if (!c->stability.enabled && !strcmp(k->section, "stability")) continue;
        if (strcmp(k->section, section) != 0) {
            section = k->section;
            sec = cJSON_AddObjectToObject(root, section);
        }
        /* A key whose 0 means "not given" (the wheels) is echoed only when
         * given: a study without it keeps its digest and its bytes. */
        if ((k->flags & STV_CFG_ZERO_NONE) && *(const double *)((const char *)c + k->offset) == 0)
            continue;
        /* The figure file formats change no number and no pixel: not part of
         * the study (a PNG is the same bytes whether a PDF is written beside it). */
        if (k->type == STV_CFG_FORMATS) continue;
        /* Likewise an empty figure selection (all figures). */
        if (k->type == STV_CFG_FIGURES && !*((const char *)c + k->offset)) continue;
        if ((k->flags & STV_CFG_QUIET_DEFAULT) &&
            *(const int *)((const char *)c + k->offset) ==
                *(const int *)((const char *)&defaults + k->offset))
            continue;
        char name[64];
        snprintf(name, sizeof name, "%s%s", k->name, k->flags & STV_CFG_IN_UNIT ? "_rad_s" : "");
        cJSON_AddItemToObject(sec, name, key_json(c, k));
    }
    return root;
}

int stv_config_digest(const stv_config *cfg, char hex[STV_SHA256_HEX_SIZE])
{
    cJSON *j = stv_config_to_json(cfg);
    char *txt = j ? cJSON_PrintUnformatted(j) : NULL;
    cJSON_Delete(j);
    if (!txt) return STV_ERR_NOMEM;
    stv_sha256_hex(txt, strlen(txt), hex);
    free(txt);
    return 0;
}

static cJSON *matrix_json(const double (*a)[STV_MAX_DOF], int n)
{
    cJSON *rows = cJSON_CreateArray();
    for (int i = 0; i < n; i++) {
        cJSON *r = cJSON_CreateArray();
        for (int j = 0; j < n; j++) cJSON_AddItemToArray(r, num(a[i][j]));
        cJSON_AddItemToArray(rows, r);
    }
    return rows;
}

static const char *const coord_names[STV_NCOORDS] = {"bounce", "pitch", "front_wheel", "rear_wheel",
                                                     "absorber"};

static cJSON *peaks_json(const stv_frf *f)
{
    cJSON *o = cJSON_CreateObject();
    const stv_model shape = {.n = f->n}; /* which coordinate is which depends on n only */
    for (int j = 0; j < f->n; j++) {
        cJSON *a = cJSON_AddArrayToObject(o, coord_names[stv_model_coord(&shape, j)]);
        for (int k = 0; k < f->npeaks[j]; k++) {
            cJSON *p = cJSON_CreateObject();
            add_num(p, "frequency_rad_s", f->peaks[j][k].omega);
            add_num(p, "frequency_hz", f->peaks[j][k].omega / (2 * M_PI));
            add_num(p, "amplitude", f->peaks[j][k].amplitude);
            /* JSON has no inf: an undamped resonance says so instead. */
            if (isinf(f->peaks[j][k].amplitude)) cJSON_AddBoolToObject(p, "unbounded", 1);
            cJSON_AddItemToArray(a, p);
        }
    }
    return o;
}

/* The modal block shared by the nominal, absorber and every sweep level. */
static void add_modal(cJSON *o, const stv_modal *md)
{
    cJSON *poles = cJSON_AddArrayToObject(o, "poles");
    for (int k = 0; k < md->npoles; k++) cJSON_AddItemToArray(poles, complex_pair(md->pole[k].s));
    cJSON *wn = cJSON_AddArrayToObject(o, "natural_frequencies_rad_s");
    cJSON *wnhz = cJSON_AddArrayToObject(o, "natural_frequencies_hz");
    cJSON *z = cJSON_AddArrayToObject(o, "damping_ratios");
    cJSON *sh = cJSON_AddArrayToObject(o, "shape_ratios");
    /* Per mode k = k-th pole with Im s > 0; an over-damped mode has none: null. */
    for (int k = 0; k < md->n; k++) {
        const stv_pole *p = stv_modal_mode(md, k);
        cJSON_AddItemToArray(wn, p ? num(p->wn) : cJSON_CreateNull());
        cJSON_AddItemToArray(wnhz, p ? num(p->wn / (2 * M_PI)) : cJSON_CreateNull());
        cJSON_AddItemToArray(z, p ? num(p->zeta) : cJSON_CreateNull());
        cJSON_AddItemToArray(sh, p && md->n >= 2 ? num(creal(p->shape)) : cJSON_CreateNull());
    }
    if (md->n >= 4) { /* with wheels: which mode is wheel hop */
        cJSON *kinds = cJSON_AddArrayToObject(o, "mode_kinds");
        for (int k = 0; k < md->n; k++) {
            const stv_pole *p = stv_modal_mode(md, k);
            cJSON_AddItemToArray(kinds, p ? cJSON_CreateString(stv_mode_kind_name(p->kind))
                                          : cJSON_CreateNull());
        }
    }
    cJSON *un = cJSON_AddArrayToObject(o, "undamped_natural_frequencies_rad_s");
    for (int k = 0; k < md->n; k++) cJSON_AddItemToArray(un, num(md->undamped_wn[k]));
    cJSON *fl = cJSON_AddObjectToObject(o, "flags");
    cJSON_AddBoolToObject(fl, "unstable", md->flags & STV_MODAL_UNSTABLE);
    cJSON_AddBoolToObject(fl, "rigid_body", md->flags & STV_MODAL_RIGID);
    cJSON_AddBoolToObject(fl, "overdamped", md->flags & STV_MODAL_OVERDAMPED);
    cJSON_AddBoolToObject(fl, "repeated", md->flags & STV_MODAL_REPEATED);
    cJSON_AddBoolToObject(fl, "undamped", md->flags & STV_MODAL_UNDAMPED);
}

static cJSON *pole_table(const stv_modal *md)
{
    cJSON *a = cJSON_CreateArray();
    for (int k = 0; k < md->npoles; k++) {
        const stv_pole *p = &md->pole[k];
        cJSON *r = cJSON_CreateObject();
        cJSON_AddItemToObject(r, "pole", complex_pair(p->s));
        add_num(r, "natural_frequency_rad_s", p->wn);
        add_num(r, "natural_frequency_hz", p->wn / (2 * M_PI));
        add_num(r, "damping_ratio", p->zeta);
        add_num(r, "damped_frequency_rad_s", p->wd);
        add_num(r, "damped_frequency_hz", p->wd / (2 * M_PI));
        add_num(r, "time_constant_s", p->tau);
        cJSON_AddItemToObject(r, "shape_ratio", complex_pair(p->shape));
        cJSON *v = cJSON_AddArrayToObject(r, "eigenvector");
        for (int i = 0; i < md->npoles; i++) cJSON_AddItemToArray(v, complex_pair(md->v[k][i]));
        cJSON_AddItemToArray(a, r);
    }
    return a;
}

static cJSON *sweeps_json(const stv_study *s)
{
    cJSON *o = cJSON_CreateObject();
    for (int k = 0; k < STV_NSWEEPS; k++) {
        const stv_sweep *sw = &s->sweep[k];
        cJSON *sj = cJSON_AddObjectToObject(o, sw->key);
        cJSON_AddStringToObject(sj, "unit", sw->kind == STV_SWEEP_ABSORBER_MASS ? "kg" : sw->unit);
        cJSON *lv = cJSON_AddArrayToObject(sj, "levels");
        for (int i = 0; i < sw->nlevels; i++) {
            cJSON *l = cJSON_CreateObject();
            add_num(l, sw->kind == STV_SWEEP_ABSORBER_MASS ? "mass_ratio" : "factor",
                    sw->level[i].factor);
            add_num(l, "value", sw->level[i].value);
            add_modal(l, &sw->level[i].modal);
            cJSON_AddItemToObject(l, "peaks", peaks_json(&sw->level[i].frf));
            cJSON_AddItemToArray(lv, l);
        }
    }
    return o;
}

static cJSON *sensitivities_json(const stv_sensitivity *se)
{
    cJSON *o = cJSON_CreateObject();
    cJSON *par = cJSON_AddObjectToObject(o, "parameters");
    for (int p = 0; p < STV_NPARAMS; p++) {
        cJSON *pj = cJSON_AddObjectToObject(par, stv_param_key((stv_param)p));
        add_num(pj, "value", se->x[p]);
        add_num(pj, "uncertainty", se->ux[p]);
        cJSON_AddStringToObject(pj, "unit", stv_param_unit((stv_param)p));
    }
    cJSON *res = cJSON_AddArrayToObject(o, "results");
    for (int i = 0; i < se->nresults; i++) {
        const stv_sens_result *r = &se->r[i];
        cJSON *rj = cJSON_CreateObject();
        cJSON_AddStringToObject(rj, "result", r->key);
        cJSON_AddStringToObject(rj, "unit", r->unit);
        add_num(rj, "value", r->value);
        add_num(rj, "uncertainty", r->u);
        cJSON *th = cJSON_AddObjectToObject(rj, "theta");
        cJSON *fd = cJSON_AddObjectToObject(rj, "theta_central_difference");
        cJSON *S = cJSON_AddObjectToObject(rj, "normalized");
        for (int p = 0; p < STV_NPARAMS; p++) {
            add_num(th, stv_param_key((stv_param)p), r->theta[p]);
            add_num(fd, stv_param_key((stv_param)p), r->theta_fd[p]);
            add_num(S, stv_param_key((stv_param)p), r->S[p]);
        }
        cJSON_AddItemToArray(res, rj);
    }
    return o;
}

static cJSON *check_json(const stv_check *c)
{
    cJSON *o = cJSON_CreateObject();
    /* No verdict for another vehicle: null, not false (docs/report.md). */
    if (c->applies)
        cJSON_AddBoolToObject(o, "pass", c->failures == 0);
    else
        cJSON_AddNullToObject(o, "pass");
    cJSON *items = cJSON_AddArrayToObject(o, "items");
    for (int i = 0; i < c->nitems; i++) {
        const stv_check_item *it = &c->item[i];
        cJSON *j = cJSON_CreateObject();
        cJSON_AddStringToObject(j, "quantity", it->quantity);
        cJSON_AddStringToObject(j, "unit", it->unit);
        cJSON_AddStringToObject(j, "printed", it->printed);
        cJSON_AddStringToObject(j, "computed", it->computed);
        add_num(j, "deviation", it->deviation);
        cJSON_AddStringToObject(j, "measure", it->measure);
        add_num(j, "tolerance", it->tolerance);
        if (c->applies)
            cJSON_AddBoolToObject(j, "pass", it->pass);
        else
            cJSON_AddNullToObject(j, "pass");
        cJSON_AddItemToArray(items, j);
    }
    return o;
}

static cJSON *time_json(const stv_timeseries *ts)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "method", ts->method == STV_TIME_ANALYTIC ? "analytic" : "ode");
    add_num(o, "ode_deviation_of_peak", ts->ode_deviation);
    cJSON *pk = cJSON_AddObjectToObject(o, "peak_abs");
    const stv_model shape = {.n = ts->n};
    for (int j = 0; j < ts->n; j++) {
        double m = 0;
        for (size_t k = 0; k < ts->samples; k++) m = fmax(m, fabs(ts->x[j][k]));
        add_num(pk, coord_names[stv_model_coord(&shape, j)], m);
    }
    return o;
}

static const char *road_outputs[STV_ROAD_NOUT] = {
    "bounce_m",      "pitch_rad",         "rider_acceleration_m_s2", "front_stroke_m",
    "rear_stroke_m", "front_tyre_load_n", "rear_tyre_load_n"};

static cJSON *ride_json(const stv_ride *r)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddBoolToObject(o, "analysed", r->ok);
    if (!r->ok) {
        cJSON_AddStringToObject(o, "note", r->note);
        return o;
    }
    char cls[2] = {r->road.road_class, 0};
    cJSON_AddStringToObject(o, "road_class", cls);
    add_num(o, "speed_m_s", r->road.speed);
    cJSON *rms = cJSON_AddObjectToObject(o, "rms");
    for (int k = 0; k < STV_ROAD_NOUT; k++) add_num(rms, road_outputs[k], r->response.rms[k]);
    add_num(o, "comfort_aw_m_s2", r->response.rms_wk);
    /* Static loads, sag and the 3σ flags (docs/ride.md §4). */
    cJSON *st = cJSON_AddObjectToObject(o, "static");
    static const char *const side[2] = {"front", "rear"};
    for (int i = 0; i < 2; i++) {
        char k[48];
        snprintf(k, sizeof k, "%s_wheel_load_n", side[i]);
        add_num(st, k, r->statics.wheel_load[i]);
        snprintf(k, sizeof k, "%s_sag_m", side[i]);
        add_num(st, k, r->statics.sag[i]);
        snprintf(k, sizeof k, "%s_tyre_sag_m", side[i]);
        add_num(st, k, r->statics.tyre_sag[i]);
        snprintf(k, sizeof k, "%s_tyre_load_fraction", side[i]);
        add_num(st, k, r->response.rms[STV_ROAD_TYRE_FRONT + i] / r->statics.wheel_load[i]);
    }
    cJSON *fl = cJSON_AddObjectToObject(o, "flags");
    cJSON_AddBoolToObject(fl, "front_wheel_may_leave_ground", r->lift_off[0]);
    cJSON_AddBoolToObject(fl, "rear_wheel_may_leave_ground", r->lift_off[1]);
    cJSON_AddBoolToObject(fl, "front_stroke_beyond_travel", r->over_travel[0]);
    cJSON_AddBoolToObject(fl, "rear_stroke_beyond_travel", r->over_travel[1]);
    if (r->band_note[0]) cJSON_AddStringToObject(fl, "body_mode_outside_band", r->band_note);
    if (r->response_tmd.points) {
        cJSON *t = cJSON_AddObjectToObject(o, "tuned_mass_damper");
        const stv_absorber_tuning *tu = &r->absorber_cmp.tuned;
        add_num(t, "mass", tu->absorber.mass);
        add_num(t, "stiffness", tu->absorber.stiffness);
        add_num(t, "damping", tu->absorber.damping);
        add_num(t, "modal_mass", tu->modal_mass);
        add_num(t, "frequency_ratio", tu->f);
        add_num(t, "damping_ratio", tu->zeta);
        add_num(t, "comfort_aw_m_s2", r->response_tmd.rms_wk);
        add_num(t, "peak_bounce_m", r->absorber_cmp.tuned_stats.peak);
        add_num(t, "undamped_absorber_peak_bounce_m", r->absorber_cmp.undamped_stats.peak);
        add_num(t, "no_absorber_peak_bounce_m", r->absorber_cmp.none_stats.peak);
        add_num(t, "band_rms_bounce_m", r->absorber_cmp.tuned_stats.rms);
        add_num(t, "undamped_absorber_band_rms_bounce_m", r->absorber_cmp.undamped_stats.rms);
        /* The numerical min-max damper beside Den Hartog's. */
        const stv_absorber_comparison *c = &r->absorber_cmp;
        cJSON *mm = cJSON_AddObjectToObject(t, "minmax");
        add_num(mm, "stiffness", c->optimum.stiffness);
        add_num(mm, "damping", c->optimum.damping);
        add_num(mm, "peak_bounce_m", c->optimum_stats.peak);
        add_num(mm, "peak_frequency_rad_s", c->optimum_stats.peak_omega);
        add_num(mm, "band_rms_bounce_m", c->optimum_stats.rms);
        add_num(mm, "peak_change_vs_den_hartog", c->optimum_stats.peak / c->tuned_stats.peak - 1);
        add_num(mm, "band_rms_change_vs_den_hartog", c->optimum_stats.rms / c->tuned_stats.rms - 1);
    }
    cJSON *sw = cJSON_AddObjectToObject(o, "comfort_aw_vs_speed");
    for (int c = 0; c < STV_ROAD_CLASSES; c++) {
        char k[2] = {(char)('A' + c), 0};
        cJSON *a = cJSON_AddArrayToObject(sw, k);
        for (size_t i = 0; i < r->sweep.nspeeds; i++)
            cJSON_AddItemToArray(a, num(r->sweep.rms_wk[c][i]));
    }
    return o;
}

static cJSON *references_json(const stv_study *s)
{
    cJSON *a = cJSON_CreateArray();
    for (int i = 0; i < s->nreferences; i++) {
        const stv_reference *ref = &s->reference[i];
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "file", ref->file);
        cJSON_AddStringToObject(o, "vehicle", ref->cfg.vehicle.name);
        add_modal(o, &ref->modal);
        add_num(o, "comfort_aw_m_s2", ref->rms_wk);
        cJSON_AddItemToArray(a, o);
    }
    return a;
}

static cJSON *eval_json(const stv_opt_problem *p, const stv_opt_eval *e)
{
    cJSON *o = cJSON_CreateObject();
    add_num(o, "objective", e->objective);
    add_num(o, "comfort_m_s2", e->comfort);
    add_num(o, "road_holding", e->holding);
    cJSON *aw = cJSON_AddArrayToObject(o, "comfort_aw_m_s2");
    for (int j = 0; j < p->nspeeds; j++) cJSON_AddItemToArray(aw, num(e->aw[j]));
    add_num(o, "front_stroke_rms_m", e->stroke_rms[0]);
    add_num(o, "rear_stroke_rms_m", e->stroke_rms[1]);
    add_num(o, "front_tyre_load_ratio", e->tyre_ratio[0]);
    add_num(o, "rear_tyre_load_ratio", e->tyre_ratio[1]);
    add_num(o, "front_sag_m", e->sag[0]);
    add_num(o, "rear_sag_m", e->sag[1]);
    add_num(o, "lowest_body_frequency_hz", e->body_freq);
    cJSON *cs = cJSON_AddArrayToObject(o, "constraints");
    for (int k = 0; k < STV_OPT_NCON; k++) {
        if (!e->con_on[k]) continue;
        cJSON *c = cJSON_CreateObject();
        cJSON_AddStringToObject(c, "name", stv_opt_constraint_name(k));
        cJSON_AddStringToObject(c, "unit", stv_opt_constraint_unit(k));
        add_num(c, "value", e->con_value[k]);
        add_num(c, "limit", e->con_limit[k]);
        add_num(c, "margin", stv_opt_margin(e, k));
        cJSON_AddBoolToObject(c, "holds", e->g[k] <= 1e-6);
        cJSON_AddBoolToObject(c, "active", fabs(e->g[k]) <= 1e-6);
        cJSON_AddItemToArray(cs, c);
    }
    return o;
}

void *stv_opt_result_to_json(const stv_opt_problem *p, const stv_opt_result *r)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "objective", stv_opt_objective_name(p->objective));
    add_num(o, "comfort_weight", p->comfort_weight);
    cJSON *best = cJSON_AddObjectToObject(o, "best");
    cJSON *nom = cJSON_AddObjectToObject(o, "nominal");
    cJSON *fr = cJSON_AddArrayToObject(o, "free");
    cJSON *bd = cJSON_AddArrayToObject(o, "on_bounds");
    for (int i = 0; i < STV_OPT_NPARAM; i++) {
        add_num(best, stv_opt_param_name(i), r->params[i]);
        add_num(nom, stv_opt_param_name(i), r->params0[i]);
        if (p->free_mask & (1u << i))
            cJSON_AddItemToArray(fr, cJSON_CreateString(stv_opt_param_name(i)));
        if (r->at_bound[i]) {
            cJSON *b = cJSON_CreateObject();
            cJSON_AddStringToObject(b, "parameter", stv_opt_param_name(i));
            cJSON_AddStringToObject(b, "bound", r->at_bound[i] < 0 ? "lower" : "upper");
            add_num(b, "value", r->params[i]);
            cJSON_AddStringToObject(b, "unit", stv_opt_param_unit(i));
            cJSON_AddItemToArray(bd, b);
        }
    }
    cJSON_AddBoolToObject(o, "feasible", r->feasible);
    cJSON_AddItemToObject(o, "before", eval_json(p, &r->before));
    cJSON_AddItemToObject(o, "after", eval_json(p, &r->after));
    add_num(o, "improvement_pct", r->improvement_pct);
    add_num(o, "starts", r->starts);
    add_num(o, "starts_at_same_optimum", r->same_optimum);
    add_num(o, "best_start", r->best_start);
    add_num(o, "evaluations", (double)r->evaluations);
    return o;
}

/* The optimization stage: present whenever it ran; otherwise why not. */
static cJSON *optimization_json(const stv_opt_study *os)
{
    if (!os->run) {
        cJSON *o = cJSON_CreateObject();
        cJSON_AddBoolToObject(o, "run", 0);
        cJSON_AddStringToObject(o, "note", os->note);
        return o;
    }
    cJSON *o = stv_opt_result_to_json(&os->problem, &os->result);
    cJSON_AddBoolToObject(o, "run", 1);
    add_num(o, "comfort_aw_on_ride_road_m_s2", os->after.rms_wk);
    if (os->has_2dof) {
        cJSON *t = cJSON_AddObjectToObject(o, "two_dof");
        cJSON *b = cJSON_AddObjectToObject(t, "best");
        for (int i = 0; i < STV_OPT_NPARAM; i++)
            add_num(b, stv_opt_param_name(i), os->result_2dof.params[i]);
        add_num(t, "objective_on_2dof", os->result_2dof.after.objective);
        add_num(t, "objective_on_4dof", os->eval_2dof_on_4dof.objective);
        add_num(t, "nominal_objective_on_2dof", os->result_2dof.before.objective);
    }
    return o;
}

static cJSON *matrix2_json(const double a[2][2])
{
    cJSON *rows = cJSON_CreateArray();
    for (int i = 0; i < 2; i++) {
        cJSON *r = cJSON_CreateArray();
        for (int j = 0; j < 2; j++) cJSON_AddItemToArray(r, num(a[i][j]));
        cJSON_AddItemToArray(rows, r);
    }
    return rows;
}

/* [stability]: crossing speeds (null when not in 0 .. speed_max), the four
 * matrices, and the eigenvalues at each report speed in track order: weave,
 * weave, capsize, castering (docs/stability.md). */
static cJSON *stability_json(const stv_study_stability *st)
{
    cJSON *o = cJSON_CreateObject();
    add_num(o, "weave_speed_m_s", st->st.weave_speed);
    add_num(o, "capsize_speed_m_s", st->st.capsize_speed);
    cJSON *m = cJSON_AddObjectToObject(o, "matrices");
    cJSON_AddItemToObject(m, "M", matrix2_json(st->st.w.M));
    cJSON_AddItemToObject(m, "C1", matrix2_json(st->st.w.C1));
    cJSON_AddItemToObject(m, "K0", matrix2_json(st->st.w.K0));
    cJSON_AddItemToObject(m, "K2", matrix2_json(st->st.w.K2));
    cJSON *a = cJSON_AddArrayToObject(o, "at_speeds");
    for (int i = 0; i < st->nspeeds; i++) {
        cJSON *e = cJSON_CreateObject();
        add_num(e, "speed_m_s", st->speeds[i]);
        cJSON *ev = cJSON_AddArrayToObject(e, "eigenvalues");
        for (int k = 0; k < STV_STABILITY_TRACKS; k++)
            cJSON_AddItemToArray(ev, complex_pair(st->ev[i][k]));
        cJSON_AddItemToArray(a, e);
    }
    return o;
}

int stv_results_json(const stv_study *s, const stv_check *check, stv_buf *out, stv_error *err)
{
    cJSON *root = cJSON_CreateObject();
    if (!root) return stv_error_set(err, STV_ERR_NOMEM, "out of memory for results.json");
    cJSON_AddStringToObject(root, "software", "stv " STV_VERSION);
    char digest[STV_SHA256_HEX_SIZE] = "";
    if (stv_config_digest(&s->cfg, digest)) { /* an empty digest would pass for a study's */
        cJSON_Delete(root);
        return stv_error_set(err, STV_ERR_NOMEM, "out of memory for the config digest");
    }
    cJSON_AddStringToObject(root, "config_digest", digest);
    cJSON_AddStringToObject(root, "vehicle", s->cfg.vehicle.name);
    cJSON_AddStringToObject(
        root, "convention",
        "ISO 8855: z up, pitch positive nose-down; front deflection y - a*theta");
    add_num(root, "excitation_frequency_rad_s", s->omega);
    cJSON_AddBoolToObject(root, "excitation_frequency_fallback", s->omega_fallback);
    add_num(root, "frequency_axis_max_rad_s", s->wmax);
    cJSON *mats = cJSON_AddObjectToObject(root, "matrices");
    cJSON_AddItemToObject(mats, "M", matrix_json(s->model.M, s->model.n));
    cJSON_AddItemToObject(mats, "C", matrix_json(s->model.C, s->model.n));
    cJSON_AddItemToObject(mats, "K", matrix_json(s->model.K, s->model.n));
    add_modal(root, &s->modal);
    cJSON_AddItemToObject(root, "pole_table", pole_table(&s->modal));
    cJSON_AddItemToObject(root, "peaks", peaks_json(&s->frf));
    cJSON_AddItemToObject(root, "time_response", time_json(&s->time));

    cJSON *ab = cJSON_AddObjectToObject(root, "absorber");
    add_num(ab, "mass", s->absorber.mass);
    add_num(ab, "stiffness", s->absorber.stiffness);
    add_num(ab, "damping", s->absorber.damping);
    add_num(ab, "position", s->absorber.position);
    add_num(ab, "primary_bounce_at_excitation",
            stv_frf_amplitude(&s->model_abs, STV_DOF_BOUNCE, s->omega));
    add_num(ab, "bare_bounce_at_excitation",
            stv_frf_amplitude(&s->model, STV_DOF_BOUNCE, s->omega));
    add_modal(ab, &s->modal_abs);
    cJSON_AddItemToObject(ab, "peaks", peaks_json(&s->frf_abs));
    if (s->time_abs.n) cJSON_AddItemToObject(ab, "time_response", time_json(&s->time_abs));

    cJSON_AddItemToObject(root, "sweeps", sweeps_json(s));
    cJSON_AddItemToObject(root, "sensitivities", sensitivities_json(&s->sens));
    cJSON_AddItemToObject(root, "ride", ride_json(&s->ride));
    cJSON_AddItemToObject(root, "references", references_json(s));
    cJSON_AddItemToObject(root, "optimization", optimization_json(&s->opt));
    if (s->stab.run) cJSON_AddItemToObject(root, "stability", stability_json(&s->stab));
    if (check) cJSON_AddItemToObject(root, "thesis_check", check_json(check));
    cJSON_AddItemToObject(root, "config", stv_config_to_json(&s->cfg));

    /* cJSON_Print's bytes, without its printf and sscanf per number
     * (report/json_print.h): 14.5 M of 17.4 M instructions were printing. */
    const int bad = stv__json_print(root, out);
    cJSON_Delete(root);
    stv_buf_addc(out, '\n');
    if (bad) return stv_error_set(err, STV_ERR_NUMERIC, "results.json: an item cJSON cannot print");
    return stv_buf_failed(out) ? stv_error_set(err, STV_ERR_NOMEM, "out of memory for results.json")
                               : 0;
}
