/* figures_compare.c: the figures of `stv compare`, built from two studies: frequency responses,
 * poles, ride and stability, the base vehicle dashed grey under the proposal in colour. The
 * axes are in the base's [frequency] unit; the CSV holds both vehicles, one row per point with
 * the vehicle named in the first column (their grids differ). */
#include "stv/figures_compare.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "study/figures_internal.h"

/* The two studies and the build context of the one figure (c.s is the base). */
typedef struct cmp_ctx {
    stv__figctx c;
    const stv_study *side[2]; /* base, proposal */
} cmp_ctx;

typedef int (*cmp_builder)(cmp_ctx *x);

#define BASE_COLOR STV_RGB(0x8a8a8a) /* the base: dashed grey, under the proposal */
static const char *const side_name[2] = {"base", "proposal"};

/* Legends say only "base" and "proposal" (a vehicle's name may be long); the footer names the
 * vehicles, or their files when both have the same name (cmp_new). */
static const char *file_name(const char *path)
{
    const char *slash = strrchr(path, '/');
    return slash ? slash + 1 : path;
}

/* The base dashed grey, the proposal solid in `color`. */
static stv_line_desc side_line(int k, stv_color color, const char *label)
{
    return k == 0 ? (stv_line_desc){.label = label,
                                    .color = BASE_COLOR,
                                    .dash = STV_DASH_DASHED,
                                    .width = 1.8f,
                                    .z = 0}
                  : (stv_line_desc){.label = label, .color = color, .width = 2.0f, .z = 1};
}

static int cmp_new(cmp_ctx *x, int rows, int cols)
{
    stv__figctx *c = &x->c;
    /* A footer is one line: 200 bytes of each name are more than it holds. */
    char title[256], footer[720];
    snprintf(title, sizeof title, "Figure %d: %s", c->e->number, c->e->caption);
    const stv_config *cb = &x->side[0]->cfg, *cp = &x->side[1]->cfg;
    if (strcmp(cb->vehicle.name, cp->vehicle.name) != 0)
        snprintf(footer, sizeof footer, "base: %.200s · proposal: %.200s", cb->vehicle.name,
                 cp->vehicle.name);
    else
        snprintf(footer, sizeof footer, "base: %.200s · proposal: %.200s", file_name(cb->source),
                 file_name(cp->source));
    return stv_figure_create(&c->fig,
                             &(stv_figure_desc){.width = c->st->width,
                                                .height = c->st->height,
                                                .title = c->st->no_titles ? NULL : title,
                                                .footer = c->st->no_titles ? NULL : footer,
                                                .source = c->st->source,
                                                .rows = rows,
                                                .cols = cols},
                             c->err);
}

/* A note in the panel naming the side that has nothing to draw. */
static void note_missing(stv_axes *ax, const cmp_ctx *x, int k, const char *why, double y)
{
    char text[320];
    snprintf(text, sizeof text, "%s: %s", side_name[k], why);
    stv__fig_note(ax, 0.01, y, STV_ALIGN_LEFT, STV_ALIGN_TOP, text);
}

/* ---- 1: frequency responses to the force F0 ------------------------------------------- */

