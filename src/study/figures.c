/* figures.c: the catalogue of the study figures (41 of the thesis, 42 on beyond it), dispatch to
 * their builders, and the helpers they share. */
#include "study/figures_internal.h"

#include "stv/fmt_num.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* One row per thesis figure. `title` overrides the caption in the figure's
 * own title where the catalogue caption carries an editorial remark. */
typedef struct fig_row {
    stv_figure_entry e;
    const char *title;
    stv__fig_builder build;
} fig_row;

#define ROW(num, slug, cap, sec, fn)                                                               \
    {                                                                                              \
        {num, slug, cap, sec}, NULL, fn                                                            \
    }

static const fig_row catalogue[] = {
    ROW(1, "springs", "Springs", "background", stv__fig_springs),
    ROW(2, "dampers", "Dampers", "background", stv__fig_dampers),
    ROW(3, "absorber-resonance", "Dynamic Vibration Absorber Resonance", "background",
        stv__fig_absorber_resonance),
    ROW(4, "half-car-model", "Half-Car Model", "model", stv__fig_schematic),
    ROW(5, "dynamic-response", "System Dynamic Response", "modal", stv__fig_time_response),
    ROW(6, "poles", "Poles in S-Plane", "modal", stv__fig_poles),
    ROW(7, "mode-1", "1st Mode", "modal", stv__fig_mode),
    ROW(8, "mode-2", "2nd Mode", "modal", stv__fig_mode),
    ROW(9, "mode-3", "3rd Mode", "modal", stv__fig_mode),
    ROW(10, "mode-4", "4th Mode", "modal", stv__fig_mode),
    ROW(11, "amplitude-bounce", "Amplitude in Bounce Mode", "frequency", stv__fig_frf_nominal),
    ROW(12, "amplitude-pitch", "Amplitude in Pitch Mode", "frequency", stv__fig_frf_nominal),
    /* The thesis prints figure 12's caption again under figure 13. */
    {{13, "phase-bounce",
      "Phase Angle in Bounce Mode (corrected: the thesis repeats the caption of Figure 12 here)",
      "frequency"},
     "Phase Angle in Bounce Mode",
     stv__fig_frf_nominal},
    ROW(14, "phase-pitch", "Phase Angle in Pitch Mode", "frequency", stv__fig_frf_nominal),
    ROW(15, "mass-amplitude-bounce", "Mass Perturbation for Amp in Bounce Mode", "perturbation",
        stv__fig_frf_perturbation),
    ROW(16, "mass-amplitude-pitch", "Mass Perturbation for Amp in Pitch Mode", "perturbation",
        stv__fig_frf_perturbation),
    ROW(17, "mass-phase-bounce", "Mass Perturbation for Phase in Bounce Mode", "perturbation",
        stv__fig_frf_perturbation),
    ROW(18, "mass-phase-pitch", "Mass Perturbation for Phase in Pitch Mode", "perturbation",
        stv__fig_frf_perturbation),
    ROW(19, "spring-amplitude-bounce", "Spring Perturbation for Amp in Bounce Mode", "perturbation",
        stv__fig_frf_perturbation),
    ROW(20, "spring-amplitude-pitch", "Spring Perturbation for Amp in Pitch Mode", "perturbation",
        stv__fig_frf_perturbation),
    ROW(21, "spring-phase-bounce", "Spring Perturbation for Phase in Bounce Mode", "perturbation",
        stv__fig_frf_perturbation),
    ROW(22, "spring-phase-pitch", "Spring Perturbation for Phase in Pitch Mode", "perturbation",
        stv__fig_frf_perturbation),
    ROW(23, "damper-amplitude-bounce", "Damper Perturbation for Amp in Bounce Mode", "perturbation",
        stv__fig_frf_perturbation),
    ROW(24, "damper-amplitude-pitch", "Damper Perturbation for Amp in Pitch Mode", "perturbation",
        stv__fig_frf_perturbation),
    ROW(25, "damper-phase-bounce", "Damper Perturbation for Phase in Bounce Mode", "perturbation",
        stv__fig_frf_perturbation),
    ROW(26, "damper-phase-pitch", "Damper Perturbation for Phase in Pitch Mode", "perturbation",
        stv__fig_frf_perturbation),
    ROW(27, "dynamic-response-absorber", "Dynamic Response of System with Absorber", "absorber",
        stv__fig_time_response_absorber),
    ROW(28, "absorber-spring-amplitude-bounce",
        "Absorber Spring Perturbation for Amp in Primary Bounce Mode", "absorber",
        stv__fig_frf_absorber),
    ROW(29, "absorber-spring-amplitude-pitch",
        "Absorber Spring Perturbation for Amp in Primary Pitch Mode", "absorber",
        stv__fig_frf_absorber),
    ROW(30, "absorber-spring-amplitude-secondary",
        "Absorber Spring Perturbation for Amp in Secondary Bounce Mode", "absorber",
        stv__fig_frf_absorber),
    ROW(31, "absorber-spring-phase-bounce",
        "Absorber Spring Perturbation for Phase in Primary Bounce Mode", "absorber",
        stv__fig_frf_absorber),
    ROW(32, "absorber-spring-phase-pitch",
        "Absorber Spring Perturbation for Phase in Primary Pitch Mode", "absorber",
        stv__fig_frf_absorber),
    /* The thesis drops "Spring" from this one caption of the series; the
     * caption says it is restored, as figure 13's says it is corrected. */
    {{33, "absorber-spring-phase-secondary",
      "Absorber Spring Perturbation for Phase in Secondary Bounce Mode (corrected: the thesis "
      "drops \"Spring\" here)",
      "absorber"},
     "Absorber Spring Perturbation for Phase in Secondary Bounce Mode",
     stv__fig_frf_absorber},
    ROW(34, "absorber-mass-amplitude-bounce",
        "Absorber Mass Perturbation for Amp in Primary Bounce Mode", "absorber",
        stv__fig_frf_absorber),
    ROW(35, "absorber-mass-amplitude-pitch",
        "Absorber Mass Perturbation for Amp in Primary Pitch Mode", "absorber",
        stv__fig_frf_absorber),
    ROW(36, "absorber-mass-amplitude-secondary",
        "Absorber Mass Perturbation for Amp in Secondary Bounce Mode", "absorber",
        stv__fig_frf_absorber),
    ROW(37, "absorber-mass-phase-bounce",
        "Absorber Mass Perturbation for Phase in Primary Bounce Mode", "absorber",
        stv__fig_frf_absorber),
    ROW(38, "absorber-mass-phase-pitch",
        "Absorber Mass Perturbation for Phase in Primary Pitch Mode", "absorber",
        stv__fig_frf_absorber),
    ROW(39, "absorber-mass-phase-secondary",
        "Absorber Mass Perturbation for Phase in Secondary Bounce Mode", "absorber",
        stv__fig_frf_absorber),
    ROW(40, "front-spring-sensitivity", "Front Spring Sensitivity", "sensitivity",
        stv__fig_sensitivity),
    /* stv_study's m sweep changes m alone, as the analytic θ_m does. */
    ROW(41, "mass-sensitivity", "Mass Sensitivity (m varied with I held fixed)", "sensitivity",
        stv__fig_sensitivity),
    /* Beyond the thesis (issue 6): ride on a random road, the damped
     * absorber and the optimization. */
    ROW(42, "road-spectra", "Road Profile Spectra (ISO 8608)", "ride", stv__fig_road_spectra),
    ROW(43, "road-frequency-response", "Frequency Responses to the Road", "ride",
        stv__fig_road_frf),
    ROW(44, "ride-spectra", "Rider Acceleration Spectra (ISO 2631-1 Weighting)", "ride",
        stv__fig_response_spectra),
    ROW(45, "comfort-vs-speed", "Ride Comfort vs Speed per Road Class", "ride",
        stv__fig_comfort_speed),
    ROW(46, "stroke-vs-speed", "Suspension Stroke vs Speed per Road Class", "ride",
        stv__fig_stroke_speed),
    ROW(47, "tuned-mass-damper", "The Absorber Done Right: Undamped vs Tuned Mass Damper", "ride",
        stv__fig_absorber_damped),
    ROW(48, "optimization-responses", "Optimized Suspension: Road Responses Before and After",
        "ride", stv__fig_opt_responses),
    ROW(49, "optimization-objective", "Optimization Objective vs Each Freed Parameter", "ride",
        stv__fig_opt_scans),
    /* Beyond the thesis: out-of-plane stability, the Whipple model ([stability]). */
    ROW(50, "stability-eigenvalues", "Weave, Capsize and Castering: Eigenvalues vs Speed",
        "stability", stv__fig_stability_speed),
    ROW(51, "stability-root-locus", "Root Locus of the Lateral Modes, Coloured by Speed",
        "stability", stv__fig_stability_locus),
    ROW(52, "stability-trail", "Weave and Capsize Speeds vs Trail", "stability",
        stv__fig_stability_trail),
    ROW(53, "stability-steer-axis-tilt", "Weave and Capsize Speeds vs Steer-Axis Tilt", "stability",
        stv__fig_stability_tilt),
    /* Comfort against road holding (issue 9, docs/ride.md §5). */
    ROW(54, "pareto-comfort-road-holding", "Pareto Front: Comfort against Road Holding", "ride",
        stv__fig_opt_pareto),
    ROW(55, "carpet-kf-cf", "Suspension Carpet: Comfort and Road Holding over kF × cF", "ride",
        stv__fig_opt_carpet),
};

