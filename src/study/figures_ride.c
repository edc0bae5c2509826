/* figures_ride.c: beyond the thesis (42-49): ISO 8608 road spectra, road FRFs, response spectra,
 * comfort and stroke vs speed, the damped absorber, the optimization. */
#include "study/figures_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The five road outputs of road.h: axis and CSV names, RMS unit, colour. */
static const struct {
    const char *name, *amp_label, *amp_csv, *psd_csv, *rms_unit;
    stv_color color;
} outs[STV_ROAD_NOUT] = {
    {"bounce", "|Y/U| [m/m]", "bounce |H| [m/m]", "bounce PSD [m^2/Hz]", "m", STV_BOUNCE},
    {"pitch", "|Θ/U| [rad/m]", "pitch |H| [rad/m]", "pitch PSD [rad^2/Hz]", "rad", STV_PITCH},
    {"rider acceleration", "|A/U| [(m/s²)/m]", "rider acceleration |H| [(m/s^2)/m]",
     "rider acceleration PSD [(m/s^2)^2/Hz]", "m/s²", STV_PURPLE},
    {"front stroke", "|s_F/U| [m/m]", "front stroke |H| [m/m]", "front stroke PSD [m^2/Hz]", "m",
     STV_ORANGE},
    {"rear stroke", "|s_R/U| [m/m]", "rear stroke |H| [m/m]", "rear stroke PSD [m^2/Hz]", "m",
     STV_BROWN},
    {"front tyre load", "|P_F/U| [N/m]", "front tyre load |H| [N/m]",
     "front tyre load PSD [N^2/Hz]", "N", STV_ORANGE},
    {"rear tyre load", "|P_R/U| [N/m]", "rear tyre load |H| [N/m]", "rear tyre load PSD [N^2/Hz]",
     "N", STV_BROWN},
};

/* ISO 2631-1:1997 Annex C: likely reactions to a_w, with overlapping ranges. */
static const struct {
    double lo, hi;
    const char *label;
} comfort_bands[] = {
    {0, 0.315, "not uncomfortable"},    {0.315, 0.63, "a little uncomfortable"},
    {0.5, 1.0, "fairly uncomfortable"}, {0.8, 1.6, "uncomfortable"},
    {1.25, 2.5, "very uncomfortable"},  {2.0, INFINITY, "extremely uncomfortable"},
};
#define NBANDS ((int)(sizeof comfort_bands / sizeof comfort_bands[0]))

const char *stv_comfort_reaction(double aw)
{
    /* The band whose range holds it, the higher one where two overlap. */
    for (int k = NBANDS - 1; k >= 0; k--)
        if (aw >= comfort_bands[k].lo) return comfort_bands[k].label;
    return comfort_bands[0].label;
}

static const char not_run_hint[] =
    "optimization not run: set [optimize] in\\_report = true or use stv report --optimize";

/* The reason the ride figures are empty, or NULL. */
static const char *ride_missing(const stv_study *s)
{
    return s->ride.ok ? NULL : s->ride.note[0] ? s->ride.note : "ride analysis not run";
}

static const char *opt_missing(const stv_study *s)
{
    if (ride_missing(s)) return ride_missing(s);
    return s->opt.run ? NULL : s->opt.note[0] ? s->opt.note : not_run_hint;
}

/* Columns of equal length as CSV: one header row, then the rows. */
static void csv_columns(stv_buf *csv, size_t n, int ncols, const char *const *head,
                        const double *const *col)
{
    for (int k = 0; k < ncols; k++) stv__csv_text(csv, k, head[k]);
    stv__csv_end(csv);
    for (size_t i = 0; i < n; i++) {
        for (int k = 0; k < ncols; k++) stv__csv_num(csv, k, col[k] ? col[k][i] : NAN);
        stv__csv_end(csv);
    }
}

/* "class C, V = 20 m/s" for titles. */
static void road_case_text(const stv_study *s, char *buf, size_t n)
{
    char v[32];
    stv__fmt_value(v, sizeof v, s->ride.road.speed);
    snprintf(buf, n, "ISO 8608 class %c road at V = %s m/s", s->ride.road.road_class, v);
}

static double wheelbase_of(const stv_study *s)
{
    const stv_vehicle *v = &s->cfg.vehicle;
    return s->ride.road.wheelbase > 0 ? s->ride.road.wheelbase : v->cg_to_front + v->cg_to_rear;
}

/* ---------------------------------------------------------------- 42 */