static int fig_frf(cmp_ctx *x)
{
    const stv_study *b = x->side[0];
    const double kf = stv__freq_scale(b);
    int rc = cmp_new(x, 2, 1);
    if (rc) return rc;
    double wmax = fmax(x->side[0]->wmax, x->side[1]->wmax);
    /* Two vehicles an order of magnitude apart (a bicycle and a car, a soft thesis bike and a
     * road bike) share no linear scale: on one the other is a flat line. Then both axes are
     * logarithmic, from below the lowest mode. */
    double wn[2], peak[2][2];
    for (int k = 0; k < 2; k++) {
        const stv_pole *p0 = stv_modal_mode(&x->side[k]->modal, 0);
        wn[k] = p0 ? p0->wn : NAN;
        for (int j = 0; j < 2; j++) {
            const stv_peak *pk = stv_frf_highest_peak(&x->side[k]->frf, j);
            peak[k][j] = pk ? pk->amplitude : NAN;
        }
    }
    const int logs = fmax(wn[0], wn[1]) > 3 * fmin(wn[0], wn[1]) ||
                     fmax(peak[0][0], peak[1][0]) > 10 * fmin(peak[0][0], peak[1][0]) ||
                     fmax(peak[0][1], peak[1][1]) > 10 * fmin(peak[0][1], peak[1][1]);
    const double wmin = logs ? 0.3 * fmin(wn[0], wn[1]) : 0;
    stv__csv_text(x->c.csv, 0, "vehicle [text]");
    stv__csv_text(x->c.csv, 1, stv__freq_csv_header(b));
    for (int j = 0; j < 2; j++) {
        const stv__coord_info *ci = stv__coord((stv_dof_kind)j);
        char title[160];
        snprintf(title, sizeof title, "%s amplitude under the force F_0 at the CG", ci->name);
        stv_axes *ax = stv_fig_axes(
            x->c.fig, j, 0,
            &(stv_axes_desc){
                .title = title,
                .x = {.label = stv__freq_axis_label(b),
                      .scale = logs ? STV_SCALE_LOG : STV_SCALE_LINEAR,
                      .fixed = 1,
                      .min = wmin * kf,
                      .max = wmax * kf},
                .y = {.label = ci->amp_label, .scale = logs ? STV_SCALE_LOG : STV_SCALE_LINEAR},
                .legend = logs ? STV_LEGEND_BEST : STV_LEGEND_UPPER_RIGHT});
        stv__csv_text(x->c.csv, 2 + j, ci->amp_csv);
        stv__ylimit l = {0};
        for (int k = 0; k < 2; k++) {
            const stv_frf *f = &x->side[k]->frf;
            double *w = malloc((f->points ? f->points : 1) * sizeof *w);
            if (!w) {
                stv__ylimit_free(&l);
                return stv_error_set(x->c.err, STV_ERR_NOMEM, "out of memory");
            }
            for (size_t i = 0; i < f->points; i++) w[i] = f->omega[i] * kf;
            stv_line_desc d = side_line(k, ci->color, side_name[k]);
            stv_fig_line(ax, w, f->amp[j], f->points, &d);
            stv__ylimit_add(&l, f->amp[j], f->points);
            free(w);
        }
        int clipped = 0;
        double top = stv__ylimit_top(&l, &clipped);
        stv__ylimit_free(&l);
        if (!isfinite(top) || top <= 0) top = 1;
        if (!logs)
            stv_axes_ylim(ax, 0, top * (clipped ? 1.0 : 1.08));
        else if (clipped)
            stv_axes_ylim(ax, NAN, top);
        if (clipped)
            stv__fig_note(ax, 0.01, 0.97, STV_ALIGN_LEFT, STV_ALIGN_TOP,
                          "unbounded peak (zero damping): curve clipped");
        else if (logs && j == 0)
            stv__fig_note(ax, 0.01, 0.03, STV_ALIGN_LEFT, STV_ALIGN_BOTTOM,
                          "log scales: the two vehicles differ by more than 3× in frequency or "
                          "10× in amplitude");
    }
    stv__csv_end(x->c.csv);
    for (int k = 0; k < 2; k++) {
        const stv_frf *f = &x->side[k]->frf;
        for (size_t i = 0; i < f->points; i++) {
            stv__csv_text(x->c.csv, 0, side_name[k]);
            stv__csv_num(x->c.csv, 1, f->omega[i] * kf);
            stv__csv_num(x->c.csv, 2, f->amp[0][i]);
            stv__csv_num(x->c.csv, 3, f->amp[1][i]);
            stv__csv_end(x->c.csv);
        }
    }
    return 0;
}