#define NFIGS ((int)(sizeof catalogue / sizeof catalogue[0]))

int stv_figures_count(void)
{
    return NFIGS;
}

const stv_figure_entry *stv_figures_entry(int i)
{
    return i >= 0 && i < NFIGS ? &catalogue[i].e : NULL;
}

const char *stv_figures_omitted(const stv_study *s, int i)
{
    if (i < 0 || i >= NFIGS) return NULL;
    const stv__fig_builder b = catalogue[i].build;
    /* Without an absorber, its figures would be 14 boxes saying so. */
    if ((b == stv__fig_time_response_absorber || b == stv__fig_frf_absorber ||
         b == stv__fig_absorber_damped) &&
        stv_model_absorber_dof(&s->model_abs) < 0)
        return "no absorber configured (absorber mass ratio μ = 0)";
    return NULL;
}

int stv_figures_applies(const stv_study *s, int i)
{
    const stv_figure_entry *e = stv_figures_entry(i);
    if (!e || stv_figures_omitted(s, i)) return 0;
    /* The optimization is opt-in: without [optimize] in_report its figures
     * would be empty boxes, so they are left out. Asked for but refused, they
     * stay and say why. */
    if (!strncmp(e->slug, "optimization-", 13)) return s->cfg.optimize.in_report;
    /* Out-of-plane stability is opt-in too ([stability] present). */
    if (!strcmp(e->section, "stability")) return s->stab.run;
    return 1;
}

