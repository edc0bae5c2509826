/* report_tables_ride.c: the section beyond the thesis: ride on an ISO 8608 road, the damped
 * absorber, the reference vehicles, the optimization. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "report/report_tables.h"

/* A row "name | value | unit" of a two-column fact table; given = 1 for a
 * setting (no trailing zeros), 0 for a computed value. */
static void fact_row(stv__rpt_table *t, const char *name, double v, int sig, const char *unit,
                     int given)
{
    stv_tval *r = stv__rpt_table_row(t, "");
    stv__rpt_cell_head(r, name);
    if (given)
        stv__rpt_cell_val(r, v, sig);
    else
        stv__rpt_cell_num(r, v, sig);
    stv__rpt_cell(r, unit);
}

static void value_row(stv__rpt_table *t, const char *name, double v, int sig, const char *unit)
{
    fact_row(t, name, v, sig, unit, 0);
}

static void given_row(stv__rpt_table *t, const char *name, double v, int sig, const char *unit)
{
    fact_row(t, name, v, sig, unit, 1);
}

static double wheelbase_of(const stv_study *s)
{
    const stv_vehicle *v = &s->cfg.vehicle;
    return s->ride.road.wheelbase > 0 ? s->ride.road.wheelbase : v->cg_to_front + v->cg_to_rear;
}

static void road_table(stv_tval *tables, const stv_study *s)
{
    const stv_road_case *rc = &s->ride.road;
    double gd0 = NAN;
    stv_iso8608_gd0(rc->road_class, &gd0, NULL);
    stv__rpt_table t = stv__rpt_table_new(tables, "ride-road", "The road case");
    stv_tval_set_str(t.obj, "heading", "Ride on an ISO 8608 road");
    stv__rpt_table_col(&t, "quantity", 0);
    stv__rpt_table_col(&t, "value", 1);
    stv__rpt_table_col(&t, "unit", 0);
    char cls[48];
    snprintf(cls, sizeof cls, "%c", rc->road_class);
    stv_tval *r = stv__rpt_table_row(&t, "");
    stv__rpt_cell_head(r, "road class (ISO 8608)");
    stv__rpt_cell_numtext(r, cls);
    stv__rpt_cell(r, "");
    given_row(&t, "Gd(n0) at n0 = 0.1 cycles/m (geometric mean of the class)", gd0, 4, "m³");
    given_row(&t, "speed V", rc->speed, 4, "m/s");
    given_row(&t, "wheelbase L (rear input delayed by L/V)", wheelbase_of(s), 4, "m");
    given_row(&t, "rider position d, forward of the CG", rc->rider_position, 4, "m");
    given_row(&t, "integration band, from", rc->f_min, 4, "Hz");
    given_row(&t, "integration band, to", rc->f_max, 4, "Hz");
    stv__rpt_table_note(&t,
                        "ISO 8608 classes at the geometric mean of each class: A = 16×10⁻⁶ m³, "
                        "×4 per class, H = 262144×10⁻⁶ m³; some tools use the class upper limits "
                        "(twice these). Gd(n) = Gd(n0) (n/n0)⁻², in time G(f) = Gd(f/V)/V.");
}

static void rms_table(stv_tval *tables, const stv_study *s)
{
    const stv_road_response *a = &s->ride.response, *b = &s->ride.response_tmd;
    const int tmd = b->points > 0;
    stv__rpt_table t = stv__rpt_table_new(tables, "ride-rms", "RMS responses on the road");
    stv__rpt_table_col(&t, "response", 0);
    stv__rpt_table_col(&t, "vehicle alone", 1);
    if (tmd) stv__rpt_table_col(&t, "with tuned mass damper", 1);
    stv__rpt_table_col(&t, "unit", 0);
    static const char *const name[STV_ROAD_NOUT] = {"bounce y",
                                                    "pitch θ",
                                                    "rider vertical acceleration",
                                                    "front suspension stroke",
                                                    "rear suspension stroke",
                                                    "front dynamic tyre load",
                                                    "rear dynamic tyre load"};
    static const double scale[STV_ROAD_NOUT] = {1e3, 1e3, 1, 1e3, 1e3, 1, 1};
    static const char *const unit[STV_ROAD_NOUT] = {"mm", "mrad", "m/s²", "mm", "mm", "N", "N"};
    for (int k = 0; k < STV_ROAD_NOUT; k++) {
        stv_tval *r = stv__rpt_table_row(&t, "");
        stv__rpt_cell_head(r, name[k]);
        stv__rpt_cell_num(r, a->rms[k] * scale[k], 4);
        if (tmd) stv__rpt_cell_num(r, b->rms[k] * scale[k], 4);
        stv__rpt_cell(r, unit[k]);
        if (k != STV_ROAD_ACCEL) continue;
        r = stv__rpt_table_row(&t, "");
        stv__rpt_cell_head(r, "ISO 2631-1 Wk-weighted acceleration a_w");
        stv__rpt_cell_num(r, a->rms_wk, 4);
        if (tmd) stv__rpt_cell_num(r, b->rms_wk, 4);
        stv__rpt_cell(r, "m/s²");
        r = stv__rpt_table_row(&t, "");
        stv__rpt_cell_head(r, "comfort reaction (ISO 2631-1 Annex C)");
        stv__rpt_cell_numtext(r, stv_comfort_reaction(a->rms_wk));
        if (tmd) stv__rpt_cell_numtext(r, stv_comfort_reaction(b->rms_wk));
        stv__rpt_cell(r, "");
    }
    stv__rpt_table_note(
        &t, "Spectral: ∫|H|²G df over the band; a_w weights the acceleration with "
            "ISO 2631-1 Wk (vertical, seated). Comfort reactions: < 0.315 not "
            "uncomfortable, 0.315–0.63 a little, 0.5–1 fairly, 0.8–1.6 uncomfortable, "
            "1.25–2.5 very, > 2 extremely uncomfortable (m/s²; where ranges overlap, the higher).");
}

