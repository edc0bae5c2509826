/* key_results.c: the key results of a study as rows, from the study, the thesis check and the
 * drift; report.html's box and `stv compare` read the same rows.
 *
 * Adding a row (tyre-load margins, wheel hop, weave and capsize speeds, ...):
 *   1. write a builder `static void key_xyz(const stv_report_input *in, stv__key_rows *k)`
 *      that calls key_num() for a number or key_badge() for words, once per row, with a
 *      stable id, its group heading, and the anchor of the section it summarizes;
 *   2. list it in `builders[]` below, where it belongs in the box.
 * Rows of one group must follow each other (the box puts one heading over them). */
#include "report/key_results.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "report/report_tables.h"

/* A new row, value NaN; NULL once the list is full (the row is dropped). */
static stv__key_row *key_add(stv__key_rows *k, const char *group, const char *href, const char *id,
                             const char *label)
{
    if (k->n >= STV__KEY_MAX) return NULL;
    stv__key_row *r = &k->row[k->n++];
    memset(r, 0, sizeof *r);
    snprintf(r->id, sizeof r->id, "%s", id);
    snprintf(r->group, sizeof r->group, "%s", group);
    snprintf(r->label, sizeof r->label, "%s", label);
    r->value = NAN;
    r->href = href;
    return r;
}

/* A number in its display unit; note may be NULL. */
static stv__key_row *key_num(stv__key_rows *k, const char *group, const char *href, const char *id,
                             const char *label, double value, const char *unit, int sig,
                             const char *note)
{
    stv__key_row *r = key_add(k, group, href, id, label);
    if (!r) return NULL;
    r->value = value;
    r->sig = sig;
    snprintf(r->unit, sizeof r->unit, "%s", unit);
    snprintf(r->note, sizeof r->note, "%s", note ? note : "");
    return r;
}

/* Words rather than a number: a verdict (cls "pass"/"fail") or "n/a" (cls "na"). */
static stv__key_row *key_badge(stv__key_rows *k, const char *group, const char *href,
                               const char *id, const char *label, const char *cls, const char *text)
{
    stv__key_row *r = key_add(k, group, href, id, label);
    if (!r) return NULL;
    snprintf(r->cls, sizeof r->cls, "%s", cls);
    snprintf(r->text, sizeof r->text, "%s", text);
    return r;
}

static void key_warnings(const stv_report_input *in, stv__key_rows *k)
{
    stv_tval *tmp = stv_tval_list();
    stv__rpt_warnings(in->study, tmp);
    const size_t n = stv_tval_count(tmp);
    stv_tval_free(tmp);
    if (!n) return;
    char text[48];
    snprintf(text, sizeof text, "⚠ %zu warning%s", n, n == 1 ? "" : "s");
    key_badge(k, "Verdicts", "#warnings", "warnings", "system", "fail", text);
}

static void key_modes(const stv_report_input *in, stv__key_rows *k)
{
    const stv_study *s = in->study;
    const char *unit = stv__rpt_freq_unit(s);
    if (s->modal.nmodes == 0)
        key_badge(k, "Modes", "#modal", "modes", "oscillatory modes", "na", "none");
    for (int m = 0; m < s->modal.nmodes; m++) {
        const stv_pole *p = stv_modal_mode(&s->modal, m);
        char id[48], label[96];
        snprintf(id, sizeof id, "mode%d-f", m + 1);
        /* With wheels, which mode is which (bounce, pitch, wheel hop), as
         * the tables say it; the kind alone keeps the label on one line. */
        char name[48];
        if (s->modal.n >= 4)
            snprintf(name, sizeof name, "%s", stv_mode_kind_name(p->kind));
        else
            snprintf(name, sizeof name, "mode %d", m + 1);
        snprintf(label, sizeof label, "%s frequency", name);
        stv__key_row *r =
            key_num(k, "Modes", "#modal", id, label, stv__rpt_freq(s, p->wn), unit, 4, NULL);
        if (r) r->tag = stv_mode_kind_name(p->kind);
        snprintf(id, sizeof id, "mode%d-zeta", m + 1);
        snprintf(label, sizeof label, "%s damping ratio ζ", name);
        r = key_num(k, "Modes", "#modal", id, label, p->zeta, "", 3, NULL);
        if (r) r->tag = stv_mode_kind_name(p->kind);
    }
}