int stv__fig_road_spectra(stv__figctx *c)
{
    enum { NN = 241 };
    const stv_study *s = c->s;
    int rc = stv__fig_new(c, 1, 1);
    if (rc) return rc;
    stv_axes *ax = stv_fig_axes(
        c->fig, 0, 0,
        &(stv_axes_desc){
            .title = "G_d(n) = G_d(n_0) (n/n_0)^{-2}, G_d(n_0) the geometric mean of each class",
            .x = {.label = "spatial frequency n [cycles/m]", .scale = STV_SCALE_LOG},
            .y = {.label = "G_d(n) [m³]", .scale = STV_SCALE_LOG},
            .legend = STV_LEGEND_OUTSIDE_RIGHT,
            .legend_title = "road class"});
    double n[NN], gd[STV_ROAD_CLASSES][NN];
    for (int i = 0; i < NN; i++) n[i] = pow(10.0, -2.0 + 3.0 * i / (NN - 1)); /* 0.01 .. 10 */
    const int mine = s->cfg.road.road_class - 'A';
    for (int k = 0; k < STV_ROAD_CLASSES; k++) {
        double gd0;
        stv_iso8608_gd0((char)('A' + k), &gd0, NULL);
        for (int i = 0; i < NN; i++) gd[k][i] = stv_iso8608_spatial_psd(gd0, n[i]);
        char lab[96], g0[32];
        stv__fmt_sig(g0, sizeof g0, gd0 * 1e6, 6);
        snprintf(lab, sizeof lab, "%c: %s×10^{-6} m³%s", 'A' + k, g0,
                 k == mine ? " (this study)" : "");
        stv_fig_line(
            ax, n, gd[k], NN,
            &(stv_line_desc){.label = lab,
                             .color = stv_palette_color(STV_PALETTE_VIRIDIS, k, STV_ROAD_CLASSES),
                             .width = k == mine ? 3.5f : 1.3f,
                             .z = k == mine});
    }
    stv_fig_vline(ax, STV_ISO8608_N0,
                  &(stv_line_desc){.label = "n_0 = 0.1 cycles/m",
                                   .color = STV_GRAY,
                                   .width = 1.0f,
                                   .dash = STV_DASH_DOTTED});
    if (s->ride.ok) {
        /* The spatial band the ride integration sees at the study's speed. */
        const double V = s->ride.road.speed;
        char lab[96], v[32];
        stv__fmt_value(v, sizeof v, V);
        snprintf(lab, sizeof lab, "band f_{min}/V … f_{max}/V at %s m/s", v);
        stv_fig_vline(
            ax, s->ride.road.f_min / V,
            &(stv_line_desc){
                .label = lab, .color = STV_BLACK, .width = 1.0f, .dash = STV_DASH_DASHED});
        stv_fig_vline(ax, s->ride.road.f_max / V,
                      &(stv_line_desc){.color = STV_BLACK, .width = 1.0f, .dash = STV_DASH_DASHED});
    }
    stv__fig_key(c,
                 "G_d(n_0): geometric means of the classes; some tools use the class upper limits");
    char heads[STV_ROAD_CLASSES + 1][48];
    const char *head[STV_ROAD_CLASSES + 1];
    const double *col[STV_ROAD_CLASSES + 1];
    snprintf(heads[0], sizeof heads[0], "spatial frequency [cycles/m]");
    col[0] = n;
    for (int k = 0; k < STV_ROAD_CLASSES; k++) {
        snprintf(heads[k + 1], sizeof heads[k + 1], "class %c Gd [m^3]", 'A' + k);
        col[k + 1] = gd[k];
    }
    for (int k = 0; k <= STV_ROAD_CLASSES; k++) head[k] = heads[k];
    csv_columns(c->csv, NN, STV_ROAD_CLASSES + 1, head, col);
    return 0;
}

/* ---------------------------------------------------------------- 43, 48 */

/* One log-log |H| or PSD curve of a road response. */
static void road_curve(stv_axes *ax, const stv_road_response *r, const double *y, const char *label,
                       stv_color col, stv_dash dash)
{
    stv_fig_line(ax, r->f, y, r->points,
                 &(stv_line_desc){.label = label, .color = col, .dash = dash, .width = 1.8f});
}

static stv_axes *log_panel(stv__figctx *c, int row, int col, const char *title, const char *ylabel,
                           stv_legend_pos legend)
{
    return stv_fig_axes(c->fig, row, col,
                        &(stv_axes_desc){.title = title,
                                         .x = {.label = "f [Hz]", .scale = STV_SCALE_LOG},
                                         .y = {.label = ylabel, .scale = STV_SCALE_LOG},
                                         .legend = legend});
}

/* Wheelbase filtering: the rear wheel repeats the front input L/V later, so
 * bounce (in-phase inputs) vanishes where ωL/V = (2k+1)π and pitch where
 * ωL/V = 2kπ (both exact for a symmetric vehicle, dips otherwise). */
static void mark_wheelbase(const stv_study *s, stv_axes *ax, int pitch)
{
    const double f1 = s->ride.road.speed / wheelbase_of(s), off = pitch ? 1.0 : 0.5;
    if (!(f1 > 0) || !isfinite(f1)) return;
    /* The first k in the band is computed, not counted up to: at a crawl
     * (1e-12 m/s) that took ~1e12 steps and overflowed an int. */
    const double k0 = fmax(0.0, ceil(s->ride.road.f_min / f1 - off) - 1);
    for (int i = 0, shown = 0; shown < 6 && i < 12; i++) {
        const double f = (k0 + i + off) * f1;
        if (f > s->ride.road.f_max) break;
        if (f < s->ride.road.f_min) continue; /* rounding at the band's edge */
        stv_fig_vline(ax, f,
                      &(stv_line_desc){.color = STV_GRAY, .width = 0.9f, .dash = STV_DASH_DOTTED});
        shown++;
    }
}

/* Panels of |H| for a and (if b has points) b, in a 2 x 2 grid: bounce,
 * pitch, rider acceleration, both strokes. */
static void frf_panels(stv__figctx *c, const stv_road_response *a, const stv_road_response *b)
{
    static const int panel_out[3] = {STV_ROAD_BOUNCE, STV_ROAD_PITCH, STV_ROAD_ACCEL};
    /* Solid and dashed are explained once, in the key; only the strokes
     * panel, with two outputs, needs a legend, and only for its two colours:
     * a small box that "best" can place clear of the curves. */
    static const char *const titles[4] = {"bounce (dotted: wheelbase filter f = (k+½)V/L)",
                                          "pitch (dotted: wheelbase filter f = kV/L)",
                                          "rider acceleration", "suspension strokes"};
    for (int p = 0; p < 4; p++) {
        const int k = p < 3 ? panel_out[p] : STV_ROAD_STROKE_FRONT;
        stv_axes *ax =
            log_panel(c, p / 2, p % 2, titles[p], p < 3 ? outs[k].amp_label : "|s/U| [m/m]",
                      p < 3 ? STV_LEGEND_NONE : STV_LEGEND_BEST);
        for (int q = 0; q < (p < 3 ? 1 : 2); q++) {
            const int o = k + q;
            road_curve(ax, a, a->amp[o], p < 3 ? NULL : outs[o].name, outs[o].color,
                       STV_DASH_SOLID);
            if (b && b->points)
                road_curve(ax, b, b->amp[o], NULL, stv_color_mix(outs[o].color, STV_BLACK, 0.35f),
                           STV_DASH_DASHED);
        }
        if (p < 2) mark_wheelbase(c->s, ax, p == 1);
    }
}