/* ---- 2: poles in the s-plane ------------------------------------------------------------ */

/* The base's poles: hollow grey circles, under the proposal's markers. */
static stv_scatter_desc base_markers(const char *label)
{
    return (stv_scatter_desc){.label = label,
                              .color = BASE_COLOR,
                              .marker = STV_MARKER_CIRCLE,
                              .hollow = 1,
                              .size = 11,
                              .edge_width = 1.5f,
                              .z = 4};
}

static stv_color kind_color(stv_dof_kind k)
{
    static const stv_color c[] = {STV_GREEN, STV_BLUE, STV_ORANGE, STV_BROWN, STV_RED};
    return k < sizeof c / sizeof c[0] ? c[k] : STV_PURPLE;
}

/* The modes as points (ω_n, ζ) on a log frequency axis, which holds two vehicles of any
 * sizes (on the s-plane a bicycle's poles sit at the origin of a car's); the proposal's
 * coloured by what each mode moves (bounce, pitch, a wheel). */
static int mode_map(cmp_ctx *x, stv_axes *ax)
{
    const double kf = stv__freq_scale(x->side[0]);
    for (int k = 0; k < 2; k++) {
        const stv_modal *md = &x->side[k]->modal;
        for (int kind = 0; kind < STV_NCOORDS; kind++) {
            double wn[STV_MAX_STATE], zeta[STV_MAX_STATE];
            size_t n = 0;
            for (int m = 0; m < md->nmodes; m++) {
                const stv_pole *p = stv_modal_mode(md, m);
                if (k == 0 ? kind > 0 : (int)p->kind != kind) continue;
                wn[n] = p->wn * kf;
                zeta[n++] = p->zeta;
            }
            if (!n) continue;
            /* Short entries: a legend of long ones leaves the panel. */
            char label[64];
            snprintf(label, sizeof label, "%s", stv_mode_kind_name((stv_dof_kind)kind));
            const stv_scatter_desc base = base_markers("base, all");
            stv_fig_scatter(ax, wn, zeta, n,
                            k == 0 ? &base
                                   : &(stv_scatter_desc){.label = label,
                                                         .color = kind_color((stv_dof_kind)kind),
                                                         .marker = STV_MARKER_DIAMOND,
                                                         .size = 8,
                                                         .z = 5});
        }
    }
    return 0;
}

static int fig_poles(cmp_ctx *x)
{
    const stv_study *b = x->side[0];
    const double kf = stv__freq_scale(b);
    const int hz = b->cfg.frequency.unit == STV_UNIT_HZ;
    int rc = cmp_new(x, 1, 2);
    if (rc) return rc;
    stv_axes *ax = stv_fig_axes(
        x->c.fig, 0, 0,
        &(stv_axes_desc){.title = "poles (the absorber left out)",
                         .x = {.label = hz ? "Re s/2π [Hz]" : "Re s [rad/s]", .include_zero = 1},
                         .y = {.label = hz ? "Im s/2π [Hz]" : "Im s [rad/s]", .include_zero = 1},
                         .legend = STV_LEGEND_BEST});
    stv_fig_vline(ax, 0, &(stv_line_desc){.color = STV_GRAY, .width = 0.8f});
    stv_fig_hline(ax, 0, &(stv_line_desc){.color = STV_GRAY, .width = 0.8f});
    stv__csv_text(x->c.csv, 0, "vehicle [text]");
    stv__csv_text(x->c.csv, 1, hz ? "Re s/2pi [Hz]" : "Re s [rad/s]");
    stv__csv_text(x->c.csv, 2, hz ? "Im s/2pi [Hz]" : "Im s [rad/s]");
    stv__csv_text(x->c.csv, 3, "mode [text]");
    stv__csv_end(x->c.csv);
    for (int k = 0; k < 2; k++) {
        const stv_modal *md = &x->side[k]->modal;
        double re[STV_MAX_STATE], im[STV_MAX_STATE];
        for (int p = 0; p < md->npoles; p++) {
            re[p] = creal(md->pole[p].s) * kf;
            im[p] = cimag(md->pole[p].s) * kf;
            stv__csv_text(x->c.csv, 0, side_name[k]);
            stv__csv_num(x->c.csv, 1, re[p]);
            stv__csv_num(x->c.csv, 2, im[p]);
            stv__csv_text(x->c.csv, 3, stv_mode_kind_name(md->pole[p].kind));
            stv__csv_end(x->c.csv);
        }
        const stv_scatter_desc base = base_markers(side_name[0]);
        stv_fig_scatter(ax, re, im, (size_t)md->npoles,
                        k == 0 ? &base
                               : &(stv_scatter_desc){.label = side_name[k],
                                                     .color = STV_RED,
                                                     .marker = STV_MARKER_CROSS,
                                                     .size = 9,
                                                     .edge_width = 2.0f,
                                                     .z = 5});
    }
    return mode_map(x, stv_fig_axes(x->c.fig, 0, 1,
                                    &(stv_axes_desc){.title = "each mode's ζ against ω_n",
                                                     .x = {.label = hz ? "f_n [Hz]" : "ω_n [rad/s]",
                                                           .scale = STV_SCALE_LOG,
                                                           .margin = 0.1},
                                                     .y = {.label = "ζ [-]", .include_zero = 1},
                                                     .legend = STV_LEGEND_BEST,
                                                     .legend_title = "modes"}));
}