void stv_figures_basename(const stv_figure_entry *e, char *buf, size_t size)
{
    if (!buf || !size) return;
    if (!e) {
        buf[0] = '\0';
        return;
    }
    snprintf(buf, size, "fig%02d-%s", e->number, e->slug);
}

int stv_figures_build(const stv_study *s, int i, const stv_figure_style *st, stv_figure **fig,
                      stv_buf *csv, stv_error *err)
{
    if (fig) *fig = NULL;
    if (!s || !st || !fig || !csv)
        return stv_error_set(err, STV_ERR_INPUT, "stv_figures_build: NULL argument");
    if (i < 0 || i >= NFIGS)
        return stv_error_set(err, STV_ERR_INPUT, "figure index %d out of range 0..%d", i,
                             NFIGS - 1);
    stv__figctx c = {.s = s, .e = &catalogue[i].e, .st = st, .csv = csv, .err = err};
    int rc = catalogue[i].build(&c);
    if (!rc) rc = stv__fig_finish(&c);
    if (rc) {
        stv_figure_free(c.fig);
        stv_error_wrap(err, "figure %d (%s)", c.e->number, c.e->slug);
        return rc;
    }
    *fig = c.fig;
    return 0;
}

/* ------------------------------------------------------------ figure shell */

int stv__fig_new(stv__figctx *c, int rows, int cols)
{
    const fig_row *row = (const fig_row *)c->e; /* e is the first member of its row */
    char title[256];
    snprintf(title, sizeof title, "Figure %d: %s", c->e->number,
             row->title ? row->title : c->e->caption);
    return stv_figure_create(
        &c->fig,
        &(stv_figure_desc){.width = c->st->width,
                           .height = c->st->height,
                           .title = c->st->no_titles ? NULL : title,
                           .footer = c->st->no_titles ? NULL : c->s->cfg.vehicle.name,
                           .source = c->st->source,
                           .rows = rows,
                           .cols = cols},
        c->err);
}