/* The CSV of figures 43 and 48: f, then each output's |H| for a and b. */
static void frf_csv(stv_buf *csv, const stv_road_response *a, const stv_road_response *b,
                    const char *aname, const char *bname)
{
    const int two = b && b->points == a->points;
    char heads[1 + 2 * STV_ROAD_NOUT][96];
    const char *head[1 + 2 * STV_ROAD_NOUT];
    const double *col[1 + 2 * STV_ROAD_NOUT];
    int nc = 0;
    snprintf(heads[nc], sizeof heads[nc], "frequency [Hz]");
    col[nc++] = a->f;
    for (int s = 0; s < 1 + two; s++)
        for (int k = 0; k < STV_ROAD_NOUT; k++) {
            snprintf(heads[nc], sizeof heads[nc], "%s, %s", outs[k].amp_csv, s ? bname : aname);
            col[nc++] = (s ? b : a)->amp[k];
        }
    for (int k = 0; k < nc; k++) head[k] = heads[k];
    csv_columns(csv, a->points, nc, head, col);
}

int stv__fig_road_frf(stv__figctx *c)
{
    const stv_study *s = c->s;
    if (ride_missing(s)) return stv__fig_empty(c, ride_missing(s));
    int rc = stv__fig_new(c, 2, 2);
    if (rc) return rc;
    const stv_road_response *tmd = s->ride.response_tmd.points ? &s->ride.response_tmd : NULL;
    frf_panels(c, &s->ride.response, tmd);
    char key[256], V[32], L[32];
    stv__fmt_value(V, sizeof V, s->ride.road.speed);
    stv__fmt_value(L, sizeof L, wheelbase_of(s));
    snprintf(key, sizeof key, "%sclass %c, V = %s m/s, L = %s m",
             tmd ? "dashed: with tuned mass damper; " : "", s->ride.road.road_class, V, L);
    stv__fig_key(c, key);
    frf_csv(c->csv, &s->ride.response, tmd, "vehicle alone", "with tuned mass damper");
    return 0;
}

/* ---------------------------------------------------------------- 44 */

int stv__fig_response_spectra(stv__figctx *c)
{
    const stv_study *s = c->s;
    if (ride_missing(s)) return stv__fig_empty(c, ride_missing(s));
    const stv_road_response *r = &s->ride.response,
                            *t = s->ride.response_tmd.points ? &s->ride.response_tmd : NULL;
    int rc = stv__fig_new(c, 3, 1);
    if (rc) return rc;
    char title[160], road[96];
    road_case_text(s, road, sizeof road);
    snprintf(title, sizeof title, "rider vertical acceleration, %s", road);
    stv_axes *ax =
        stv_fig_axes(c->fig, 0, 0,
                     &(stv_axes_desc){.title = title,
                                      .rowspan = 2,
                                      .x = {.label = "f [Hz]", .scale = STV_SCALE_LOG},
                                      .y = {.label = "PSD [(m/s²)²/Hz]", .scale = STV_SCALE_LOG},
                                      .legend = STV_LEGEND_BEST});
    char lab[4][128], v[32];
    stv__fmt_sig(v, sizeof v, r->rms[STV_ROAD_ACCEL], 3);
    snprintf(lab[0], sizeof lab[0], "unweighted, vehicle alone: RMS %s m/s²", v);
    stv__fmt_sig(v, sizeof v, r->rms_wk, 3);
    snprintf(lab[1], sizeof lab[1], "W_k-weighted, vehicle alone: a_w = %s m/s²", v);
    road_curve(ax, r, r->psd[STV_ROAD_ACCEL], lab[0], STV_GRAY, STV_DASH_SOLID);
    road_curve(ax, r, r->psd_wk, lab[1], STV_PURPLE, STV_DASH_SOLID);
    if (t) {
        stv__fmt_sig(v, sizeof v, t->rms[STV_ROAD_ACCEL], 3);
        snprintf(lab[2], sizeof lab[2], "unweighted, with tuned mass damper: RMS %s m/s²", v);
        stv__fmt_sig(v, sizeof v, t->rms_wk, 3);
        snprintf(lab[3], sizeof lab[3], "W_k-weighted, with tuned mass damper: a_w = %s m/s²", v);
        road_curve(ax, t, t->psd[STV_ROAD_ACCEL], lab[2], STV_GRAY, STV_DASH_DASHED);
        road_curve(ax, t, t->psd_wk, lab[3], STV_PURPLE, STV_DASH_DASHED);
    }
    stv_axes *wk = stv_fig_axes(
        c->fig, 2, 0,
        &(stv_axes_desc){.title = "ISO 2631-1 frequency weighting W_k (vertical, seated)",
                         .x = {.label = "f [Hz]", .scale = STV_SCALE_LOG},
                         .y = {.label = "|W_k| [-]", .include_zero = 1},
                         .legend = STV_LEGEND_NONE});
    road_curve(wk, r, r->wk, "|W_k|", STV_BLACK, STV_DASH_SOLID);
    const char *head[6] = {"frequency [Hz]",
                           "rider acceleration PSD [(m/s^2)^2/Hz]",
                           "Wk-weighted rider acceleration PSD [(m/s^2)^2/Hz]",
                           "|Wk| [-]",
                           "rider acceleration PSD with TMD [(m/s^2)^2/Hz]",
                           "Wk-weighted rider acceleration PSD with TMD [(m/s^2)^2/Hz]"};
    const double *col[6] = {r->f,
                            r->psd[STV_ROAD_ACCEL],
                            r->psd_wk,
                            r->wk,
                            t ? t->psd[STV_ROAD_ACCEL] : NULL,
                            t ? t->psd_wk : NULL};
    csv_columns(c->csv, r->points, t ? 6 : 4, head, col);
    return 0;
}

/* ---------------------------------------------------------------- 45, 46 */

/* One curve per road class of y[class][speed] against speed, configured
 * class thick; the configured speed marked. */