static void key_peaks(const stv_report_input *in, stv__key_rows *k)
{
    const stv_study *s = in->study;
    static const char *const id[2] = {"peak-bounce", "peak-pitch"};
    static const char *const label[2] = {"highest bounce peak |y|", "highest pitch peak |θ|"};
    for (int j = 0; j < 2; j++) {
        const stv_peak *pk = stv_frf_highest_peak(&s->frf, j);
        if (!pk) {
            key_badge(k, "Response to the force F0", "#frequency", id[j], label[j], "na",
                      "no resonance peak");
            continue;
        }
        char at[STV__RPT_NUM], note[160];
        stv__rpt_fmt_num(at, sizeof at, stv__rpt_freq(s, pk->omega), 4);
        snprintf(note, sizeof note, "at %s %s", at, stv__rpt_freq_unit(s));
        key_num(k, "Response to the force F0", "#frequency", id[j], label[j],
                pk->amplitude * stv__rpt_amp_scale(j), stv__rpt_amp_unit(j), 4, note);
    }
}

static void key_comfort(const stv_report_input *in, stv__key_rows *k)
{
    const stv_study *s = in->study;
    const stv_config *c = &s->cfg;
    if (!s->ride.ok) {
        key_badge(k, "Ride comfort (ISO 2631-1)", "#ride", "aw", "a_w", "na", "not analysed");
        return;
    }
    char group[32];
    snprintf(group, sizeof group, "Ride comfort, road class %c", c->road.road_class);
    for (int i = 0; i < c->road.nspeeds; i++) {
        char id[48], label[96];
        snprintf(id, sizeof id, "aw-%g", c->road.speeds[i]);
        snprintf(label, sizeof label, "a_w at %g m/s", c->road.speeds[i]);
        key_num(k, group, "#ride-rms", id, label, s->ride.speed_aw[i], "m/s²", 3,
                stv_comfort_reaction(s->ride.speed_aw[i]));
    }
}

/* The RMS stroke limit against the worst stroke over the configured speeds. */
static void key_strokes(const stv_report_input *in, stv__key_rows *k)
{
    const stv_study *s = in->study;
    const stv_config *c = &s->cfg;
    if (!s->ride.ok) return;
    static const char *const side[2] = {"front", "rear"};
    const double limit = c->optimize.stroke_limit;
    for (int q = 0; q < 2; q++) {
        int worst = 0;
        for (int i = 1; i < c->road.nspeeds; i++)
            if (s->ride.speed_stroke[i][q] > s->ride.speed_stroke[worst][q]) worst = i;
        const double stroke = s->ride.speed_stroke[worst][q];
        char id[48], label[96], rms[STV__RPT_NUM], lim[STV__RPT_NUM], note[160];
        snprintf(id, sizeof id, "stroke-margin-%s", side[q]);
        snprintf(label, sizeof label, "%s stroke margin", side[q]);
        stv__rpt_fmt_num(rms, sizeof rms, stroke * 1e3, 3);
        stv__rpt_fmt_val(lim, sizeof lim, limit * 1e3, 4);
        snprintf(note, sizeof note, "RMS %s of %s mm, at %g m/s", rms, lim, c->road.speeds[worst]);
        stv__key_row *r = key_num(k, "Suspension stroke", "#ride-rms", id, label,
                                  (limit - stroke) * 1e3, "mm", 3, note);
        if (r) snprintf(r->cls, sizeof r->cls, "%s", limit - stroke < 0 ? "fail" : "pass");
    }
}

/* Road holding: RMS dynamic tyre load against the static wheel load (the
 * ride speed), and the static sag (docs/ride.md §4). */