int stv__fig_finish(stv__figctx *c)
{
    if (!c->fig) return stv_error_set(c->err, STV_ERR_INPUT, "builder made no figure");
    int rc = stv_figure_status(c->fig, c->err);
    if (rc) return rc;
    if (stv_buf_failed(c->csv))
        return stv_error_set(c->err, STV_ERR_NOMEM, "out of memory for the CSV");
    return 0;
}

/* A note comes from the study as text that may name a study-file key
 * ("in_report", "stroke_limit"): an underscore before two lower-case letters
 * is such a name, not a subscript (k_F, ω_n and f_{min} stay markup). */
static void escape_keys(char *out, size_t n, const char *in)
{
    size_t k = 0;
    for (; *in && k + 2 < n; in++) {
        if (*in == '_' && in[1] >= 'a' && in[1] <= 'z' && in[2] >= 'a' && in[2] <= 'z')
            out[k++] = '\\';
        out[k++] = *in;
    }
    out[k] = '\0';
}

int stv__fig_note_center(stv_axes *ax, const char *text)
{
    char esc[512];
    escape_keys(esc, sizeof esc, text);
    return stv_fig_text(ax, 0.5, 0.5, esc,
                        &(stv_text_desc){.coord = STV_COORD_AXES,
                                         .halign = STV_ALIGN_CENTER,
                                         .valign = STV_ALIGN_MIDDLE,
                                         .box = 1,
                                         .size = 12});
}

int stv__fig_note(stv_axes *ax, double ax_x, double ax_y, stv_align halign, stv_align valign,
                  const char *text)
{
    return stv_fig_text(
        ax, ax_x, ax_y, text,
        &(stv_text_desc){
            .coord = STV_COORD_AXES, .halign = halign, .valign = valign, .box = 1, .size = 8.5f});
}

int stv__fig_key(stv__figctx *c, const char *text)
{
    /* The plot layer puts the footer 0.7 font sizes above the bottom edge at
     * 0.85 of the font size (src/plot/layout.c); the key shares that line. */
    const double dpi = fmin(c->st->width / 8.0, c->st->height / 5.0);
    const double fs = 10.0 * dpi / 72.0, pad = 0.7 * fs;
    return stv_fig_figtext(c->fig, pad, c->st->height - pad, text,
                           &(stv_text_desc){.coord = STV_COORD_PIXEL,
                                            .size = 8.5f,
                                            .valign = STV_ALIGN_BOTTOM,
                                            .color = STV_RGB(0x444444)});
}

int stv__fig_empty(stv__figctx *c, const char *why)
{
    int rc = stv__fig_new(c, 1, 1);
    if (rc) return rc;
    stv_axes *ax = stv_fig_axes(c->fig, 0, 0, &(stv_axes_desc){.frameless = 1});
    stv__fig_note_center(ax, why);
    /* The CSV still names what would be there, so a reader sees it is empty on purpose. */
    stv__csv_text(c->csv, 0, "note [text]");
    stv__csv_end(c->csv);
    stv__csv_text(c->csv, 0, why);
    stv__csv_end(c->csv);
    return 0;
}

/* ------------------------------------------------------------ units */

double stv__freq_scale(const stv_study *s)
{
    return s->cfg.frequency.unit == STV_UNIT_HZ ? 1.0 / (2.0 * M_PI) : 1.0;
}

const char *stv__freq_axis_label(const stv_study *s)
{
    return s->cfg.frequency.unit == STV_UNIT_HZ ? "f [Hz]" : "ω [rad/s]";
}

const char *stv__freq_unit(const stv_study *s)
{
    return s->cfg.frequency.unit == STV_UNIT_HZ ? "Hz" : "rad/s";
}

const char *stv__freq_csv_header(const stv_study *s)
{
    return s->cfg.frequency.unit == STV_UNIT_HZ ? "frequency [Hz]" : "frequency [rad/s]";
}

void stv__fmt_value(char *buf, size_t size, double v)
{
    /* Whole numbers up to 10⁶ in full (a spring of 21780 N/m), else 4 digits. */
    if (isfinite(v) && fabs(v) >= 100 && fabs(v) < 1e6)
        stv_fmt_num(buf, size, v, (int)floor(log10(fabs(v))) + 1, STV_FMT_FIGURE);
    else
        stv_fmt_num(buf, size, v, 4, STV_FMT_FIGURE);
}

void stv__fmt_sig(char *buf, size_t size, double v, int digits)
{
    stv_fmt_num(buf, size, v, digits, STV_FMT_FIGURE);
}