/* When and why the min-max damper differs from Den Hartog's. */
static void minmax_facts(stv__rpt_section *sec, const stv_study *s)
{
    const stv_absorber_comparison *c = &s->ride.absorber_cmp;
    const double gain = c->optimum_stats.peak / c->tuned_stats.peak - 1;
    char p0[STV__RPT_NUM], p1[STV__RPT_NUM], g[STV__RPT_NUM], r[STV__RPT_NUM];
    stv__rpt_fmt_num(p0, sizeof p0, c->tuned_stats.peak, 4);
    stv__rpt_fmt_num(p1, sizeof p1, c->optimum_stats.peak, 4);
    stv__rpt_fmt_pct(g, sizeof g, gain);
    stv__rpt_fmt_pct(r, sizeof r, c->optimum_stats.rms / c->tuned_stats.rms - 1);
    const stv_pole *m1 = stv_modal_mode(&s->modal, 0), *m2 = stv_modal_mode(&s->modal, 1);
    char why[400] = "";
    if (m1 && m2) {
        char z1[STV__RPT_NUM], w2[STV__RPT_NUM];
        stv__rpt_fmt_pct(z1, sizeof z1, m1->zeta);
        stv__rpt_fmt_num(w2, sizeof w2, m2->wn / m1->wn, 3);
        /* Mode 2 moves the attachment point by r_θ (shape − e). */
        const double e = c->optimum.position;
        const int moves =
            !isfinite(cabs(m2->shape)) || cabs(m2->shape - e) > 1e-6 * (cabs(m2->shape) + fabs(e));
        snprintf(why, sizeof why,
                 " Den Hartog's rule is derived for an undamped single-mass primary (there it "
                 "is close to the min–max); this body has damping of its own (ζ1 = %s) and a "
                 "second mode at %s × ω1%s, and the min–max accounts for both.",
                 z1 + (z1[0] == '+'), w2,
                 moves ? " that also moves the attachment point"
                       : " (with a node at the attachment point)");
    }
    if (fabs(gain) < 1e-3)
        stv__rpt_para(sec->facts, "",
                      "The min–max optimum of the same absorber mass and position matches Den "
                      "Hartog's highest bounce peak (%s m against %s m, %s; band RMS %s).%s",
                      p1, p0, g, r, why);
    else
        stv__rpt_para(sec->facts, "",
                      "The min–max optimum of the same absorber mass and position lowers the "
                      "highest bounce peak from Den Hartog's %s m to %s m (%s), its band RMS "
                      "changing by %s.%s",
                      p0, p1, g, r, why);
}