static void class_curves(const stv_study *s, stv_axes *ax, double *const *y, int labels)
{
    const int mine = s->ride.road.road_class - 'A';
    for (int k = 0; k < STV_ROAD_CLASSES; k++) {
        char lab[32];
        snprintf(lab, sizeof lab, "%c%s", 'A' + k, k == mine ? " (this study)" : "");
        stv_fig_line(
            ax, s->ride.sweep.speed, y[k], s->ride.sweep.nspeeds,
            &(stv_line_desc){.label = labels ? lab : NULL,
                             .color = stv_palette_color(STV_PALETTE_VIRIDIS, k, STV_ROAD_CLASSES),
                             .width = k == mine ? 3.2f : 1.4f,
                             .z = 2});
    }
    char v[32], lab[48];
    stv__fmt_value(v, sizeof v, s->ride.road.speed);
    snprintf(lab, sizeof lab, "V = %s m/s (study)", v);
    stv_fig_vline(ax, s->ride.road.speed,
                  &(stv_line_desc){.label = labels ? lab : NULL,
                                   .color = STV_BLACK,
                                   .width = 1.0f,
                                   .dash = STV_DASH_DASHED});
}

/* CSV: speed, then y[class] for each class, named "class X <what>". */
static void class_csv(const stv_study *s, stv_buf *csv, double *(*y)[STV_ROAD_CLASSES], int nsets,
                      const char *const what[])
{
    char heads[1 + 2 * STV_ROAD_CLASSES][80];
    const char *head[1 + 2 * STV_ROAD_CLASSES];
    const double *col[1 + 2 * STV_ROAD_CLASSES];
    int nc = 0;
    snprintf(heads[nc], sizeof heads[nc], "speed [m/s]");
    col[nc++] = s->ride.sweep.speed;
    for (int q = 0; q < nsets && q < 2; q++)
        for (int k = 0; k < STV_ROAD_CLASSES; k++) {
            snprintf(heads[nc], sizeof heads[nc], "class %c %s", 'A' + k, what[q]);
            col[nc++] = y[q][k];
        }
    for (int k = 0; k < nc; k++) head[k] = heads[k];
    csv_columns(csv, s->ride.sweep.nspeeds, nc, head, col);
}

/* The names of the comfort bands in the right margin, each level with its
 * lower limit (and "not uncomfortable" below the first), at the heights the
 * log axis gives them: from the data range as the layout will widen it. */
static void ax_band_labels(stv_axes *ax, double *const *y, int n)
{
    double lo = INFINITY, hi = -INFINITY;
    for (int k = 0; k < STV_ROAD_CLASSES; k++)
        for (int i = 0; i < n; i++)
            if (y[k][i] > 0 && isfinite(y[k][i])) lo = fmin(lo, y[k][i]), hi = fmax(hi, y[k][i]);
    /* the hlines are data too */
    lo = fmin(lo, comfort_bands[1].lo);
    hi = fmax(hi, comfort_bands[NBANDS - 1].lo);
    stv_auto_limits(&lo, &hi, 0.05, 1);
    stv_axes_ylim(ax, lo, hi);
    const double span = log10(hi / lo);
    for (int k = 0; k < NBANDS; k++) {
        char lab[80];
        if (k == 0)
            snprintf(lab, sizeof lab, "%s (< %g)", comfort_bands[0].label, comfort_bands[0].hi);
        else
            snprintf(lab, sizeof lab, isfinite(comfort_bands[k].hi) ? "%s (%g–%g)" : "%s (> %g)",
                     comfort_bands[k].label, comfort_bands[k].lo, comfort_bands[k].hi);
        /* "not uncomfortable" half a band below the first limit */
        const double at = k == 0 ? comfort_bands[1].lo / 1.6 : comfort_bands[k].lo;
        if (at < lo || at > hi) continue;
        stv_fig_text(ax, 1.012, log10(at / lo) / span, lab,
                     &(stv_text_desc){.coord = STV_COORD_AXES,
                                      .size = 7.0f,
                                      .valign = STV_ALIGN_MIDDLE,
                                      .color = STV_RGB(0x333333)});
    }
}

int stv__fig_comfort_speed(stv__figctx *c)
{
    const stv_study *s = c->s;
    if (ride_missing(s)) return stv__fig_empty(c, ride_missing(s));
    int rc = stv__fig_new(c, 1, 1);
    if (rc) return rc;
    char title[160], rp[32];
    stv__fmt_value(rp, sizeof rp, s->ride.road.rider_position);
    snprintf(title, sizeof title, "W_k-weighted RMS acceleration at the rider, %s m from the CG",
             rp);
    stv_axes *ax =
        stv_fig_axes(c->fig, 0, 0,
                     &(stv_axes_desc){.title = title,
                                      .x = {.label = "speed V [m/s]",
                                            .fixed = 1,
                                            .min = 0,
                                            .max = s->ride.sweep.speed[s->ride.sweep.nspeeds - 1]},
                                      .y = {.label = "a_w [m/s²]", .scale = STV_SCALE_LOG},
                                      .legend = STV_LEGEND_OUTSIDE_BOTTOM,
                                      .legend_title = "road class"});
    double *const *y = s->ride.sweep.rms_wk;
    class_curves(s, ax, y, 1);
    /* Comfort reactions: each band's lower limit solid, its upper limit
     * dotted (the ranges overlap), the name just above the lower limit. */
    /* Comfort reactions: each band's lower limit solid, its upper limit
     * dotted (the ranges overlap); the names in the right margin, level with
     * each lower limit, where no curve runs (the legend goes below). */
    for (int k = 1; k < NBANDS; k++) {
        stv_fig_hline(ax, comfort_bands[k].lo,
                      &(stv_line_desc){.color = STV_RGB(0x555555), .width = 0.9f, .z = 1});
        if (isfinite(comfort_bands[k].hi) && k < NBANDS - 1 &&
            comfort_bands[k].hi != comfort_bands[k + 1].lo)
            stv_fig_hline(
                ax, comfort_bands[k].hi,
                &(stv_line_desc){
                    .color = STV_RGB(0x999999), .width = 0.8f, .dash = STV_DASH_DOTTED, .z = 1});
    }
    ax_band_labels(ax, y, s->ride.sweep.nspeeds);
    stv__fig_key(c, "comfort reactions: ISO 2631-1:1997 Annex C, a_w in m/s² (ranges overlap)");
    double *sets[1][STV_ROAD_CLASSES];
    for (int k = 0; k < STV_ROAD_CLASSES; k++) sets[0][k] = y[k];
    static const char *const what[1] = {"a_w [m/s^2]"};
    class_csv(s, c->csv, sets, 1, what);
    return 0;
}