/* ------------------------------------------------------------ label placer */

void stv__placer_init(stv__placer *p, const stv__figctx *c, double x0, double x1, double y0,
                      double y1, double frac_w, double frac_h)
{
    memset(p, 0, sizeof *p);
    p->x0 = x0, p->x1 = x1, p->y0 = y0, p->y1 = y1;
    p->sx = frac_w * c->st->width / (x1 - x0);
    p->sy = frac_h * c->st->height / (y1 - y0);
    p->dpi = fmin(c->st->width / 8.0, c->st->height / 5.0); /* the figures' dpi (figure.c) */
}

static void take(stv__placer *p, double bx0, double by0, double bx1, double by1)
{
    if (p->n >= (int)(sizeof p->box / sizeof p->box[0])) return;
    double *b = p->box[p->n++];
    b[0] = bx0, b[1] = by0, b[2] = bx1, b[3] = by1;
}

void stv__placer_block(stv__placer *p, double x, double y, double pt)
{
    double r = 0.5 * pt * p->dpi / 72.0, px = (x - p->x0) * p->sx, py = (y - p->y0) * p->sy;
    take(p, px - r, py - r, px + r, py + r);
}

void stv__placer_block_axes(stv__placer *p, double pt)
{
    const double r = pt * p->dpi / 72.0; /* the line's width either side */
    const double px = (0 - p->x0) * p->sx, py = (0 - p->y0) * p->sy;
    const double W = (p->x1 - p->x0) * p->sx, H = (p->y1 - p->y0) * p->sy;
    if (py > 0 && py < H) take(p, 0, py - r, W, py + r);
    if (px > 0 && px < W) take(p, px - r, 0, px + r, H);
}

void stv__placer_block_line(stv__placer *p, const double *x, const double *y, size_t n)
{
    /* chords of at least CHORD_PX (and a piece's last point): a label is
     * tens of pixels, and a curve of thousands of points would fill seg */
    const double CHORD_PX = 8;
    const int cap = (int)(sizeof p->seg / sizeof p->seg[0]);
    int have = 0; /* a kept point of the current piece */
    double ax = 0, ay = 0;
    for (size_t i = 0; i < n && p->nseg < cap; i++) {
        if (!isfinite(x[i] + y[i])) {
            have = 0; /* NaN breaks the line */
            continue;
        }
        const double px = (x[i] - p->x0) * p->sx, py = (y[i] - p->y0) * p->sy;
        const int last = i + 1 == n || !isfinite(x[i + 1] + y[i + 1]);
        if (!have || (!last && hypot(px - ax, py - ay) < CHORD_PX)) {
            if (!have) ax = px, ay = py, have = 1;
            continue;
        }
        double *s = p->seg[p->nseg++];
        s[0] = ax, s[1] = ay, s[2] = px, s[3] = py;
        ax = px, ay = py;
    }
}

/* Does the segment s cross the box (Liang-Barsky: the part of the segment's
 * parameter range inside all four slabs is not empty)? */
static int crosses(const double *s, double bx0, double by0, double bx1, double by1)
{
    const double dx = s[2] - s[0], dy = s[3] - s[1];
    const double q[4] = {s[0] - bx0, bx1 - s[0], s[1] - by0, by1 - s[1]};
    const double d[4] = {-dx, dx, -dy, dy};
    double t0 = 0, t1 = 1;
    for (int k = 0; k < 4; k++) {
        if (d[k] == 0) {
            if (q[k] < 0) return 0; /* parallel to this edge and outside it */
            continue;
        }
        const double t = q[k] / d[k];
        if (d[k] < 0)
            t0 = fmax(t0, t);
        else
            t1 = fmin(t1, t);
        if (t0 > t1) return 0;
    }
    return 1;
}

static int free_at(const stv__placer *p, double bx0, double by0, double bx1, double by1, int lines)
{
    if (bx0 < 0 || by0 < 0 || bx1 > (p->x1 - p->x0) * p->sx || by1 > (p->y1 - p->y0) * p->sy)
        return 0;
    for (int i = 0; i < p->n; i++) {
        const double *b = p->box[i];
        if (bx0 < b[2] && b[0] < bx1 && by0 < b[3] && b[1] < by1) return 0;
    }
    for (int i = 0; lines && i < p->nseg; i++)
        if (crosses(p->seg[i], bx0, by0, bx1, by1)) return 0;
    return 1;
}