/* Static loads and sag, dynamic tyre loads against them, and the 3σ flags. */
static void static_table(stv__rpt_section *sec, const stv_study *s)
{
    const stv_ride *rd = &s->ride;
    const stv_vehicle *v = &s->cfg.vehicle;
    const int wheels = stv_vehicle_has_wheels(v);
    stv__rpt_table t = stv__rpt_table_new(sec->tables, "ride-static",
                                          "Static loads and sag, tyre loads and travel");
    stv__rpt_table_col(&t, "quantity", 0);
    stv__rpt_table_col(&t, "front", 1);
    stv__rpt_table_col(&t, "rear", 1);
    stv__rpt_table_col(&t, "unit", 0);
    const double travel[2] = {v->front_travel, v->rear_travel};
    struct {
        const char *name, *unit;
        double v[2];
        int sig;
    } rows[] = {
        {"static wheel load (sprung share + wheel)",
         "N",
         {rd->statics.wheel_load[0], rd->statics.wheel_load[1]},
         5},
        {"static suspension sag", "mm", {1e3 * rd->statics.sag[0], 1e3 * rd->statics.sag[1]}, 4},
        {"static tyre compression",
         "mm",
         {1e3 * rd->statics.tyre_sag[0], 1e3 * rd->statics.tyre_sag[1]},
         4},
        {"RMS dynamic tyre load",
         "N",
         {rd->response.rms[STV_ROAD_TYRE_FRONT], rd->response.rms[STV_ROAD_TYRE_REAR]},
         4},
        {"RMS dynamic tyre load / static load",
         "%",
         {100 * rd->response.rms[STV_ROAD_TYRE_FRONT] / rd->statics.wheel_load[0],
          100 * rd->response.rms[STV_ROAD_TYRE_REAR] / rd->statics.wheel_load[1]},
         3},
        {"3σ stroke",
         "mm",
         {3e3 * rd->response.rms[STV_ROAD_STROKE_FRONT],
          3e3 * rd->response.rms[STV_ROAD_STROKE_REAR]},
         4},
        {"suspension travel (given)",
         "mm",
         {travel[0] > 0 ? 1e3 * travel[0] : NAN, travel[1] > 0 ? 1e3 * travel[1] : NAN},
         4},
    };
    for (size_t i = 0; i < sizeof rows / sizeof rows[0]; i++) {
        if (i == 2 && !wheels) continue;
        stv_tval *r = stv__rpt_table_row(&t, "");
        stv__rpt_cell_head(r, rows[i].name);
        for (int k = 0; k < 2; k++) stv__rpt_cell_num(r, rows[i].v[k], rows[i].sig);
        stv__rpt_cell(r, rows[i].unit);
    }
    stv_tval *r = stv__rpt_table_row(&t, "");
    stv__rpt_cell_head(r, "wheel may leave the ground (3σ load > static)");
    for (int k = 0; k < 2; k++) stv__rpt_cell_numtext(r, rd->lift_off[k] ? "YES" : "no");
    stv__rpt_cell(r, "");
    r = stv__rpt_table_row(&t, "");
    stv__rpt_cell_head(r, "3σ stroke beyond the travel");
    for (int k = 0; k < 2; k++)
        stv__rpt_cell_numtext(r, travel[k] > 0 ? (rd->over_travel[k] ? "YES" : "no") : "—");
    stv__rpt_cell(r, "");
    stv__rpt_table_note(&t, wheels
                                ? "Tyre loads: the tyre's spring and damper force on the wheel "
                                  "(docs/ride.md §2, §4)."
                                : "No wheels configured: the tyre load is the suspension force "
                                  "at the contact (rigid tyre, massless wheel; docs/ride.md §4).");
    if (rd->lift_off[0] || rd->lift_off[1])
        stv__rpt_para(sec->facts, "fail",
                      "A wheel may leave the ground: 3σ of its dynamic load exceeds its static "
                      "load (front %s, rear %s).",
                      rd->lift_off[0] ? "yes" : "no", rd->lift_off[1] ? "yes" : "no");
    if (rd->over_travel[0] || rd->over_travel[1])
        stv__rpt_para(sec->facts, "fail",
                      "The 3σ stroke exceeds the suspension travel (front %s, rear %s).",
                      rd->over_travel[0] ? "yes" : "no", rd->over_travel[1] ? "yes" : "no");
    if (rd->band_note[0]) stv__rpt_para(sec->facts, "fail", "Body %s.", rd->band_note);
}