int stv__fig_stroke_speed(stv__figctx *c)
{
    const stv_study *s = c->s;
    if (ride_missing(s)) return stv__fig_empty(c, ride_missing(s));
    int rc = stv__fig_new(c, 1, 2);
    if (rc) return rc;
    double *sets[2][STV_ROAD_CLASSES];
    /* Drawn in mm, as the tables and key results give strokes; the CSV in m. */
    const size_t ns = s->ride.sweep.nspeeds;
    double *mm = malloc(2 * STV_ROAD_CLASSES * (ns ? ns : 1) * sizeof *mm);
    if (!mm) return stv_error_set(c->err, STV_ERR_NOMEM, "out of memory");
    double *mm_sets[2][STV_ROAD_CLASSES];
    for (int q = 0; q < 2; q++)
        for (int k = 0; k < STV_ROAD_CLASSES; k++) {
            mm_sets[q][k] = mm + (q * STV_ROAD_CLASSES + k) * ns;
            for (size_t i = 0; i < ns; i++)
                mm_sets[q][k][i] = 1e3 * s->ride.sweep.rms[k][STV_ROAD_STROKE_FRONT + q][i];
        }
    for (int q = 0; q < 2; q++) {
        const int o = STV_ROAD_STROKE_FRONT + q;
        for (int k = 0; k < STV_ROAD_CLASSES; k++) sets[q][k] = s->ride.sweep.rms[k][o];
        char title[64];
        snprintf(title, sizeof title, "RMS %s", outs[o].name);
        stv_axes *ax = stv_fig_axes(
            c->fig, 0, q,
            &(stv_axes_desc){
                .title = title,
                .x = {.label = "speed V [m/s]",
                      .fixed = 1,
                      .min = 0,
                      .max = s->ride.sweep.speed[s->ride.sweep.nspeeds - 1]},
                .y = {.label = q ? "s_R RMS [mm]" : "s_F RMS [mm]", .scale = STV_SCALE_LOG},
                /* Below the plots: ten entries are wider than one panel. */
                .legend = q ? STV_LEGEND_NONE : STV_LEGEND_OUTSIDE_BOTTOM,
                .legend_title = "road class"});
        class_curves(s, ax, mm_sets[q], q == 0);
        /* One y range for both panels, so front and rear compare by eye. */
        double lo = s->cfg.optimize.stroke_limit, hi = lo;
        for (int k = 0; k < STV_ROAD_CLASSES; k++)
            for (size_t i = 0; i < s->ride.sweep.nspeeds; i++)
                for (int r = 0; r < 2; r++) {
                    const double y = s->ride.sweep.rms[k][STV_ROAD_STROKE_FRONT + r][i];
                    if (y > 0 && isfinite(y)) lo = fmin(lo, y), hi = fmax(hi, y);
                }
        if (lo > 0 && hi > lo) {
            lo *= 1e3, hi *= 1e3;
            stv_auto_limits(&lo, &hi, 0.05, 1);
            stv_axes_ylim(ax, lo, hi);
        }
        char lab[64], v[32];
        stv__fmt_value(v, sizeof v, 1e3 * s->cfg.optimize.stroke_limit);
        snprintf(lab, sizeof lab, "limit %s mm", v);
        stv_fig_hline(ax, 1e3 * s->cfg.optimize.stroke_limit,
                      &(stv_line_desc){.label = q == 0 ? lab : NULL,
                                       .color = STV_RED,
                                       .width = 1.6f,
                                       .dash = STV_DASH_DASHED,
                                       .z = 3});
    }
    stv__fig_key(c, "stroke: deflection relative to the road; limit: [optimize] stroke\\_limit");
    static const char *const what[2] = {"front stroke RMS [m]", "rear stroke RMS [m]"};
    class_csv(s, c->csv, sets, 2, what);
    free(mm);
    return 0;
}

/* ---------------------------------------------------------------- 47 */