static int utf8_chars(const char *s)
{
    int n = 0;
    for (; *s; s++) n += ((unsigned char)*s & 0xC0) != 0x80;
    return n;
}

void stv__placer_block_text(stv__placer *p, double x, double y, const char *text, float pt,
                            stv_align ha, stv_align va)
{
    const double em = pt * p->dpi / 72.0, w = utf8_chars(text) * 0.6 * em, h = 1.3 * em;
    double px = (x - p->x0) * p->sx, py = (y - p->y0) * p->sy;
    double bx = ha == STV_ALIGN_CENTER ? px - w / 2 : ha == STV_ALIGN_RIGHT ? px - w : px;
    double by = va == STV_ALIGN_TOP ? py - h : va == STV_ALIGN_BOTTOM ? py : py - h / 2;
    take(p, bx, by, bx + w, by + h);
}

/* The first free spot around (px, py) for a w x h box, rings of distance g
 * outwards (lines: clear of the blocked lines too); draws the text there. */
static int place(stv__placer *p, stv_axes *ax, double px, double py, double w, double h, double g,
                 int lines, const char *text, float pt, stv_color color)
{
    for (int ring = 1; ring <= 6; ring++) {
        const double d = g * ring;
        /* below, above, right, left, then the four diagonals: box corners
         * in px (y up) */
        const double cand[8][4] = {{px - w / 2, py - d - h, px + w / 2, py - d},
                                   {px - w / 2, py + d, px + w / 2, py + d + h},
                                   {px + d, py - h / 2, px + d + w, py + h / 2},
                                   {px - d - w, py - h / 2, px - d, py + h / 2},
                                   {px + d, py - d - h, px + d + w, py - d},
                                   {px - d - w, py - d - h, px - d, py - d},
                                   {px + d, py + d, px + d + w, py + d + h},
                                   {px - d - w, py + d, px - d, py + d + h}};
        for (int k = 0; k < 8; k++) {
            const double *b = cand[k];
            if (!free_at(p, b[0], b[1], b[2], b[3], lines)) continue;
            take(p, b[0], b[1], b[2], b[3]);
            const double cx = p->x0 + (b[0] + b[2]) / 2 / p->sx,
                         cy = p->y0 + (b[1] + b[3]) / 2 / p->sy;
            stv_fig_text(ax, cx, cy, text,
                         &(stv_text_desc){.size = pt,
                                          .halign = STV_ALIGN_CENTER,
                                          .valign = STV_ALIGN_MIDDLE,
                                          .color = color,
                                          /* over a line: on a white box, legible */
                                          .box = !lines});
            return 1;
        }
    }
    return 0;
}

int stv__placer_text(stv__placer *p, stv_axes *ax, double x, double y, const char *text, float pt,
                     stv_color color)
{
    const int nchar = utf8_chars(text);
    const double em = pt * p->dpi / 72.0;
    /* 0.6 em a character and 1.3 em a line: a little more than DejaVu Sans
     * needs, for the estimate's error */
    const double w = nchar * 0.6 * em, h = 1.3 * em, g = 0.5 * em;
    const double px = (x - p->x0) * p->sx, py = (y - p->y0) * p->sy;
    /* clear of the lines too if any spot is; else over a line, not lost */
    return place(p, ax, px, py, w, h, g, 1, text, pt, color) ||
           place(p, ax, px, py, w, h, g, 0, text, pt, color);
}

/* ------------------------------------------------------------ families */

int stv__level_is_nominal(const stv_study *s, const stv_sweep *sw, int i)
{
    double f = sw->level[i].factor;
    if (sw->kind == STV_SWEEP_ABSORBER_MASS)
        return fabs(f - s->cfg.absorber.mass_ratio) <= 1e-9 * fmax(1.0, fabs(f));
    return fabs(f - 1.0) <= 1e-9;
}

static double level_absorber_stiffness(const stv_sweep_level *lv)
{
    const int x = stv_model_absorber_dof(&lv->model);
    return x >= 0 ? lv->model.K[x][x] : 0.0;
}