static void absorber_tables(stv__rpt_section *sec, const stv_study *s)
{
    const stv_absorber_comparison *c = &s->ride.absorber_cmp;
    const stv_absorber_tuning *tu = &c->tuned;
    stv__rpt_table t =
        stv__rpt_table_new(sec->tables, "ride-tmd-tuning", "Den Hartog tuning on the vehicle");
    stv_tval_set_str(t.obj, "heading", "The absorber done right");
    stv__rpt_table_col(&t, "quantity", 0);
    stv__rpt_table_col(&t, "value", 1);
    stv__rpt_table_col(&t, "unit", 0);
    value_row(&t, "absorber mass mA (as configured)", tu->absorber.mass, 5, "kg");
    value_row(&t, "modal mass m1 of mode 1 at the attachment point", tu->modal_mass, 5, "kg");
    value_row(&t, "mass ratio μ = mA / m1", tu->mu, 4, "");
    value_row(&t,
              s->cfg.frequency.unit == STV_UNIT_HZ ? "first undamped natural frequency f1"
                                                   : "first undamped natural frequency ω1",
              stv__rpt_freq(s, tu->omega1), 4, stv__rpt_freq_unit(s));
    value_row(&t, "frequency ratio f = 1/(1+μ)", tu->f, 4, "");
    value_row(&t, "damping ratio ζ = √(3μ/(8(1+μ)³)), referred to ω1", tu->zeta, 4, "");
    value_row(&t, "absorber spring kA = mA (f ω1)²", tu->absorber.stiffness, 5, "N/m");
    value_row(&t, "absorber damper cA = 2 ζ mA ω1", tu->absorber.damping, 5, "N s/m");
    const stv_absorber *op = &c->optimum;
    const double mA = op->mass;
    value_row(&t, "min–max optimum: absorber spring kA", op->stiffness, 5, "N/m");
    value_row(&t, "min–max optimum: absorber damper cA", op->damping, 5, "N s/m");
    value_row(&t, "min–max optimum: its f = √(kA/mA) / ω1", sqrt(op->stiffness / mA) / tu->omega1,
              4, "");
    value_row(&t, "min–max optimum: its ζ = cA / (2 mA ω1)", op->damping / (2 * mA * tu->omega1), 4,
              "");
    stv__rpt_table_note(&t,
                        "Modal reduction: mode 1 of the body seen at the attachment point e as a "
                        "single mass m1 (same kinetic energy); the body's damping and mode 2 are "
                        "ignored in the tuning, not in the responses. The min–max optimum: the "
                        "(kA, cA) that minimises the highest primary bounce peak of the whole "
                        "vehicle (its damping and both modes included; mA and e held), found by "
                        "a Nelder–Mead search started from Den Hartog's tuning.");

    stv__rpt_table u = stv__rpt_table_new(
        sec->tables, "ride-tmd-compare",
        "Primary bounce under the study's force: none, undamped, Den Hartog, min–max");
    stv__rpt_table_col(&u, "absorber", 0);
    stv__rpt_table_col(&u, "peak |y| (m)", 1);
    char at[48];
    snprintf(at, sizeof at, "at (%s)", stv__rpt_freq_unit(s));
    stv__rpt_table_col(&u, at, 1);
    stv__rpt_table_col(&u, "band RMS |y| (m)", 1);
    stv__rpt_table_col(&u, "peak vs Den Hartog", 1);
    stv__rpt_table_col(&u, "RMS vs Den Hartog", 1);
    const stv_band_stats *st[4] = {&c->none_stats, &c->undamped_stats, &c->tuned_stats,
                                   &c->optimum_stats};
    static const char *const name[4] = {"none", "undamped, kA = mA ω² (thesis)",
                                        "tuned mass damper (Den Hartog)",
                                        "tuned mass damper (min–max optimum)"};
    for (int k = 0; k < 4; k++) {
        stv_tval *r = stv__rpt_table_row(&u, "");
        stv__rpt_cell_head(r, name[k]);
        stv__rpt_cell_num(r, st[k]->peak, 4);
        stv__rpt_cell_num(r, stv__rpt_freq(s, st[k]->peak_omega), 4);
        stv__rpt_cell_num(r, st[k]->rms, 4);
        char dp[STV__RPT_NUM], dr[STV__RPT_NUM];
        stv__rpt_fmt_pct(dp, sizeof dp, st[k]->peak / c->tuned_stats.peak - 1);
        stv__rpt_fmt_pct(dr, sizeof dr, st[k]->rms / c->tuned_stats.rms - 1);
        stv__rpt_cell_numtext(r, k == 2 ? "—" : dp);
        stv__rpt_cell_numtext(r, k == 2 ? "—" : dr);
    }
    char band[STV__RPT_NUM];
    stv__rpt_fmt_num(band, sizeof band, stv__rpt_freq(s, c->omega[c->points - 1]), 4);
    stv__rpt_para(
        sec->facts, "",
        "Band RMS: the RMS response to a force with a flat spectrum over 0 … %s %s, the band of "
        "the frequency-response figures.",
        band, stv__rpt_freq_unit(s));

    /* The thesis's conclusion, checked. */
    const double dp = c->tuned_stats.peak / c->undamped_stats.peak - 1;
    const double dr = c->tuned_stats.rms / c->undamped_stats.rms - 1;
    char p1[STV__RPT_NUM], p2[STV__RPT_NUM], r1[STV__RPT_NUM], r2[STV__RPT_NUM];
    stv__rpt_fmt_pct(p1, sizeof p1, dp);
    stv__rpt_fmt_pct(r1, sizeof r1, dr);
    stv__rpt_fmt_num(p2, sizeof p2, c->tuned_stats.peak, 3);
    stv__rpt_fmt_num(r2, sizeof r2, c->undamped_stats.peak, 3);
    const int better = dp < 0 && dr < 0;
    /* What the undamped absorber does at its tuning, computed: cancellation
     * needs cA = 0 and the attachment where the force acts (e = 0). */
    stv_model bare, und;
    stv_model_with_absorber(&bare, &s->cfg.vehicle, &(stv_absorber){0}, s->cfg.excitation.force);
    stv_model_with_absorber(&und, &s->cfg.vehicle, &c->undamped, s->cfg.excitation.force);
    const double wt = sqrt(c->undamped.stiffness / c->undamped.mass);
    const double y0 = stv_frf_amplitude(&bare, STV_DOF_BOUNCE, wt);
    const double y1 = stv_frf_amplitude(&und, STV_DOF_BOUNCE, wt);
    char ratio[STV__RPT_NUM], wts[STV__RPT_NUM], pn[STV__RPT_NUM];
    stv__rpt_fmt_num(ratio, sizeof ratio, y1 / y0, 2);
    stv__rpt_fmt_num(wts, sizeof wts, stv__rpt_freq(s, wt), 4);
    stv__rpt_fmt_num(pn, sizeof pn, c->none_stats.peak, 3);
    char und_s[512];
    snprintf(und_s, sizeof und_s,
             "The undamped absorber %s bounce at its tuning, %s %s (%s × the bare amplitude "
             "there), and raises the highest peak from %s m without an absorber to %s m; a road "
             "excites every frequency.",
             y1 / y0 < 1e-3 ? "cancels" : "only lowers", wts, stv__rpt_freq_unit(s), ratio, pn, r2);
    if (!(c->undamped_stats.peak > c->none_stats.peak))
        snprintf(und_s, sizeof und_s,
                 "The undamped absorber %s bounce at its tuning, %s %s (%s × the bare amplitude "
                 "there); its highest peak is %s m against %s m without an absorber.",
                 y1 / y0 < 1e-3 ? "cancels" : "only lowers", wts, stv__rpt_freq_unit(s), ratio, r2,
                 pn);
    stv__rpt_para(sec->facts, better ? "pass" : "fail",
                  "Is the thesis's conclusion, that a tuned mass damper suits a motorcycle better "
                  "than its undamped absorber, borne out? %s: across the band the damper's "
                  "highest bounce peak is %s m against the undamped absorber's %s m (%s), its "
                  "band RMS %s. %s",
                  better ? "Yes" : "Not here", p2, r2, p1, r1, und_s);
    minmax_facts(sec, s);
    if (s->ride.response_tmd.points) {
        char w0[STV__RPT_NUM], w1[STV__RPT_NUM], dw[STV__RPT_NUM];
        stv__rpt_fmt_num(w0, sizeof w0, s->ride.response.rms_wk, 3);
        stv__rpt_fmt_num(w1, sizeof w1, s->ride.response_tmd.rms_wk, 3);
        stv__rpt_fmt_pct(dw, sizeof dw, s->ride.response_tmd.rms_wk / s->ride.response.rms_wk - 1);
        stv__rpt_para(
            sec->facts, "",
            "On the road the damper changes the rider's a_w from %s to %s m/s² (%s): the road "
            "reaches the body through both wheels and excites pitch and frequencies far from "
            "the tuning too.",
            w0, w1, dw);
    }
}