int stv__fig_absorber_damped(stv__figctx *c)
{
    const stv_study *s = c->s;
    if (ride_missing(s)) return stv__fig_empty(c, ride_missing(s));
    const stv_absorber_comparison *a = &s->ride.absorber_cmp;
    if (!a->points)
        return stv__fig_empty(c, s->ride.tmd_note[0]
                                     ? s->ride.tmd_note
                                     : "no absorber configured (absorber mass ratio μ = 0)");
    int rc = stv__fig_new(c, 1, 1);
    if (rc) return rc;
    const stv_absorber_tuning *t = &a->tuned;
    char title[256], mu[32], f[32], z[32], ka[32], ca[32];
    stv__fmt_sig(mu, sizeof mu, t->mu, 3);
    stv__fmt_sig(f, sizeof f, t->f, 3);
    stv__fmt_sig(z, sizeof z, t->zeta, 3);
    stv__fmt_sig(ka, sizeof ka, t->absorber.stiffness, 3);
    stv__fmt_sig(ca, sizeof ca, t->absorber.damping, 3);
    snprintf(title, sizeof title,
             "Den Hartog on mode 1: μ = %s, f = %s, ζ = %s, k_A = %s N/m, c_A = %s N s/m", mu, f, z,
             ka, ca);
    const double kf = stv__freq_scale(s);
    /* Up to 4 × the highest of the four peaks: past it all curves are the
     * same roll-off, and the resonances would be squeezed into a corner. */
    double wtop = 0;
    const stv_band_stats *sts[4] = {&a->none_stats, &a->undamped_stats, &a->tuned_stats,
                                    &a->optimum_stats};
    for (int k = 0; k < 4; k++)
        if (isfinite(sts[k]->peak_omega)) wtop = fmax(wtop, 4 * sts[k]->peak_omega);
    if (!(wtop > a->omega[0]) || wtop > a->omega[a->points - 1]) wtop = a->omega[a->points - 1];
    stv_axes *ax = stv_fig_axes(c->fig, 0, 0,
                                &(stv_axes_desc){.title = title,
                                                 .x = {.label = stv__freq_axis_label(s),
                                                       .fixed = 1,
                                                       .min = a->omega[0] * kf,
                                                       .max = wtop * kf},
                                                 .y = {.label = "|y| [m]", .include_zero = 1},
                                                 .legend = STV_LEGEND_BEST});
    double *x = malloc(a->points * sizeof *x);
    if (!x) return stv_error_set(c->err, STV_ERR_NOMEM, "out of memory");
    for (size_t i = 0; i < a->points; i++) x[i] = a->omega[i] * kf;
    const double *amp[4] = {a->amp_none, a->amp_undamped, a->amp_tuned, a->amp_optimum};
    const stv_band_stats *st[4] = {&a->none_stats, &a->undamped_stats, &a->tuned_stats,
                                   &a->optimum_stats};
    /* Short names: the legend must fit beside the resonances of any vehicle. */
    static const char *const name[4] = {"no absorber", "undamped, k_A = m_A ω² (thesis)",
                                        "Den Hartog TMD", "min–max damper"};
    const stv_color col[4] = {STV_GRAY, STV_BLUE, STV_RED, STV_PURPLE};
    static const stv_dash dash[4] = {STV_DASH_DASHED, STV_DASH_SOLID, STV_DASH_SOLID,
                                     STV_DASH_DASHED};
    stv__ylimit l = {0};
    for (int k = 0; k < 4; k++) {
        char lab[240], pk[32], pw[32], rms[32], gain[64] = "";
        stv__fmt_sig(pk, sizeof pk, st[k]->peak, 3);
        stv__fmt_value(pw, sizeof pw, st[k]->peak_omega * kf);
        stv__fmt_sig(rms, sizeof rms, st[k]->rms, 3);
        if (k == 3) { /* the relative gain over Den Hartog's */
            char g[32];
            stv__fmt_sig(g, sizeof g, 100 * (st[3]->peak / st[2]->peak - 1), 3);
            snprintf(gain, sizeof gain, " (%s %% vs TMD)", g);
        }
        snprintf(lab, sizeof lab, "%s: peak %s m at %s %s, band RMS %s m%s", name[k], pk, pw,
                 stv__freq_unit(s), rms, gain);
        stv_fig_line(
            ax, x, amp[k], a->points,
            &(stv_line_desc){
                .label = lab, .color = col[k], .dash = dash[k], .width = k >= 2 ? 2.4f : 1.8f});
        const double px = st[k]->peak_omega * kf;
        stv_fig_scatter(
            ax, &px, &st[k]->peak, 1,
            &(stv_scatter_desc){
                .color = col[k], .marker = STV_MARKER_CIRCLE, .size = 8, .hollow = 1, .z = 5});
        stv__ylimit_add(&l, amp[k], a->points);
    }
    int clipped;
    const double top = stv__ylimit_top(&l, &clipped);
    stv__ylimit_free(&l);
    if (isfinite(top) && top > 0) stv_axes_ylim(ax, 0, top * 1.5); /* headroom for the legend */
    stv__fig_mark_excitation(c, ax);
    char key[160], F0[32];
    stv__fmt_value(F0, sizeof F0, s->cfg.excitation.force);
    snprintf(key, sizeof key,
             "bounce under F_0 = %s N at the CG; μ = m_A/m_1 (modal mass), ζ referred to ω_1", F0);
    stv__fig_key(c, key);
    char h0[48];
    snprintf(h0, sizeof h0, "%s", stv__freq_csv_header(s));
    const char *head[5] = {
        h0, "bounce amplitude, no absorber [m]", "bounce amplitude, undamped absorber [m]",
        "bounce amplitude, tuned mass damper [m]", "bounce amplitude, min-max damper [m]"};
    const double *cols[5] = {x, a->amp_none, a->amp_undamped, a->amp_tuned, a->amp_optimum};
    csv_columns(c->csv, a->points, 5, head, cols);
    free(x);
    return 0;
}

/* ---------------------------------------------------------------- 48 */

int stv__fig_opt_responses(stv__figctx *c)
{
    const stv_study *s = c->s;
    if (opt_missing(s)) return stv__fig_empty(c, opt_missing(s));
    const stv_road_response *b = &s->ride.response, *a = &s->opt.after;
    int rc = stv__fig_new(c, 2, 2);
    if (rc) return rc;
    frf_panels(c, b, a);
    char key[256], V[32], jb[32], ja[32];
    stv__fmt_value(V, sizeof V, s->ride.road.speed);
    stv__fmt_sig(jb, sizeof jb, b->rms_wk, 3);
    stv__fmt_sig(ja, sizeof ja, a->rms_wk, 3);
    snprintf(key, sizeof key, "dashed: optimum; class %c, V = %s m/s: a_w %s → %s m/s²",
             s->ride.road.road_class, V, jb, ja);
    stv__fig_key(c, key);
    frf_csv(c->csv, b, a, "nominal", "optimum");
    return 0;
}

/* ---------------------------------------------------------------- 49 */

/* The styles of figure 49, shared by its panels and its legend panel. */
enum { SC_J, SC_FAIL, SC_STROKE, SC_LIMIT, SC_NOMINAL, SC_NLINES };
static stv_line_desc scan_style(int k, int with_label)
{
    static const char *const label[SC_NLINES] = {
        "objective J (left axis)", "J where the stroke limit fails",
        "worst RMS stroke (right axis)", "stroke limit (right axis)", "nominal value"};
    stv_line_desc d[SC_NLINES] = {
        {.color = STV_PURPLE, .width = 2.0f, .z = 2},
        {.color = STV_RED, .width = 5.0f, .alpha = 0.45f, .z = 1},
        {.color = STV_ORANGE, .width = 1.4f},
        {.color = STV_ORANGE, .dash = STV_DASH_DASHED, .width = 1.2f},
        {.color = STV_GRAY, .dash = STV_DASH_DOTTED, .width = 1.2f},
    };
    d[k].label = with_label ? label[k] : NULL;
    return d[k];
}