/* ---- 3: ride on the road: comfort and stroke against speed ------------------------------ */

static int fig_ride(cmp_ctx *x)
{
    int rc = cmp_new(x, 1, 2);
    if (rc) return rc;
    stv_axes *aw = stv_fig_axes(x->c.fig, 0, 0,
                                &(stv_axes_desc){.title = "comfort: a_w at the rider",
                                                 .x = {.label = "speed V [m/s]"},
                                                 .y = {.label = "a_w [m/s^2]", .include_zero = 1},
                                                 .legend = STV_LEGEND_UPPER_LEFT});
    stv_axes *st = stv_fig_axes(x->c.fig, 0, 1,
                                &(stv_axes_desc){.title = "RMS suspension stroke",
                                                 .x = {.label = "speed V [m/s]"},
                                                 .y = {.label = "stroke [mm]", .include_zero = 1},
                                                 .legend = STV_LEGEND_UPPER_LEFT});
    stv__csv_text(x->c.csv, 0, "vehicle [text]");
    stv__csv_text(x->c.csv, 1, "road class [text]");
    stv__csv_text(x->c.csv, 2, "speed [m/s]");
    stv__csv_text(x->c.csv, 3, "a_w [m/s^2]");
    stv__csv_text(x->c.csv, 4, "front RMS stroke [m]");
    stv__csv_text(x->c.csv, 5, "rear RMS stroke [m]");
    stv__csv_end(x->c.csv);
    double note_y = 0.80;
    for (int k = 0; k < 2; k++) {
        const stv_study *s = x->side[k];
        const stv_ride *r = &s->ride;
        if (!r->ok) {
            note_missing(aw, x, k, "ride not analysed", note_y);
            note_y -= 0.1;
            continue;
        }
        const int cls = s->cfg.road.road_class - 'A';
        const stv_road_sweep *sw = &r->sweep;
        double *mm = malloc(2 * (sw->nspeeds ? sw->nspeeds : 1) * sizeof *mm);
        if (!mm) return stv_error_set(x->c.err, STV_ERR_NOMEM, "out of memory");
        for (size_t i = 0; i < sw->nspeeds; i++) {
            mm[i] = 1e3 * sw->rms[cls][STV_ROAD_STROKE_FRONT][i];
            mm[sw->nspeeds + i] = 1e3 * sw->rms[cls][STV_ROAD_STROKE_REAR][i];
            char c[2] = {s->cfg.road.road_class, 0};
            stv__csv_text(x->c.csv, 0, side_name[k]);
            stv__csv_text(x->c.csv, 1, c);
            stv__csv_num(x->c.csv, 2, sw->speed[i]);
            stv__csv_num(x->c.csv, 3, sw->rms_wk[cls][i]);
            stv__csv_num(x->c.csv, 4, sw->rms[cls][STV_ROAD_STROKE_FRONT][i]);
            stv__csv_num(x->c.csv, 5, sw->rms[cls][STV_ROAD_STROKE_REAR][i]);
            stv__csv_end(x->c.csv);
        }
        char label[64];
        snprintf(label, sizeof label, "%s, class %c", side_name[k], s->cfg.road.road_class);
        stv_line_desc d = side_line(k, STV_PURPLE, label);
        stv_fig_line(aw, sw->speed, sw->rms_wk[cls], sw->nspeeds, &d);
        for (int q = 0; q < 2; q++) {
            snprintf(label, sizeof label, "%s %s", side_name[k], q ? "rear" : "front");
            d = side_line(k, q ? STV_BROWN : STV_ORANGE, label);
            if (k == 0 && q) d.dash = STV_DASH_DOTTED; /* the base's two sides apart */
            stv_fig_line(st, sw->speed, mm + q * sw->nspeeds, sw->nspeeds, &d);
        }
        free(mm);
    }
    return 0;
}