/* ---- the reference vehicles -------------------------------------------- */

static void ref_row(stv__rpt_table *t, const stv_study *s, const char *name, const char *unit,
                    int sig, double own, int which, int mode)
{
    stv_tval *r = stv__rpt_table_row(t, "");
    char head[96];
    snprintf(head, sizeof head, "%s%s%s%s", name, unit[0] ? " (" : "", unit, unit[0] ? ")" : "");
    stv__rpt_cell_head(r, head);
    stv__rpt_cell_val(r, own, sig);
    for (int i = 0; i < s->nreferences; i++) {
        const stv_reference *ref = &s->reference[i];
        const stv_vehicle *v = &ref->cfg.vehicle;
        const stv_pole *p = stv_modal_mode(&ref->modal, mode);
        const double vals[] = {
            v->mass,           v->pitch_inertia,   v->cg_to_front,
            v->cg_to_rear,     v->front_stiffness, v->rear_stiffness,
            v->front_damping,  v->rear_damping,    p ? stv__rpt_freq(s, p->wn) : NAN,
            p ? p->zeta : NAN, ref->rms_wk};
        stv__rpt_cell_val(r, vals[which], sig);
    }
}

static void references_table(stv__rpt_section *sec, const stv_study *s)
{
    if (s->nreferences < 1) return;
    stv__rpt_table t = stv__rpt_table_new(sec->tables, "ride-references",
                                          "The study's vehicle beside the reference vehicles");
    stv_tval_set_str(t.obj, "heading", "Reference vehicles");
    stv__rpt_table_col(&t, "quantity", 0);
    stv__rpt_table_col(&t, s->cfg.vehicle.name, 1);
    for (int i = 0; i < s->nreferences; i++)
        stv__rpt_table_col(&t, s->reference[i].cfg.vehicle.name, 1);
    const stv_vehicle *v = &s->cfg.vehicle;
    static const struct {
        const char *name, *unit;
    } par[8] = {
        {"mass m", "kg"},
        {"pitch inertia I", "kg m²"},
        {"CG to front a", "m"},
        {"CG to rear b", "m"},
        {"front spring kF", "N/m"},
        {"rear spring kR", "N/m"},
        {"front damper cF", "N s/m"},
        {"rear damper cR", "N s/m"},
    };
    const double own[8] = {v->mass,          v->pitch_inertia,   v->cg_to_front,
                           v->cg_to_rear,    v->front_stiffness, v->rear_stiffness,
                           v->front_damping, v->rear_damping};
    for (int k = 0; k < 8; k++) ref_row(&t, s, par[k].name, par[k].unit, 5, own[k], k, 0);
    for (int m = 0; m < 2; m++) {
        const stv_pole *p = stv_modal_mode(&s->modal, m);
        char n1[48], n2[48];
        /* in the [frequency] unit, as every table */
        const int hz = s->cfg.frequency.unit == STV_UNIT_HZ;
        snprintf(n1, sizeof n1, "%s mode %d", hz ? "fn" : "ωn", m + 1);
        snprintf(n2, sizeof n2, "ζ mode %d", m + 1);
        ref_row(&t, s, n1, stv__rpt_freq_unit(s), 4, p ? stv__rpt_freq(s, p->wn) : NAN, 8, m);
        ref_row(&t, s, n2, "", 3, p ? p->zeta : NAN, 9, m);
    }
    char aw[96];
    snprintf(aw, sizeof aw, "a_w on class %c at %g m/s", s->ride.road.road_class,
             s->ride.road.speed);
    ref_row(&t, s, aw, "m/s²", 3, s->ride.ok ? s->ride.response.rms_wk : NAN, 10, 0);
    stv__rpt_table_note(&t,
                        "Each vehicle on the same road and speed with its own wheelbase and rider "
                        "position; —: not analysed (no stationary response). Reference files are "
                        "compiled in from templates/vehicles/, with their sources in each file.");
    /* What differs: the body frequencies. */
    const stv_pole *p0 = stv_modal_mode(&s->modal, 0);
    for (int i = 0; i < s->nreferences; i++) {
        const stv_pole *pr = stv_modal_mode(&s->reference[i].modal, 0);
        if (!p0 || !pr) continue;
        char f0[STV__RPT_NUM], fr[STV__RPT_NUM], ratio[STV__RPT_NUM];
        stv__rpt_fmt_num(f0, sizeof f0, p0->wn / (2 * M_PI), 3);
        stv__rpt_fmt_num(fr, sizeof fr, pr->wn / (2 * M_PI), 3);
        stv__rpt_fmt_num(ratio, sizeof ratio, pr->wn / p0->wn, 2);
        stv__rpt_para(
            sec->facts, "",
            "%s against %s: the first body mode is at %s Hz against %s Hz (×%s). A present-day "
            "road motorcycle's body modes sit at about 1–3 Hz; %s",
            s->cfg.vehicle.name, s->reference[i].cfg.vehicle.name, f0, fr, ratio,
            p0->wn / (2 * M_PI) < 1.0
                ? "the study vehicle's is far below that: its springs are very soft for its mass "
                  "and inertia, so its comfort numbers describe a different machine."
            : p0->wn / (2 * M_PI) <= 3.0 ? "the study vehicle's is in that range."
                                         : "the study vehicle's is above that range.");
    }
}