static const stv_scatter_desc optimum_style = {
    .color = STV_BLACK, .marker = STV_MARKER_DIAMOND, .size = 9, .z = 5};

int stv__fig_opt_scans(stv__figctx *c)
{
    const stv_study *s = c->s;
    if (opt_missing(s)) return stv__fig_empty(c, opt_missing(s));
    const stv_opt_study *o = &s->opt;
    if (o->nscans < 1) return stv__fig_empty(c, "no parameter freed in [optimize] free");
    /* Data panels in up to two columns, the legend in a column of its own:
     * inside any panel it would hide a curve. */
    const int cols = o->nscans > 1 ? 2 : 1, rows = (o->nscans + 1) / 2;
    int rc = stv__fig_new(c, rows, cols + 1);
    if (rc) return rc;
    const double lim = o->problem.stroke_limit;
    size_t nmax = 0;
    for (int q = 0; q < o->nscans; q++) nmax = nmax > o->scan[q].points ? nmax : o->scan[q].points;
    double *worst = malloc((nmax ? nmax : 1) * 2 * sizeof *worst);
    if (!worst) return stv_error_set(c->err, STV_ERR_NOMEM, "out of memory");
    double *infeas = worst + nmax;
    for (int q = 0; q < o->nscans; q++) {
        const stv_opt_scan *sc = &o->scan[q];
        const int i = sc->param;
        for (size_t k = 0; k < sc->points; k++) {
            worst[k] = fmax(sc->stroke_front[k], sc->stroke_rear[k]);
            infeas[k] = worst[k] > lim * (1 + 1e-8) ? sc->objective[k] : NAN;
            worst[k] *= 1e3; /* strokes in mm, as the tables and key results give them */
        }
        char title[96], xl[48];
        snprintf(title, sizeof title, "%s (others at the optimum)", stv_opt_param_symbol(i));
        snprintf(xl, sizeof xl, "%s [%s]", stv_opt_param_symbol(i), stv_opt_param_unit(i));
        stv_axes *ax = stv_fig_axes(c->fig, q / cols, q % cols,
                                    &(stv_axes_desc){.title = title,
                                                     .x = {.label = xl, .scale = STV_SCALE_LOG},
                                                     .y = {.label = "J [m/s²]"},
                                                     .y2 = {.label = "RMS stroke [mm]"},
                                                     .legend = STV_LEGEND_NONE});
        stv_line_desc d;
        stv_fig_line(ax, sc->value, sc->objective, sc->points, (d = scan_style(SC_J, 0), &d));
        stv_fig_line(ax, sc->value, infeas, sc->points, (d = scan_style(SC_FAIL, 0), &d));
        d = scan_style(SC_STROKE, 0);
        d.y2 = 1;
        stv_fig_line(ax, sc->value, worst, sc->points, &d);
        d = scan_style(SC_LIMIT, 0);
        d.y2 = 1;
        stv_fig_hline(ax, lim * 1e3, &d);
        const double xo = sc->value[sc->at_index], jo = sc->objective[sc->at_index];
        stv_fig_scatter(ax, &xo, &jo, 1, &optimum_style);
        stv_fig_vline(ax, o->result.params0[i], (d = scan_style(SC_NOMINAL, 0), &d));
    }
    /* The legend panel: the same styles on no data. */
    stv_axes *lg = stv_fig_axes(
        c->fig, 0, cols,
        &(stv_axes_desc){.frameless = 1, .rowspan = rows, .legend = STV_LEGEND_UPPER_LEFT});
    const double none = NAN;
    for (int k = 0; k < SC_NLINES; k++) {
        stv_line_desc d = scan_style(k, 1);
        stv_fig_line(lg, &none, &none, 1, &d);
    }
    stv_scatter_desc od = optimum_style;
    od.label = "optimum";
    stv_fig_scatter(lg, &none, &none, 1, &od);
    free(worst);
    char key[200], jb[32], ja[32];
    stv__fmt_sig(jb, sizeof jb, o->result.before.objective, 4);
    stv__fmt_sig(ja, sizeof ja, o->result.after.objective, 4);
    snprintf(key, sizeof key, "J: weighted a_w, class %c; %s → %s m/s² (%.1f %% better)",
             o->problem.road_class, jb, ja, o->result.improvement_pct);
    stv__fig_key(c, key);
    /* CSV: per freed parameter its own value column (the grids differ). */
    for (int q = 0; q < o->nscans; q++) {
        char h[4][64];
        const int i = o->scan[q].param;
        snprintf(h[0], sizeof h[0], "%s [%s]", stv_opt_param_short(i), stv_opt_param_unit(i));
        snprintf(h[1], sizeof h[1], "objective along %s [m/s^2]", stv_opt_param_short(i));
        snprintf(h[2], sizeof h[2], "front stroke RMS along %s [m]", stv_opt_param_short(i));
        snprintf(h[3], sizeof h[3], "rear stroke RMS along %s [m]", stv_opt_param_short(i));
        for (int k = 0; k < 4; k++) stv__csv_text(c->csv, 4 * q + k, h[k]);
    }
    stv__csv_end(c->csv);
    for (size_t k = 0; k < nmax; k++) {
        for (int q = 0; q < o->nscans; q++) {
            const stv_opt_scan *sc = &o->scan[q];
            const int in = k < sc->points;
            stv__csv_num(c->csv, 4 * q, in ? sc->value[k] : NAN);
            stv__csv_num(c->csv, 4 * q + 1, in ? sc->objective[k] : NAN);
            stv__csv_num(c->csv, 4 * q + 2, in ? sc->stroke_front[k] : NAN);
            stv__csv_num(c->csv, 4 * q + 3, in ? sc->stroke_rear[k] : NAN);
        }
        stv__csv_end(c->csv);
    }
    return 0;
}