static void key_tyres(const stv_report_input *in, stv__key_rows *k)
{
    const stv_ride *rd = &in->study->ride;
    if (!rd->ok) return;
    static const char *const side[2] = {"front", "rear"};
    const char *g = "Road holding and sag";
    for (int q = 0; q < 2; q++) {
        char id[48], label[96], note[160], n[STV__RPT_NUM];
        const double load = rd->response.rms[STV_ROAD_TYRE_FRONT + q];
        snprintf(id, sizeof id, "tyre-load-%s", side[q]);
        snprintf(label, sizeof label, "%s RMS dynamic tyre load / static", side[q]);
        stv__rpt_fmt_num(n, sizeof n, load, 3);
        snprintf(note, sizeof note, "%s N at %g m/s%s", n, rd->road.speed,
                 rd->lift_off[q] ? "; wheel may leave the ground (3σ > static)" : "");
        stv__key_row *r = key_num(k, g, "#ride-static", id, label,
                                  100 * load / rd->statics.wheel_load[q], "%", 3, note);
        if (r) snprintf(r->cls, sizeof r->cls, "%s", rd->lift_off[q] ? "fail" : "pass");
    }
    for (int q = 0; q < 2; q++) {
        char id[48], label[96];
        snprintf(id, sizeof id, "sag-%s", side[q]);
        snprintf(label, sizeof label, "%s static sag", side[q]);
        key_num(k, g, "#ride-static", id, label, 1e3 * rd->statics.sag[q], "mm", 3, NULL);
    }
}

static void key_optimization(const stv_report_input *in, stv__key_rows *k)
{
    const stv_opt_study *o = &in->study->opt;
    const char *g = "Optimization";
    if (!o->run) {
        key_badge(k, g, "#ride", "opt", "optimization", "na", "not run");
        return;
    }
    const stv_opt_result *r = &o->result;
    char pct[STV__RPT_NUM], from[STV__RPT_NUM], note[160];
    stv__rpt_fmt_pct(pct, sizeof pct, r->after.objective / r->before.objective - 1);
    stv__rpt_fmt_num(from, sizeof from, r->before.objective, 4);
    snprintf(note, sizeof note, "%s from %s", pct, from);
    key_num(k, g, "#ride-optimization", "opt-J", "objective J (weighted a_w)", r->after.objective,
            "m/s²", 4, note);
    /* The freed parameters' changes in one row: the optimum values are in the section. */
    char text[96] = "";
    size_t len = 0;
    for (int i = 0; i < STV_OPT_NPARAM && len < sizeof text; i++) {
        if (!((o->problem.free_mask >> i) & 1)) continue;
        stv__rpt_fmt_pct(pct, sizeof pct,
                         r->params0[i] != 0 ? r->params[i] / r->params0[i] - 1 : 0);
        len += (size_t)snprintf(text + len, sizeof text - len, "%s%s %s", len ? ", " : "",
                                stv_opt_param_short(i), pct);
    }
    key_badge(k, g, "#ride-optimization", "opt-params", "parameter changes", "", text);
}

static void key_verdicts(const stv_report_input *in, stv__key_rows *k)
{
    char text[96];
    if (in->check) {
        const stv_check *c = in->check;
        if (!c->applies)
            snprintf(text, sizeof text, "n/a: not the thesis vehicle");
        else if (c->failures)
            snprintf(text, sizeof text, "✗ %d of %d outside tolerance", c->failures, c->nitems);
        else
            snprintf(text, sizeof text, "✓ %d of %d within tolerance", c->nitems, c->nitems);
        key_badge(k, "Verdicts", "#check", "thesis-check", "thesis check",
                  !c->applies   ? "na"
                  : c->failures ? "fail"
                                : "pass",
                  text);
    }
    if (in->drift) {
        const stv_drift *d = in->drift;
        const int bad = d->beyond > 0; /* one-sided keys count as drift */
        if (bad)
            snprintf(text, sizeof text, "✗ %d drift (%d of them one-sided keys)", d->beyond,
                     d->missing);
        else
            snprintf(text, sizeof text, "✓ no drift (%d compared)", d->compared);
        key_badge(k, "Verdicts", "#drift", "drift", "drift against the baseline",
                  bad ? "fail" : "pass", text);
    }
}