/* ---- 4: out-of-plane stability ---------------------------------------------------------- */

static stv_color track_color(int k)
{
    const stv_lateral_mode m = stv_stability_track_mode(k);
    return m == STV_MODE_WEAVE ? STV_BLUE : m == STV_MODE_CAPSIZE ? STV_RED : STV_GREEN;
}

static int fig_stability(cmp_ctx *x)
{
    int rc = cmp_new(x, 1, 1);
    if (rc) return rc;
    /* The y range holds weave and capsize of both (castering may leave it below). */
    double lim = 1, vmax = 0;
    for (int k = 0; k < 2; k++) {
        const stv_study_stability *sb = &x->side[k]->stab;
        if (!sb->run) continue;
        vmax = fmax(vmax, sb->st.speed[sb->st.points - 1]);
        for (int i = 0; i < sb->st.points; i++)
            for (int t = 0; t < 3; t++) lim = fmax(lim, fabs(creal(sb->st.ev[t][i])));
    }
    lim *= 1.1;
    stv_axes *ax = stv_fig_axes(
        x->c.fig, 0, 0,
        &(stv_axes_desc){.title = "real parts of the Whipple model's eigenvalues against speed",
                         .x = {.label = "speed v [m/s]", .fixed = 1, .max = vmax > 0 ? vmax : 1},
                         .y = {.label = "Re λ [1/s]", .fixed = 1, .min = -lim, .max = lim},
                         .legend = STV_LEGEND_OUTSIDE_RIGHT});
    stv_fig_hline(ax, 0, &(stv_line_desc){.color = STV_GRAY, .width = 0.8f});
    stv__csv_text(x->c.csv, 0, "vehicle [text]");
    stv__csv_text(x->c.csv, 1, "speed [m/s]");
    static const char *const track_csv[STV_STABILITY_TRACKS] = {
        "weave 1 Re [1/s]", "weave 2 Re [1/s]", "capsize Re [1/s]", "castering Re [1/s]"};
    for (int t = 0; t < STV_STABILITY_TRACKS; t++) stv__csv_text(x->c.csv, 2 + t, track_csv[t]);
    stv__csv_end(x->c.csv);
    for (int k = 0; k < 2; k++) {
        const stv_study_stability *sb = &x->side[k]->stab;
        if (!sb->run) {
            note_missing(ax, x, k, "no [stability] section", k ? 0.87 : 0.97);
            continue;
        }
        const stv_stability *s = &sb->st;
        double *re = malloc((size_t)s->points * sizeof *re);
        if (!re) return stv_error_set(x->c.err, STV_ERR_NOMEM, "out of memory");
        for (int t = 0; t < STV_STABILITY_TRACKS; t++) {
            if (t == 1) continue; /* weave's pair: the same real part */
            for (int i = 0; i < s->points; i++) re[i] = creal(s->ev[t][i]);
            char label[240];
            snprintf(label, sizeof label, "%s %s", side_name[k],
                     stv_stability_mode_name(stv_stability_track_mode(t)));
            stv_line_desc d = side_line(k, track_color(t), label);
            if (k == 0) d.label = t == 0 ? "base (all modes)" : NULL;
            stv_fig_line(ax, s->speed, re, (size_t)s->points, &d);
        }
        free(re);
        for (int i = 0; i < s->points; i++) {
            stv__csv_text(x->c.csv, 0, side_name[k]);
            stv__csv_num(x->c.csv, 1, s->speed[i]);
            for (int t = 0; t < STV_STABILITY_TRACKS; t++)
                stv__csv_num(x->c.csv, 2 + t, creal(s->ev[t][i]));
            stv__csv_end(x->c.csv);
        }
    }
    return 0;
}