/* 50: the Pareto front of comfort against road holding (docs/ride.md §5). */
int stv__fig_opt_pareto(stv__figctx *c)
{
    const stv_study *s = c->s;
    if (opt_missing(s)) return stv__fig_empty(c, opt_missing(s));
    const stv_opt_pareto *pf = &s->opt.pareto;
    if (pf->npoints < 2) return stv__fig_empty(c, "no Pareto front computed");
    int rc = stv__fig_new(c, 1, 1);
    if (rc) return rc;
    char title[160];
    snprintf(
        title, sizeof title,
        "%d optima of w a_w/a_{w,nom} + (1 − w) R/R_{nom}, w = 1 … 0, class %c, constraints held",
        pf->npoints, s->opt.problem.road_class);
    stv_axes *ax = stv_fig_axes(
        c->fig, 0, 0,
        &(stv_axes_desc){.title = title,
                         .x = {.label = "road holding R: RMS dynamic / static tyre load [-]"},
                         .y = {.label = "comfort a_w [m/s²]"},
                         .legend = STV_LEGEND_BEST});
    stv_fig_line(ax, pf->holding, pf->comfort, (size_t)pf->npoints,
                 &(stv_line_desc){.label = "Pareto front (optima)",
                                  .color = STV_PURPLE,
                                  .width = 1.8f,
                                  .marker = STV_MARKER_CIRCLE,
                                  .marker_size = 5,
                                  .z = 2});
    const double nx = pf->nominal_holding, ny = pf->nominal_comfort;
    stv_fig_scatter(ax, &nx, &ny, 1,
                    &(stv_scatter_desc){.label = "nominal",
                                        .color = STV_BLACK,
                                        .marker = STV_MARKER_SQUARE,
                                        .size = 9,
                                        .z = 4});
    const double ox = s->opt.result.after.holding, oy = s->opt.result.after.comfort;
    stv_scatter_desc od = optimum_style;
    od.label = "the [optimize] optimum";
    stv_fig_scatter(ax, &ox, &oy, 1, &od);
    const char *head[4] = {"comfort weight w [-]", "road holding R [-]", "comfort a_w [m/s^2]",
                           "feasible [-]"};
    double *feas = malloc((size_t)pf->npoints * sizeof *feas);
    if (!feas) return stv_error_set(c->err, STV_ERR_NOMEM, "out of memory");
    for (int k = 0; k < pf->npoints; k++) feas[k] = pf->feasible[k];
    const double *col[4] = {pf->weight, pf->holding, pf->comfort, feas};
    csv_columns(c->csv, (size_t)pf->npoints, 4, head, col);
    free(feas);
    return 0;
}

/* 51: the carpet plot: a_w against R over kF × cF, lines of constant kF and cF. */
int stv__fig_opt_carpet(stv__figctx *c)
{
    const stv_study *s = c->s;
    if (opt_missing(s)) return stv__fig_empty(c, opt_missing(s));
    const stv_opt_carpet *cp = &s->opt.carpet;
    if (cp->nk < 2 || cp->nc < 2) return stv__fig_empty(c, "no carpet computed");
    int rc = stv__fig_new(c, 1, 1);
    if (rc) return rc;
    stv_axes *ax = stv_fig_axes(
        c->fig, 0, 0,
        &(stv_axes_desc){
            .title = "k_F and c_F over the [optimize] bounds × nominal (the others nominal)",
            .x = {.label = "road holding R: RMS dynamic / static tyre load [-]"},
            .y = {.label = "comfort a_w [m/s²]"},
            .legend = STV_LEGEND_BEST});
    const int nk = cp->nk, nc = cp->nc, n = nk > nc ? nk : nc;
    double *x = malloc(2 * (size_t)n * sizeof *x);
    if (!x) return stv_error_set(c->err, STV_ERR_NOMEM, "out of memory");
    double *y = x + n;
    for (int i = 0; i < nk; i++) { /* constant kF, cF varies */
        for (int j = 0; j < nc; j++) x[j] = cp->holding[i * nc + j], y[j] = cp->comfort[i * nc + j];
        stv_fig_line(ax, x, y, (size_t)nc,
                     &(stv_line_desc){.label = i == 0 ? "constant k_F (c_F varies)" : NULL,
                                      .color = STV_BLUE,
                                      .width = 1.2f,
                                      .z = 1});
    }
    for (int j = 0; j < nc; j++) { /* constant cF, kF varies */
        for (int i = 0; i < nk; i++) x[i] = cp->holding[i * nc + j], y[i] = cp->comfort[i * nc + j];
        stv_fig_line(ax, x, y, (size_t)nk,
                     &(stv_line_desc){.label = j == 0 ? "constant c_F (k_F varies)" : NULL,
                                      .color = STV_ORANGE,
                                      .width = 1.2f,
                                      .dash = STV_DASH_DASHED,
                                      .z = 1});
    }
    free(x);
    const double nx = s->opt.result.before.holding, ny = s->opt.result.before.comfort;
    stv_fig_scatter(ax, &nx, &ny, 1,
                    &(stv_scatter_desc){.label = "nominal",
                                        .color = STV_BLACK,
                                        .marker = STV_MARKER_SQUARE,
                                        .size = 9,
                                        .z = 4});
    char key[160], lo[32], hi[32];
    stv__fmt_sig(lo, sizeof lo, s->opt.problem.bound_lo, 3);
    stv__fmt_sig(hi, sizeof hi, s->opt.problem.bound_hi, 3);
    snprintf(key, sizeof key, "%d × %d grid, log-spaced over %s … %s × nominal; class %c", nk, nc,
             lo, hi, s->opt.problem.road_class);
    stv__fig_key(c, key);
    stv__csv_text(c->csv, 0, "kF [N/m]");
    stv__csv_text(c->csv, 1, "cF [N s/m]");
    stv__csv_text(c->csv, 2, "comfort a_w [m/s^2]");
    stv__csv_text(c->csv, 3, "road holding R [-]");
    stv__csv_end(c->csv);
    for (int i = 0; i < nk; i++)
        for (int j = 0; j < nc; j++) {
            stv__csv_num(c->csv, 0, cp->kf[i]);
            stv__csv_num(c->csv, 1, cp->cf[j]);
            stv__csv_num(c->csv, 2, cp->comfort[i * nc + j]);
            stv__csv_num(c->csv, 3, cp->holding[i * nc + j]);
            stv__csv_end(c->csv);
        }
    return 0;
}