/* ---- the optimization --------------------------------------------------- */

static void optimization_tables(stv__rpt_section *sec, const stv_study *s)
{
    const stv_opt_study *o = &s->opt;
    if (!o->run) {
        stv__rpt_para(sec->facts, "", "%s.", o->note);
        return;
    }
    const stv_opt_result *r = &o->result;
    const stv_opt_problem *p = &o->problem;
    stv__rpt_table t =
        stv__rpt_table_new(sec->tables, "ride-optimization", "Optimized suspension: best point");
    stv_tval_set_str(t.obj, "heading", "Optimization");
    stv__rpt_table_col(&t, "parameter", 0);
    stv__rpt_table_col(&t, "nominal", 1);
    stv__rpt_table_col(&t, "optimum", 1);
    stv__rpt_table_col(&t, "change", 1);
    stv__rpt_table_col(&t, "unit", 0);
    stv__rpt_table_col(&t, "bound", 0);
    static const char *const name[STV_OPT_NPARAM] = {"front spring kF", "rear spring kR",
                                                     "front damper cF", "rear damper cR"};
    for (int i = 0; i < STV_OPT_NPARAM; i++) {
        const int freed = (p->free_mask >> i) & 1;
        stv_tval *row = stv__rpt_table_row(&t, "");
        char head[64];
        snprintf(head, sizeof head, "%s%s", name[i], freed ? "" : " (held)");
        stv__rpt_cell_head(row, head);
        stv__rpt_cell_val(row, r->params0[i], 6);
        stv__rpt_cell_num(row, r->params[i], 5);
        stv__rpt_cell_pct(row, r->params0[i] != 0 ? r->params[i] / r->params0[i] - 1 : 0);
        stv__rpt_cell(row, stv_opt_param_unit(i));
        stv__rpt_cell(row, r->at_bound[i] < 0   ? "ON LOWER BOUND"
                           : r->at_bound[i] > 0 ? "ON UPPER BOUND"
                                                : "");
    }
    stv__rpt_table_note(
        &t, "Bounds of every freed parameter: bound_lo … bound_hi × nominal ([optimize]). A "
            "parameter on a bound makes the optimum bound-limited: wider bounds would move it.");
    int bounded = 0;
    for (int i = 0; i < STV_OPT_NPARAM; i++) bounded += r->at_bound[i] != 0;
    stv__rpt_para(sec->facts, bounded || !r->feasible ? "fail" : "", "The optimum is %s%s.",
                  bounded ? "bound-limited (a parameter sits on its bound)"
                          : "interior (no parameter on a bound)",
                  r->feasible ? ", with every constraint met"
                              : ", and NOT every constraint is met");

    stv__rpt_table u =
        stv__rpt_table_new(sec->tables, "ride-optimization-effect", "Objective and constraints");
    stv__rpt_table_col(&u, "quantity", 0);
    stv__rpt_table_col(&u, "nominal", 1);
    stv__rpt_table_col(&u, "optimum", 1);
    stv__rpt_table_col(&u, "unit", 0);
    const stv_opt_eval *e[2] = {&r->before, &r->after};
    stv_tval *row = stv__rpt_table_row(&u, "");
    stv__rpt_cell_head(row, "objective J: speed-weighted a_w");
    for (int k = 0; k < 2; k++) stv__rpt_cell_num(row, e[k]->objective, 4);
    stv__rpt_cell(row, "m/s²");
    for (int j = 0; j < p->nspeeds; j++) {
        char h[64];
        snprintf(h, sizeof h, "a_w at %g m/s (weight %g)", p->speeds[j], p->weights[j]);
        row = stv__rpt_table_row(&u, "");
        stv__rpt_cell_head(row, h);
        for (int k = 0; k < 2; k++) stv__rpt_cell_num(row, e[k]->aw[j], 4);
        stv__rpt_cell(row, "m/s²");
    }
    static const char *const side[2] = {"front", "rear"};
    for (int q = 0; q < 2; q++) {
        char h[64];
        snprintf(h, sizeof h, "worst RMS %s stroke", side[q]);
        row = stv__rpt_table_row(&u, "");
        stv__rpt_cell_head(row, h);
        for (int k = 0; k < 2; k++) stv__rpt_cell_num(row, e[k]->stroke_rms[q] * 1e3, 4);
        stv__rpt_cell(row, "mm");
        snprintf(h, sizeof h, "%s stroke margin to the limit", side[q]);
        row = stv__rpt_table_row(&u, e[1]->margin[q] < -1e-8 * p->stroke_limit ? "fail" : "");
        stv__rpt_cell_head(row, h);
        for (int k = 0; k < 2; k++) stv__rpt_cell_num(row, e[k]->margin[q] * 1e3, 3);
        stv__rpt_cell(row, "mm");
    }
    row = stv__rpt_table_row(&u, "");
    stv__rpt_cell_head(row, "comfort: speed-weighted a_w");
    for (int k = 0; k < 2; k++) stv__rpt_cell_num(row, e[k]->comfort, 4);
    stv__rpt_cell(row, "m/s²");
    row = stv__rpt_table_row(&u, "");
    stv__rpt_cell_head(row, "road holding: RMS tyre load / static, mean of both");
    for (int k = 0; k < 2; k++) stv__rpt_cell_num(row, e[k]->holding, 4);
    stv__rpt_cell(row, "");
    for (int c = 0; c < STV_OPT_NCON; c++) {
        if (!e[1]->con_on[c]) continue;
        char h[96];
        const int mm = c != STV_OPT_C_BODY_FREQ;
        snprintf(h, sizeof h, "%s: margin to %g %s", stv_opt_constraint_name(c),
                 e[1]->con_limit[c] * (mm ? 1e3 : 1), mm ? "mm" : "Hz");
        row = stv__rpt_table_row(&u, e[1]->g[c] > 1e-6 ? "fail" : "");
        stv__rpt_cell_head(row, h);
        for (int k = 0; k < 2; k++)
            stv__rpt_cell_num(row, stv_opt_margin(e[k], c) * (mm ? 1e3 : 1), 3);
        stv__rpt_cell(row, mm ? "mm" : "Hz");
    }
    stv__rpt_table_note(&u,
                        "Margins within the solver's tolerance (10⁻⁶ of the limit) are shown as 0: "
                        "the constraint is active. The lowest body mode must stay at or above "
                        "[optimize] body_freq_min (default: the band's f_min), so a resonance "
                        "below the band, which the RMS values would not count, is never a way to "
                        "improve (docs/ride.md §5).");
    if (o->has_2dof) {
        /* What the thesis's model would have answered, evaluated on the real one. */
        stv__rpt_table w = stv__rpt_table_new(sec->tables, "ride-optimization-2dof",
                                              "What changed from the 2-DOF answer");
        stv__rpt_table_col(&w, "quantity", 0);
        stv__rpt_table_col(&w, "2-DOF (no wheels)", 1);
        stv__rpt_table_col(&w, "4-DOF (wheels on tyres)", 1);
        stv__rpt_table_col(&w, "unit", 0);
        const stv_opt_result *r2 = &o->result_2dof;
        const char *unit = p->objective == STV_OPT_COMFORT ? "m/s²" : "";
        row = stv__rpt_table_row(&w, "");
        stv__rpt_cell_head(row, "objective J of the nominal vehicle");
        stv__rpt_cell_num(row, r2->before.objective, 4);
        stv__rpt_cell_num(row, r->before.objective, 4);
        stv__rpt_cell(row, unit);
        for (int i = 0; i < STV_OPT_NPARAM; i++) {
            if (!((p->free_mask >> i) & 1)) continue;
            char h[64];
            snprintf(h, sizeof h, "optimum %s%s", name[i],
                     r2->at_bound[i] ? " (2-DOF: on a bound)" : "");
            row = stv__rpt_table_row(&w, "");
            stv__rpt_cell_head(row, h);
            stv__rpt_cell_num(row, r2->params[i], 5);
            stv__rpt_cell_num(row, r->params[i], 5);
            stv__rpt_cell(row, stv_opt_param_unit(i));
        }
        row = stv__rpt_table_row(&w, "");
        stv__rpt_cell_head(row, "J claimed at its optimum (on its own model)");
        stv__rpt_cell_num(row, r2->after.objective, 4);
        stv__rpt_cell_num(row, r->after.objective, 4);
        stv__rpt_cell(row, unit);
        row = stv__rpt_table_row(&w, o->eval_2dof_on_4dof.objective > r->before.objective ? "fail"
                                                                                          : "");
        stv__rpt_cell_head(row, "the 2-DOF optimum fitted to the vehicle with wheels: J");
        stv__rpt_cell_num(row, o->eval_2dof_on_4dof.objective, 4);
        stv__rpt_cell_num(row, r->after.objective, 4);
        stv__rpt_cell(row, unit);
        row = stv__rpt_table_row(&w, "");
        stv__rpt_cell_head(row, "improvement over the nominal, on the vehicle with wheels");
        stv__rpt_cell_pct(row, 1 - o->eval_2dof_on_4dof.objective / r->before.objective);
        stv__rpt_cell_pct(row, 1 - r->after.objective / r->before.objective);
        stv__rpt_cell(row, "");
        stv__rpt_table_note(&w, "Left: the same problem solved on the thesis's body on springs "
                                "(the wheels removed), its answer then run on the model with "
                                "wheels and tyres. Right: the problem solved on that model.");
    }
    char lim[STV__RPT_NUM], imp[STV__RPT_NUM];
    stv__rpt_fmt_val(lim, sizeof lim, p->stroke_limit * 1e3, 4);
    stv__rpt_fmt_num(imp, sizeof imp, r->improvement_pct, 3);
    stv__rpt_para(
        sec->facts, "",
        "Optimization (GSL Nelder-Mead, augmented Lagrangian for the stroke limit of %s mm RMS, "
        "class %c): J improves by %s %%; %d of %d seeded starts reached the same optimum "
        "(within 10⁻⁴ of J), the best from start %d; %ld evaluations.",
        lim, p->road_class, imp, r->same_optimum, r->starts, r->best_start + 1, r->evaluations);
}

void stv__rpt_sec_ride(const stv_report_input *in, stv__rpt_section *sec)
{
    const stv_study *s = in->study;
    if (!s->ride.ok) {
        stv__rpt_para(sec->facts, "fail", "Ride analysis not done: %s.", s->ride.note);
    } else {
        road_table(sec->tables, s);
        rms_table(sec->tables, s);
        static_table(sec, s);
        if (s->ride.absorber_cmp.points)
            absorber_tables(sec, s);
        else
            stv__rpt_para(sec->facts, "",
                          "No absorber configured (μ = 0): no tuned mass damper to compare.");
    }
    references_table(sec, s);
    optimization_tables(sec, s);
}