/* ---- catalogue ---------------------------------------------------------------------------- */

typedef struct cmp_row {
    stv_figure_entry e;
    cmp_builder build;
} cmp_row;

static const cmp_row catalogue[] = {
    {{1, "frequency-response", "Frequency Responses to the Harmonic Force", "frequency"}, fig_frf},
    {{2, "poles", "Poles in the S-Plane and the Damping of Each Mode", "modal"}, fig_poles},
    {{3, "ride", "Ride Comfort and Suspension Stroke against Speed", "ride"}, fig_ride},
    {{4, "stability", "Out-of-Plane Stability against Speed", "stability"}, fig_stability},
};

#define NCMP ((int)(sizeof catalogue / sizeof catalogue[0]))

int stv_compare_figures_count(void)
{
    return NCMP;
}

const stv_figure_entry *stv_compare_figures_entry(int i)
{
    return i >= 0 && i < NCMP ? &catalogue[i].e : NULL;
}

int stv_compare_figures_applies(const stv_study *base, const stv_study *proposal, int i)
{
    if (i < 0 || i >= NCMP) return 0;
    if (catalogue[i].build == fig_stability) return base->stab.run || proposal->stab.run;
    if (catalogue[i].build == fig_ride) return base->ride.ok || proposal->ride.ok;
    return 1;
}

void stv_compare_figures_basename(const stv_figure_entry *e, char *buf, size_t size)
{
    if (!buf || !size) return;
    if (e)
        snprintf(buf, size, "cmp%02d-%s", e->number, e->slug);
    else
        buf[0] = '\0';
}

int stv_compare_figures_build(const stv_study *base, const stv_study *proposal, int i,
                              const stv_figure_style *st, stv_figure **fig, stv_buf *csv,
                              stv_error *err)
{
    if (fig) *fig = NULL;
    if (!base || !proposal || !st || !fig || !csv)
        return stv_error_set(err, STV_ERR_INPUT, "stv_compare_figures_build: NULL argument");
    if (i < 0 || i >= NCMP)
        return stv_error_set(err, STV_ERR_INPUT, "comparison figure %d out of range 0..%d", i,
                             NCMP - 1);
    cmp_ctx x = {.c = {.s = base, .e = &catalogue[i].e, .st = st, .csv = csv, .err = err},
                 .side = {base, proposal}};
    int rc = catalogue[i].build(&x);
    if (!rc) rc = stv__fig_finish(&x.c);
    if (rc) {
        stv_figure_free(x.c.fig);
        stv_error_wrap(err, "comparison figure %d (%s)", x.c.e->number, x.c.e->slug);
        return rc;
    }
    *fig = x.c.fig;
    return 0;
}