void stv__level_label(const stv_study *s, const stv_sweep *sw, int i, char *buf, size_t size)
{
    const stv_sweep_level *lv = &sw->level[i];
    char v[32], k[32];
    const char *nominal =
        stv__level_is_nominal(s, sw, i)
            ? (sw->kind == STV_SWEEP_ABSORBER_STIFFNESS && s->cfg.absorber.stiffness_auto
                   ? " (tuned)"
                   : " (nominal)")
            : "";
    if (sw->kind == STV_SWEEP_ABSORBER_MASS) {
        snprintf(v, sizeof v, "%.3g", lv->factor);
        stv__fmt_value(k, sizeof k, level_absorber_stiffness(lv));
        snprintf(buf, size, "μ = %s, k_A = %s N/m%s", v, k, nominal);
        return;
    }
    stv__fmt_value(v, sizeof v, lv->value);
    if (*nominal)
        snprintf(buf, size, "%s = %s %s%s", sw->symbol, v, sw->unit, nominal);
    else
        snprintf(buf, size, "%s = %s %s (×%g)", sw->symbol, v, sw->unit, lv->factor);
}

void stv__level_csv_label(const stv_sweep *sw, int i, char *buf, size_t size)
{
    const stv_sweep_level *lv = &sw->level[i];
    if (sw->kind == STV_SWEEP_ABSORBER_MASS)
        snprintf(buf, size, "μ = %.6g (m_A = %.6g kg; k_A = %.6g N/m)", lv->factor, lv->value,
                 level_absorber_stiffness(lv));
    else
        snprintf(buf, size, "%s = %.6g %s", sw->symbol, lv->value, sw->unit);
}

/* ------------------------------------------------------------ CSV */

void stv__csv_text(stv_buf *b, int col, const char *text)
{
    if (col > 0) stv_buf_addc(b, ',');
    stv_buf_add_csv(b, text ? text : "");
}

void stv__csv_num(stv_buf *b, int col, double v)
{
    if (col > 0) stv_buf_addc(b, ',');
    stv_buf_add_double(b, v);
}

void stv__csv_end(stv_buf *b)
{
    stv_buf_adds(b, "\r\n");
}

/* ------------------------------------------------------------ y limits */

void stv__ylimit_add(stv__ylimit *l, const double *y, size_t n)
{
    if (l->failed) return;
    if (l->n + n > l->cap) {
        size_t cap = l->cap ? l->cap : 1024;
        while (cap < l->n + n) cap *= 2;
        double *v = realloc(l->vals, cap * sizeof *v);
        if (!v) {
            l->failed = 1;
            return;
        }
        l->vals = v;
        l->cap = cap;
    }
    for (size_t i = 0; i < n; i++) {
        if (isfinite(y[i]))
            l->vals[l->n++] = y[i];
        else
            l->nonfinite = 1; /* inf, or NaN where the dynamic stiffness is singular */
    }
}

/* The k-th smallest of v[0..n) (quickselect; v is reordered): the value a
 * sort would put at v[k], in O(n) where the sort was O(n log n). */
static double kth_smallest(double *v, size_t n, size_t k)
{
    size_t lo = 0, hi = n - 1;
    while (lo < hi) {
        const double pivot = v[lo + (hi - lo) / 2];
        size_t i = lo, j = hi;
        while (i <= j) {
            while (v[i] < pivot) i++;
            while (v[j] > pivot) j--;
            if (i <= j) {
                const double t = v[i];
                v[i] = v[j];
                v[j] = t;
                i++;
                if (j == 0) break;
                j--;
            }
        }
        if (k <= j)
            hi = j;
        else if (k >= i)
            lo = i;
        else
            break; /* v[k] equals the pivot */
    }
    return v[k];
}

double stv__ylimit_top(stv__ylimit *l, int *clipped)
{
    if (clipped) *clipped = 0;
    if (l->failed || l->n == 0) return NAN;
    double top = l->vals[0];
    for (size_t i = 1; i < l->n; i++)
        if (l->vals[i] > top) top = l->vals[i];
    double p99 = kth_smallest(l->vals, l->n, (size_t)floor(0.99 * (double)(l->n - 1)));
    /* A damped peak, however sharp, is shown whole; only an unbounded one
     * (an undamped resonance: inf on the grid, or grid points so close to
     * the pole that the top is orders above the bulk) is cut. */
    if ((l->nonfinite || top > 1e3 * p99) && p99 > 0 && 1.5 * p99 < top) {
        if (clipped) *clipped = 1;
        return 1.5 * p99;
    }
    return top;
}

void stv__ylimit_free(stv__ylimit *l)
{
    free(l->vals);
    memset(l, 0, sizeof *l);
}