/* [stability] only: the weave and capsize speeds as one verdict, the range
 * between them (the box must stay on a phone's first screen; each speed is
 * in the section's table). Placed just before key_verdicts: one group. */
static void key_stability(const stv_report_input *in, stv__key_rows *k)
{
    const stv_study_stability *sb = &in->study->stab;
    if (!sb->run) return;
    const stv_stability *st = &sb->st;
    char text[128], a[STV__RPT_NUM], b[STV__RPT_NUM];
    if (st->stable) {
        stv__rpt_fmt_num(a, sizeof a, st->stable_lo, 4);
        stv__rpt_fmt_num(b, sizeof b, st->stable_hi, 4);
        snprintf(text, sizeof text, "✓ %s–%s%s m/s", a, st->stable_open ? "≥ " : "", b);
    } else {
        stv__rpt_fmt_num(b, sizeof b, st->speed[st->points - 1], 4);
        snprintf(text, sizeof text, "✗ none in 0–%s m/s", b);
    }
    key_badge(k, "Verdicts", "#stability-speeds", "self-stable",
              "self-stable: weave to capsize speed", st->stable ? "pass" : "fail", text);
    /* The speeds themselves, for `stv compare` (NaN: none in 0 .. speed_max). */
    static const char *const id[2] = {"weave-speed", "capsize-speed"};
    static const char *const label[2] = {"weave speed (weave turns stable)",
                                         "capsize speed (capsize turns unstable)"};
    const double v[2] = {st->weave_speed, st->capsize_speed};
    for (int j = 0; j < 2; j++) {
        stv__key_row *r = isnan(v[j]) ? key_badge(k, "Verdicts", "#stability-speeds", id[j],
                                                  label[j], "na", "none in range")
                                      : key_num(k, "Verdicts", "#stability-speeds", id[j], label[j],
                                                v[j], "m/s", 4, NULL);
        if (r) r->detail = 1;
    }
}

typedef void (*key_builder)(const stv_report_input *in, stv__key_rows *k);

/* The box, in order. */
static const key_builder builders[] = {
    key_modes,        key_peaks,     key_comfort,  key_strokes,  key_tyres,
    key_optimization, key_stability, key_verdicts, key_warnings,
};

void stv__key_results(const stv_report_input *in, stv__key_rows *out)
{
    out->n = 0;
    for (size_t b = 0; b < sizeof builders / sizeof builders[0]; b++) builders[b](in, out);
}

void stv__key_value_text(const stv__key_row *r, char *buf, size_t n)
{
    if (isnan(r->value)) {
        snprintf(buf, n, "%s", r->text[0] ? r->text : "—");
        return;
    }
    char v[STV__RPT_NUM];
    stv__rpt_fmt_num(v, sizeof v, r->value, r->sig);
    snprintf(buf, n, "%s%s%s", v, r->unit[0] ? " " : "", r->unit);
}

void stv__key_results_values(const stv__key_rows *k, stv_tval *root)
{
    stv_tval *groups = stv_tval_set_list(root, "keys"), *rows = NULL;
    const char *last = NULL; /* the group of the last row shown */
    for (int i = 0; i < k->n; i++) {
        const stv__key_row *r = &k->row[i];
        if (r->detail) continue;
        if (!last || strcmp(r->group, last) != 0) {
            last = r->group;
            stv_tval *g = stv_tval_list_push_object(groups);
            stv_tval_set_str(g, "group", r->group);
            rows = stv_tval_set_list(g, "rows");
        }
        char value[160];
        stv__key_value_text(r, value, sizeof value);
        stv_tval *o = stv_tval_list_push_object(rows);
        stv_tval_set_str(o, "label", r->label);
        stv_tval_set_str(o, "value", value);
        stv_tval_set_str(o, "note", r->note);
        stv_tval_set_str(o, "cls", r->cls);
        stv_tval_set_str(o, "vcls", isnan(r->value) ? "key-text" : "key-num");
        stv_tval_set_str(o, "href", r->href ? r->href : "");
    }
}
