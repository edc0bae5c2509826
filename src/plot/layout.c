/* layout.c: where everything of a figure goes (limits, ticks, label boxes,
 * plot areas, legend), computed from the spec and text metrics alone, so it
 * can be tested without rendering and the renderer just draws it. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plot/plot.h"
#include "stv/render.h"

typedef struct ctx {
    const stv_figure *f;
    stv__font *font;
    float ppt; /* px per point */
    float fs;  /* base font px */
} ctx;

static stv_rect rect(float x, float y, float w, float h)
{
    return (stv_rect){x, y, w, h};
}

/* --------------------------------------------------------- data limits */

static void acc(double *lo, double *hi, double v, int log_scale)
{
    if (!isfinite(v) || (log_scale && v <= 0)) return;
    if (v < *lo) *lo = v;
    if (v > *hi) *hi = v;
}

static int is_y2(const stv__series *s)
{
    return s->y2;
}

/* Data range of one axis ('x', 'y' or '2') over series and data shapes. */
static void data_range(const stv_axes *ax, char which, double *plo, double *phi, int *only_lines,
                       int *has_bars)
{
    const stv__axis *a = which == 'x' ? &ax->x : which == 'y' ? &ax->y : &ax->y2;
    int lg = a->scale == STV_SCALE_LOG;
    double lo = INFINITY, hi = -INFINITY;
    *only_lines = ax->n_series > 0;
    *has_bars = 0;
    for (size_t i = 0; i < ax->n_series; i++) {
        const stv__series *s = &ax->series[i];
        if (which != 'x' && (which == '2') != is_y2(s)) continue;
        if (s->kind != STV__LINE && s->kind != STV__FILL && s->kind != STV__HLINE &&
            s->kind != STV__VLINE)
            *only_lines = 0;
        if (s->kind == STV__BARS) *has_bars = 1;
        if (s->kind == STV__HLINE) {
            if (which != 'x') acc(&lo, &hi, s->y[0], lg);
            continue;
        }
        if (s->kind == STV__VLINE) {
            if (which == 'x') acc(&lo, &hi, s->x[0], lg);
            continue;
        }
        if (s->kind == STV__BARS && which == 'x') {
            if (s->n) {
                acc(&lo, &hi, -0.5, lg);
                acc(&lo, &hi, (double)s->n - 0.5, lg);
            }
            continue;
        }
        const double *v = which == 'x' ? s->x : s->y;
        for (size_t k = 0; k < s->n; k++) {
            /* a point with a gap in the other coordinate is not drawn */
            if (!isfinite(s->x[k]) || !isfinite(s->y[k])) continue;
            acc(&lo, &hi, v[k], lg);
        }
        if (which != 'x') {
            if (s->kind == STV__FILL)
                for (size_t k = 0; k < s->n; k++) acc(&lo, &hi, s->y_lo ? s->y_lo[k] : 0, lg);
            if (s->kind == STV__STEM && s->n) acc(&lo, &hi, s->baseline, lg);
            if (s->kind == STV__BARS && s->n) acc(&lo, &hi, 0, lg);
        }
    }
    for (size_t i = 0; i < ax->n_shapes; i++) {
        const stv__shape *s = &ax->shapes[i];
        if (s->d.coord != STV_COORD_DATA) continue;
        if (which != 'x' && (which == '2') != (s->d.y2 != 0)) continue;
        int xi = which == 'x' ? 0 : 1;
        switch (s->kind) {
        case STV__TEXT:
            if (!s->t.clip) acc(&lo, &hi, s->p[xi], lg);
            break;
        case STV__SEGMENT:
        case STV__ARROW:
        case STV__SPRING:
        case STV__DAMPER:
            acc(&lo, &hi, s->p[xi], lg);
            acc(&lo, &hi, s->p[xi + 2], lg);
            break;
        case STV__RECT:
            acc(&lo, &hi, s->p[xi], lg);
            acc(&lo, &hi, s->p[xi] + s->p[xi + 2], lg);
            break;
        case STV__CIRCLE:
        case STV__ARC:
            acc(&lo, &hi, s->p[xi] - s->p[2], lg);
            acc(&lo, &hi, s->p[xi] + s->p[2], lg);
            break;
        case STV__GROUND:
            if (xi == 0) {
                acc(&lo, &hi, s->p[0], lg);
                acc(&lo, &hi, s->p[1], lg);
            } else
                acc(&lo, &hi, s->p[2], lg);
            break;
        case STV__POLYGON:
            for (size_t k = 0; k < s->n; k++) acc(&lo, &hi, xi ? s->y[k] : s->x[k], lg);
            break;
        }
    }
    *plo = lo;
    *phi = hi;
}

/* Final limits of one axis before the equal-aspect adjustment. */
static void axis_limits(const stv_axes *ax, char which, double *plo, double *phi)
{
    const stv__axis *a = which == 'x' ? &ax->x : which == 'y' ? &ax->y : &ax->y2;
    int lg = a->scale == STV_SCALE_LOG;
    if (a->fixed_lo && a->fixed_hi) {
        *plo = a->lo;
        *phi = a->hi;
        if (*plo == *phi) stv_auto_limits(plo, phi, 0, lg);
        return;
    }
    double lo, hi;
    int only_lines, has_bars;
    data_range(ax, which, &lo, &hi, &only_lines, &has_bars);
    if (which == '2' && !(lo <= hi)) data_range(ax, 'y', &lo, &hi, &only_lines, &has_bars);
    if (a->include_zero && !lg) {
        acc(&lo, &hi, 0, 0);
    }
    if (a->fixed_lo) lo = a->lo;
    if (a->fixed_hi) hi = a->hi;
    if (!(lo <= hi)) {
        lo = lg ? 1 : 0;
        hi = lg ? 10 : 1;
    }
    double margin = a->margin;
    if (margin < -1) /* default */
        margin = ax->frameless ? 0.05 : which == 'x' ? ((only_lines || has_bars) ? 0 : 0.05) : 0.05;
    double l2 = lo, h2 = hi;
    stv_auto_limits(&l2, &h2, margin, lg);
    /* Bars stand on 0: no margin below a zero baseline. */
    if (has_bars && which != 'x' && lo == 0) l2 = 0;
    if (has_bars && which != 'x' && hi == 0) h2 = 0;
    *plo = a->fixed_lo ? lo : l2;
    *phi = a->fixed_hi ? hi : h2;
    if (*plo >= *phi) stv_auto_limits(plo, phi, 0, lg); /* one fixed side beyond the data */
}

/* ---------------------------------------------------------------- text */

static stv__text_ext measure(const ctx *c, const char *s, float px, int raw)
{
    stv__text_ext e;
    stv__text_measure(c->font, s, px, raw, &e);
    return e;
}

/* ---------------------------------------------------------------- ticks */

typedef struct axis_work {
    const stv__axis *spec;
    char which; /* 'x', 'y', '2' */
    stv_axis_layout *out;
    float label_h;        /* axis label height (px), 0 = none */
    float tick_w, tick_h; /* largest tick label box */
    float exp_w, exp_h;   /* exponent note */
} axis_work;

/* Screen extent [a0, a1) of tick i's label along the axis, in px from the start. */
static void label_span(const ctx *c, const stv_axis_layout *o, size_t i, int horizontal,
                       float length, float tick_px, float *a0, float *a1)
{
    stv__text_ext e = measure(c, o->ticks[i].label, tick_px, 0);
    float pos =
        (float)stv_axis_to_px(&(stv_axes_layout){.plot = {0, 0, length, length}, .x = *o, .y = *o},
                              horizontal ? 'x' : 'y', o->ticks[i].value);
    float half = horizontal ? e.w * 0.5f : (e.ascent + e.descent) * 0.5f;
    *a0 = horizontal ? pos - half : length - pos - half;
    *a1 = *a0 + 2 * half;
}

static void thin_labels(const ctx *c, stv_axis_layout *o, int horizontal, float length,
                        float tick_px)
{
    float gap = tick_px * (horizontal ? 0.6f : 0.25f), prev_end = -INFINITY;
    int rev = o->lo > o->hi;
    for (size_t j = 0; j < o->n_ticks; j++) {
        size_t i = rev ? o->n_ticks - 1 - j : j;
        float a0, a1;
        label_span(c, o, i, horizontal, length, tick_px, &a0, &a1);
        if (a0 < prev_end + gap)
            o->ticks[i].label[0] = '\0'; /* tick stays, unlabelled */
        else
            prev_end = a1;
    }
}

/* 1 if the labels of ticks t along an axis of `length` px keep their gap
 * (0.6 em along x, 0.25 em along y), walked in screen order. */
static int ticks_fit(const ctx *c, const stv_axis_layout *o, const stv_ticks *t, int horizontal,
                     float length, float tick_px)
{
    float prev_end = -INFINITY;
    int rev = o->lo > o->hi;
    for (size_t j = 0; j < t->n; j++) {
        size_t i = rev ? t->n - 1 - j : j;
        char lab[48];
        stv_tick_label(t, o->log, t->v[i], lab, sizeof lab);
        stv__text_ext e = measure(c, lab, tick_px, 0);
        float pos = (float)(stv_axis_to_px(
            &(stv_axes_layout){.plot = {0, 0, length, length}, .x = *o, .y = *o},
            horizontal ? 'x' : 'y', t->v[i]));
        float half = horizontal ? e.w * 0.5f : (e.ascent + e.descent) * 0.5f;
        float a0 = horizontal ? pos - half : length - pos - half; /* ascending */
        if (a0 < prev_end + tick_px * (horizontal ? 0.6f : 0.25f)) return 0;
        prev_end = a0 + 2 * half;
    }
    return 1;
}

static void fill_ticks(const ctx *c, axis_work *w, float length, float tick_px)
{
    stv_axis_layout *o = w->out;
    const stv__axis *a = w->spec;
    double lo = fmin(o->lo, o->hi), hi = fmax(o->lo, o->hi);
    int horizontal = w->which == 'x';
    o->n_ticks = o->n_minor = 0;
    w->tick_w = w->tick_h = w->exp_w = w->exp_h = 0;
    stv_ticks t;
    if (a->n_tick_labels) {
        memset(&t, 0, sizeof t);
        for (size_t i = 0; i < a->n_tick_labels && t.n < STV_MAX_TICKS; i++)
            if ((double)i >= lo - 1e-9 && (double)i <= hi + 1e-9) t.v[t.n++] = (double)i;
        for (size_t i = 0; i < t.n; i++) {
            stv_tick_layout *tl = &o->ticks[o->n_ticks++];
            tl->value = t.v[i];
            snprintf(tl->label, sizeof tl->label, "%s", a->tick_labels[(size_t)t.v[i]]);
        }
    } else {
        /* matplotlib's "auto" tick count: one per 3 em along x, 2 em along y;
         * then fewer while neighbouring labels would touch */
        float per = horizontal ? 3.0f : 2.0f;
        int max = (int)(length / (per * tick_px));
        if (max > 10) max = 10;
        if (max < 2) max = 2;
        int fits = 0;
        for (; max >= 2 && !fits; max--) {
            if (o->log)
                stv_ticks_log(lo, hi, max, &t);
            else
                stv_ticks_linear(lo, hi, max, &t);
            fits = ticks_fit(c, o, &t, horizontal, length, tick_px);
        }
        /* A linear y axis reads its values from at least 4 labels: a short
         * panel whose nice step left 2 or 3 takes the next finer step if
         * its labels still keep their gap. */
        if (fits && !horizontal && !o->log && t.n < 4) {
            int finer_fits = 0;
            for (int more = max + 2; more <= max + 6 && !finer_fits; more++) {
                stv_ticks finer;
                stv_ticks_linear(lo, hi, more, &finer);
                if (finer.n < 4) continue;
                if ((finer_fits = ticks_fit(c, o, &finer, 0, length, tick_px))) t = finer;
                break;
            }
            /* Too short for the finer step: free limits widen to the ticks
             * outside the data (2..3 ticks become 4..5). */
            if (!finer_fits && !a->fixed_lo && !a->fixed_hi && t.n >= 2) {
                const double step = t.v[1] - t.v[0];
                double nlo = floor(lo / step + 1e-9) * step, nhi = ceil(hi / step - 1e-9) * step;
                if (nlo < lo - 1e-12 * step || nhi > hi + 1e-12 * step) {
                    stv_ticks wide;
                    stv_ticks_linear(nlo, nhi, (int)t.n + 2, &wide);
                    const int rev = o->lo > o->hi;
                    stv_axis_layout wo = *o;
                    wo.lo = rev ? nhi : nlo;
                    wo.hi = rev ? nlo : nhi;
                    if (wide.n >= 4 && ticks_fit(c, &wo, &wide, 0, length, tick_px)) {
                        o->lo = wo.lo;
                        o->hi = wo.hi;
                        t = wide;
                    }
                }
            }
        }
        for (size_t i = 0; i < t.n; i++) {
            stv_tick_layout *tl = &o->ticks[o->n_ticks++];
            tl->value = t.v[i];
            stv_tick_label(&t, o->log, t.v[i], tl->label, sizeof tl->label);
        }
        /* Even the fewest ticks collide (a short log axis keeps 1-2-5 ticks
         * within a decade; a narrow panel): keep the ticks, but label only
         * those that clear the last labelled one, in screen order. */
        if (!fits) thin_labels(c, o, horizontal, length, tick_px);
        if (o->log) {
            for (size_t i = 0; i < t.n_minor && o->n_minor < STV_MAX_TICKS * 2; i++)
                o->minor_pos[o->n_minor++] = (float)t.minor[i]; /* values; converted below */
        }
        if (!o->log && t.exponent) {
            char lab[48];
            snprintf(lab, sizeof lab, "×10^{%d}", t.exponent);
            for (char *p = lab; *p; p++)
                if (*p == '-') { /* typographic minus */
                    memmove(p + 3, p + 1, strlen(p + 1) + 1);
                    memcpy(p, "\xe2\x88\x92", 3);
                    break;
                }
            stv__text_ext e = measure(c, lab, tick_px, 0);
            w->exp_w = e.w;
            w->exp_h = e.ascent + e.descent;
            o->exponent_box = rect(0, 0, e.w, w->exp_h);
        }
    }
    for (size_t i = 0; i < o->n_ticks; i++) {
        stv__text_ext e = measure(c, o->ticks[i].label, tick_px, 0);
        o->ticks[i].label_box = rect(0, 0, e.w, e.ascent + e.descent);
        if (e.w > w->tick_w) w->tick_w = e.w;
        if (e.ascent + e.descent > w->tick_h) w->tick_h = e.ascent + e.descent;
    }
}

/* ---------------------------------------------------------------- legend */

int stv__legend_measure(stv__font *font, const stv_axes *ax, float ppt, float font_pt, int columns,
                        stv__legend_metrics *m)
{
    memset(m, 0, sizeof *m);
    int n = 0;
    for (size_t i = 0; i < ax->n_series; i++)
        if (ax->series[i].label) n++;
    if (!n || ax->legend == STV_LEGEND_NONE) return 0;
    float fs = font_pt * ppt * 0.9f;
    m->font_px = fs;
    m->row_h = fs * 1.5f; /* text + matplotlib's labelspacing 0.5 em */
    m->handle_w = fs * 2.0f;
    m->handle_pad = fs * 0.8f;
    m->pad = fs * 0.5f;
    m->col_gap = fs * 1.5f;
    if (columns < 1) columns = 1;
    if (columns > 16) columns = 16;
    if (columns > n) columns = n;
    m->cols = columns;
    m->rows = (n + columns - 1) / columns;
    int k = 0;
    for (size_t i = 0; i < ax->n_series; i++) {
        if (!ax->series[i].label) continue;
        stv__text_ext e;
        stv__text_measure(font, ax->series[i].label, fs, 0, &e);
        int col = k / m->rows;
        float w = m->handle_w + m->handle_pad + e.w;
        if (w > m->col_w[col]) m->col_w[col] = w;
        k++;
    }
    float w = 0;
    for (int c = 0; c < m->cols; c++) w += m->col_w[c] + (c ? m->col_gap : 0);
    if (ax->legend_title) {
        stv__text_ext e;
        stv__text_measure(font, ax->legend_title, fs, 0, &e);
        m->title_h = fs * 1.5f;
        if (e.w > w) w = e.w;
    }
    m->w = w + 2 * m->pad;
    m->h = m->title_h + (float)m->rows * m->row_h - fs * 0.5f + 2 * m->pad;
    return n;
}

/* Length of a segment inside a box (Liang-Barsky). */
static double seg_in_box(double x0, double y0, double x1, double y1, stv_rect b)
{
    /* most segments miss the box on one side: no clipping needed */
    if ((x0 < b.x && x1 < b.x) || (y0 < b.y && y1 < b.y) || (x0 > b.x + b.w && x1 > b.x + b.w) ||
        (y0 > b.y + b.h && y1 > b.y + b.h))
        return 0;
    double t0 = 0, t1 = 1, dx = x1 - x0, dy = y1 - y0;
    double p[4] = {-dx, dx, -dy, dy}, q[4] = {x0 - b.x, b.x + b.w - x0, y0 - b.y, b.y + b.h - y0};
    for (int i = 0; i < 4; i++) {
        if (p[i] == 0) {
            if (q[i] < 0) return 0;
            continue;
        }
        double r = q[i] / p[i];
        if (p[i] < 0) {
            if (r > t1) return 0;
            if (r > t0) t0 = r;
        } else {
            if (r < t0) return 0;
            if (r < t1) t1 = r;
        }
    }
    return (t1 - t0) * hypot(dx, dy);
}

/* Pixel coordinates of every series point of an axes, computed once per
 * legend placement (10 candidate boxes are scored against them), and the
 * bounds of each run of CHUNK points of a series (with the point before
 * the run, so the segment into it is inside): a run whose bounds miss a
 * candidate adds nothing to its badness and is skipped whole, which is most
 * of them (a 9-curve family of 2000 points each was ~1 ms a figure). */
#define CHUNK 32

typedef struct bounds {
    double x0, x1, y0, y1; /* x0 > x1: no finite point */
} bounds;

typedef struct px_cache {
    double *x, *y, *ylo; /* per point, all series concatenated */
    size_t n;
    bounds *run; /* per run of CHUNK points, series after series */
} px_cache;

/* Bounds of the finite points [i0 - 1, i1) of the series starting at k0 in
 * pc, its baseline (ylo) included where it draws down to it. */
static bounds run_bounds(const stv__series *s, const px_cache *pc, size_t k0, size_t i0, size_t i1)
{
    bounds r = {INFINITY, -INFINITY, INFINITY, -INFINITY};
    const int down = s->kind == STV__FILL || s->kind == STV__BARS || s->kind == STV__STEM;
    for (size_t i = i0 ? i0 - 1 : 0; i < i1; i++) {
        const double px = pc->x[k0 + i], py = pc->y[k0 + i], lo = pc->ylo[k0 + i];
        if (!isfinite(px) || !isfinite(py)) continue;
        r.x0 = fmin(r.x0, px);
        r.x1 = fmax(r.x1, px);
        r.y0 = fmin(r.y0, py);
        r.y1 = fmax(r.y1, py);
        if (down && !isfinite(lo)) /* scored as it is, never skipped */
            return (bounds){-INFINITY, INFINITY, -INFINITY, INFINITY};
        if (down) {
            r.y0 = fmin(r.y0, lo);
            r.y1 = fmax(r.y1, lo);
        }
    }
    return r;
}

/* Whether every point in r is strictly off one side of box b: the same
 * tests (and float sums) as seg_in_box's first line and the marker test. */
static int misses(const bounds *r, stv_rect b)
{
    return !(r->x0 <= r->x1) || r->x1 < b.x || r->y1 < b.y || r->x0 > b.x + b.w ||
           r->y0 > b.y + b.h;
}

static int cache_px(const stv_axes *ax, const stv_axes_layout *al, px_cache *pc)
{
    size_t n = 0, runs = 0;
    for (size_t i = 0; i < ax->n_series; i++) {
        n += ax->series[i].n;
        runs += (ax->series[i].n + CHUNK - 1) / CHUNK;
    }
    pc->n = n;
    pc->x = n ? malloc(3 * n * sizeof *pc->x) : NULL;
    pc->run = runs ? malloc(runs * sizeof *pc->run) : NULL;
    if ((n && !pc->x) || (runs && !pc->run)) {
        free(pc->x);
        free(pc->run);
        return 0;
    }
    pc->y = pc->x + n;
    pc->ylo = pc->y + n;
    size_t k = 0;
    for (size_t i = 0; i < ax->n_series; i++) {
        const stv__series *s = &ax->series[i];
        char yw = s->y2 ? '2' : 'y';
        double base = stv_axis_to_px(al, yw, s->kind == STV__STEM ? s->baseline : 0);
        for (size_t j = 0; j < s->n; j++, k++) {
            pc->x[k] = stv_axis_to_px(al, 'x', s->kind == STV__BARS ? (double)j : s->x[j]);
            pc->y[k] = stv_axis_to_px(al, yw, s->y[j]);
            pc->ylo[k] =
                s->kind == STV__FILL && s->y_lo ? stv_axis_to_px(al, yw, s->y_lo[j]) : base;
        }
    }
    size_t r = 0;
    k = 0;
    for (size_t i = 0; i < ax->n_series; k += ax->series[i].n, i++)
        for (size_t c = 0; c < ax->series[i].n; c += CHUNK)
            pc->run[r++] = run_bounds(&ax->series[i], pc, k, c,
                                      c + CHUNK < ax->series[i].n ? c + CHUNK : ax->series[i].n);
    return 1;
}

/* How much data the box would hide: curve length inside, markers, bars.
 * Every term adds, so once the sum reaches `enough` (the best candidate's)
 * the rest cannot make this one win: it stops there, with a badness of at
 * least enough. */
static double badness(const stv_axes *ax, const stv_axes_layout *al, const px_cache *pc, stv_rect b,
                      float fs, double enough)
{
    double bad = 0;
    size_t k0 = 0;
    const bounds *run = pc->run;
    for (size_t i = 0; i < ax->n_series && bad < enough; k0 += ax->series[i].n, i++) {
        const stv__series *s = &ax->series[i];
        const size_t nruns = (s->n + CHUNK - 1) / CHUNK;
        if (s->kind == STV__HLINE || s->kind == STV__VLINE) {
            run += nruns;
            continue;
        }
        double px0 = NAN, py0 = NAN;
        for (size_t k = 0; k < s->n; k++) {
            if (k % CHUNK == 0 && bad >= enough) return bad;
            if (k % CHUNK == 0 && misses(run++, b)) {
                /* the run adds nothing; go on from its last point */
                k += (s->n - k < CHUNK ? s->n - k : CHUNK) - 1;
                const double lx = pc->x[k0 + k], ly = pc->y[k0 + k];
                px0 = isfinite(lx) && isfinite(ly) ? lx : NAN;
                py0 = ly;
                continue;
            }
            double px = pc->x[k0 + k], py = pc->y[k0 + k];
            if (!isfinite(px) || !isfinite(py)) {
                px0 = NAN;
                continue;
            }
            if (s->kind == STV__LINE && s->dash != STV_DASH_NONE && isfinite(px0))
                bad += seg_in_box(px0, py0, px, py, b);
            if (s->kind == STV__FILL && isfinite(px0))
                bad += 0.3 * seg_in_box(px, py, px, pc->ylo[k0 + k], b) * (fabs(px - px0) / fs);
            if (s->kind == STV__BARS || s->kind == STV__STEM)
                bad += 2 * seg_in_box(px, py, px, pc->ylo[k0 + k], b);
            if ((s->kind == STV__SCATTER || s->kind == STV__STEM || s->marker) && px >= b.x &&
                px <= b.x + b.w && py >= b.y && py <= b.y + b.h)
                bad += 3 * fs;
            px0 = px;
            py0 = py;
        }
    }
    for (size_t i = 0; i < ax->n_shapes; i++) {
        const stv__shape *s = &ax->shapes[i];
        if (s->kind != STV__TEXT) continue;
        double px = s->p[0], py = s->p[1];
        if (s->d.coord == STV_COORD_DATA) {
            px = stv_axis_to_px(al, 'x', px);
            py = stv_axis_to_px(al, s->d.y2 ? '2' : 'y', py);
        } else if (s->d.coord == STV_COORD_AXES) {
            px = al->plot.x + px * al->plot.w;
            py = al->plot.y + (1 - py) * al->plot.h;
        }
        if (px >= b.x - fs && px <= b.x + b.w + fs && py >= b.y - fs && py <= b.y + b.h + fs)
            bad += 10 * fs;
    }
    return bad;
}

/* The least-bad of the 10 candidate spots (k), and its badness. */
static double best_spot(const stv_axes *ax, const stv_axes_layout *al, float w, float h, float fs,
                        int *bk);

static stv_rect legend_at(stv_legend_pos pos, int cand, stv_rect p, float w, float h, float gap)
{
    /* cand: matplotlib's 'best' order: UR, UL, LL, LR, R, CL, CR, LC, UC, C */
    float l = p.x + gap, r = p.x + p.w - gap - w, t = p.y + gap, bt = p.y + p.h - gap - h;
    float cx = p.x + (p.w - w) / 2, cy = p.y + (p.h - h) / 2;
    switch (pos) {
    case STV_LEGEND_UPPER_RIGHT:
        cand = 0;
        break;
    case STV_LEGEND_UPPER_LEFT:
        cand = 1;
        break;
    case STV_LEGEND_LOWER_LEFT:
        cand = 2;
        break;
    case STV_LEGEND_LOWER_RIGHT:
        cand = 3;
        break;
    default:
        break;
    }
    static const int xs[10] = {2, 0, 0, 2, 2, 0, 2, 1, 1, 1},
                     ys[10] = {0, 0, 2, 2, 1, 1, 1, 2, 0, 1};
    float X = xs[cand] == 0 ? l : xs[cand] == 1 ? cx : r;
    float Y = ys[cand] == 0 ? t : ys[cand] == 1 ? cy : bt;
    return rect(X, Y, w, h);
}

static double best_spot(const stv_axes *ax, const stv_axes_layout *al, float w, float h, float fs,
                        int *bk)
{
    px_cache pc = {0};
    double best = INFINITY;
    *bk = 0;
    if (!cache_px(ax, al, &pc)) return 0; /* out of memory: upper right */
    for (int k = 0; k < 10; k++) {
        double bad = badness(ax, al, &pc, legend_at(STV_LEGEND_BEST, k, al->plot, w, h, fs * 0.5f),
                             fs, best - 1e-9);
        if (bad < best - 1e-9) {
            best = bad;
            *bk = k;
        }
    }
    free(pc.x);
    free(pc.run);
    return best;
}

/* ---------------------------------------------------------------- main */

typedef struct panel_work {
    const stv_axes *ax;
    stv_axes_layout *al;
    axis_work x, y, y2;
    float dl, dr, dt, db; /* decorations around the plot area, px */
    stv__legend_metrics lm;
    int n_legend;
    stv_legend_pos legend; /* resolved position (best may become outside) */
    float title_h;
} panel_work;

/* Room right of the plot for annotations placed there (axes x >= 1, left
 * aligned, unrotated, unclipped): the margin labels of a scale. */
static float right_annotations(const ctx *c, const panel_work *p)
{
    float need = 0;
    const stv_axes *ax = p->ax;
    for (size_t i = 0; i < ax->n_shapes; i++) {
        const stv__shape *s = &ax->shapes[i];
        if (s->kind != STV__TEXT || s->t.coord != STV_COORD_AXES || s->p[0] < 1 || s->t.clip ||
            s->t.rotation != 0 ||
            (s->t.halign != STV_ALIGN_DEFAULT && s->t.halign != STV_ALIGN_LEFT))
            continue;
        float px = (s->t.size > 0 ? s->t.size : c->f->font_size) * c->ppt;
        stv__text_ext e = measure(c, s->text, px, s->t.raw);
        float w =
            (float)(s->p[0] - 1) * p->al->plot.w + e.w + (s->t.box ? px * 0.6f : 0) + c->fs * 0.3f;
        if (w > need) need = w;
    }
    return need;
}

static void decorations(const ctx *c, panel_work *p)
{
    float tick = STV__TICK_LEN_PT * c->ppt, pad = STV__TICK_PAD_PT * c->ppt,
          lpad = STV__LABEL_PAD_PT * c->ppt;
    float fs = c->fs;
    const stv_axes *ax = p->ax;
    if (ax->frameless) {
        p->dl = p->dr = p->db = fs * 0.2f;
        p->dt = p->title_h ? p->title_h + STV__TITLE_PAD_PT * c->ppt : fs * 0.2f;
        return;
    }
    /* left: y tick labels, y label; right: y2 the same, or half the last x
     * label that overhangs; top: title or half a y label; bottom: x ticks. */
    p->dl = tick + pad + p->y.tick_w + (p->y.label_h ? lpad + p->y.label_h : 0);
    p->db = tick + pad + p->x.tick_h +
            (p->x.label_h || p->x.exp_h ? lpad + fmaxf(p->x.label_h, p->x.exp_h) : 0);
    if (p->al->y2.present)
        p->dr = tick + pad + p->y2.tick_w + (p->y2.label_h ? lpad + p->y2.label_h : 0);
    else
        p->dr = fs * 0.2f;
    float over = 0;
    if (p->al->x.n_ticks)
        over = p->al->x.ticks[p->al->x.n_ticks - 1].label_box.w * 0.5f + fs * 0.1f;
    if (over > p->dr) p->dr = over;
    float over_l = 0;
    if (p->al->x.n_ticks) over_l = p->al->x.ticks[0].label_box.w * 0.5f;
    if (over_l > p->dl) p->dl = over_l;
    float top = fmaxf(p->y.tick_h, p->y2.tick_h) * 0.5f + fs * 0.1f;
    float expo = fmaxf(p->y.exp_h, p->y2.exp_h);
    if (expo) top = fmaxf(top, expo + fs * 0.3f);
    if (p->title_h) top = (expo ? expo + fs * 0.3f : 0) + p->title_h + STV__TITLE_PAD_PT * c->ppt;
    p->dt = top;
    float margin = right_annotations(c, p);
    if (margin > p->dr) p->dr = margin;
    if (p->legend == STV_LEGEND_OUTSIDE_RIGHT && p->n_legend) p->dr += fs * 0.8f + p->lm.w;
    if (p->legend == STV_LEGEND_OUTSIDE_BOTTOM && p->n_legend) p->db += fs * 0.8f + p->lm.h;
}

static void set_axis_px(const stv_axes_layout *al, stv_axis_layout *o, char which)
{
    for (size_t i = 0; i < o->n_ticks; i++)
        o->ticks[i].pos = (float)stv_axis_to_px(al, which, o->ticks[i].value);
}

/* Places tick labels, axis label and exponent of one axis around plot. */
static void place_axis(const ctx *c, panel_work *p, axis_work *w, float tick_px)
{
    stv_axis_layout *o = w->out;
    const stv_axes_layout *al = p->al;
    stv_rect pl = al->plot;
    float tick = STV__TICK_LEN_PT * c->ppt, pad = STV__TICK_PAD_PT * c->ppt,
          lpad = STV__LABEL_PAD_PT * c->ppt;
    set_axis_px(al, o, w->which);
    if (w->which == 'x') {
        float y0 = pl.y + pl.h + tick + pad;
        for (size_t i = 0; i < o->n_ticks; i++) {
            stv_rect *b = &o->ticks[i].label_box;
            b->x = o->ticks[i].pos - b->w * 0.5f;
            b->y = y0;
        }
        float ly = y0 + w->tick_h + lpad;
        if (w->label_h) {
            stv__text_ext e = measure(c, w->spec->label, c->fs, 0);
            o->label_box = rect(pl.x + (pl.w - e.w) * 0.5f, ly, e.w, e.ascent + e.descent);
        }
        if (w->exp_w) o->exponent_box = rect(pl.x + pl.w - w->exp_w, ly, w->exp_w, w->exp_h);
        return;
    }
    int right = w->which == '2';
    float edge = right ? pl.x + pl.w + tick + pad : pl.x - tick - pad;
    for (size_t i = 0; i < o->n_ticks; i++) {
        stv_rect *b = &o->ticks[i].label_box;
        b->x = right ? edge : edge - b->w;
        b->y = o->ticks[i].pos - b->h * 0.5f;
    }
    if (w->label_h) {
        stv__text_ext e = measure(c, w->spec->label, c->fs, 0);
        float h = e.ascent + e.descent;
        float x = right ? edge + w->tick_w + lpad : edge - w->tick_w - lpad - h;
        o->label_box = rect(x, pl.y + (pl.h - e.w) * 0.5f, h, e.w);
    }
    if (w->exp_w)
        o->exponent_box = rect(right ? pl.x + pl.w - w->exp_w : pl.x,
                               pl.y - c->fs * 0.3f - w->exp_h, w->exp_w, w->exp_h);
    (void)tick_px;
}

/* A title at px (the figure's 1.4 em, a panel's 1.2 em), shrunk to fit
 * `room` px but not below 0.8 em: a long title shrinks instead of clipping
 * (the layout check still fails one that needs more). */
static float fit_title(const ctx *c, const char *s, float px, float room)
{
    stv__text_ext e = measure(c, s, px, 0);
    if (e.w <= room || e.w <= 0) return px;
    float fit = px * room / e.w;
    return fit > c->fs * 0.8f ? fit : c->fs * 0.8f;
}

/* The figure title on top and the footer at the bottom; *top and *bottom
 * return the band left for the panels. */
static void place_figure_text(const ctx *c, stv_figure_layout *L, float pad, float *top,
                              float *bottom)
{
    const stv_figure *f = c->f;
    float W = (float)f->width, fs = c->fs;
    *top = pad;
    *bottom = (float)f->height - pad;
    if (f->title) {
        L->title_px = fit_title(c, f->title, fs * 1.4f, W - 2 * pad);
        stv__text_ext e = measure(c, f->title, L->title_px, 0);
        L->title_box = rect((W - e.w) * 0.5f, *top, e.w, e.ascent + e.descent);
        *top += L->title_box.h + fs * 0.6f;
    }
    if (f->footer) {
        stv__text_ext e = measure(c, f->footer, fs * 0.85f, 1);
        float h = e.ascent + e.descent;
        L->footer_box = rect(W - pad - e.w, *bottom - h, e.w, h);
        *bottom -= h + fs * 0.5f;
    }
}

/* Cell, limits, label heights, title size and legend size of panel p: all
 * that does not depend on the plot area. */
static void init_panel(const ctx *c, panel_work *p, const stv_axes *ax, stv_axes_layout *al,
                       stv_rect cell)
{
    float fs = c->fs;
    p->ax = ax;
    p->al = al;
    al->cell = cell;
    p->x = (axis_work){&ax->x, 'x', &al->x, 0, 0, 0, 0, 0};
    p->y = (axis_work){&ax->y, 'y', &al->y, 0, 0, 0, 0, 0};
    p->y2 = (axis_work){&ax->y2, '2', &al->y2, 0, 0, 0, 0, 0};
    al->x.present = al->y.present = !ax->frameless;
    al->y2.present = !ax->frameless && ax->y2.enabled;
    axis_limits(ax, 'x', &al->x.lo, &al->x.hi);
    axis_limits(ax, 'y', &al->y.lo, &al->y.hi);
    axis_limits(ax, '2', &al->y2.lo, &al->y2.hi);
    al->x.log = ax->x.scale == STV_SCALE_LOG;
    al->y.log = ax->y.scale == STV_SCALE_LOG;
    al->y2.log = ax->y2.scale == STV_SCALE_LOG;
    if (!ax->frameless) {
        axis_work *w[3] = {&p->x, &p->y, &p->y2};
        for (int k = 0; k < 3; k++)
            if (w[k]->spec->label) {
                stv__text_ext e = measure(c, w[k]->spec->label, fs, 0);
                w[k]->label_h = e.ascent + e.descent;
            }
    }
    if (ax->title) {
        al->title_px = fit_title(c, ax->title, fs * 1.2f, cell.w);
        stv__text_ext e = measure(c, ax->title, al->title_px, 0);
        p->title_h = e.ascent + e.descent;
    }
    p->legend = ax->legend;
    p->n_legend =
        stv__legend_measure(c->font, ax, c->ppt, c->f->font_size, ax->legend_columns, &p->lm);
}

/* Ticks for the current plot area, an outside-bottom legend's columns, and
 * the decorations they need around the plot. */
static void size_panel(const ctx *c, panel_work *p, int first_pass)
{
    const float fs = c->fs, tick_px = fs;
    stv_axes_layout *al = p->al;
    if (first_pass)
        al->plot =
            rect(al->cell.x + fs * 4, al->cell.y + fs, al->cell.w - fs * 5, al->cell.h - fs * 4);
    if (p->ax->frameless) {
        p->x.tick_w = p->x.tick_h = p->y.tick_w = p->y.tick_h = 0;
        al->x.n_ticks = al->y.n_ticks = al->y2.n_ticks = 0;
    } else {
        fill_ticks(c, &p->x, al->plot.w, tick_px);
        fill_ticks(c, &p->y, al->plot.h, tick_px);
        if (al->y2.present) fill_ticks(c, &p->y2, al->plot.h, tick_px);
    }
    if (p->legend == STV_LEGEND_OUTSIDE_BOTTOM && p->n_legend && p->ax->legend_columns < 1) {
        /* as many columns as fit the cell */
        int cols = p->n_legend;
        for (; cols > 1; cols--) {
            stv__legend_measure(c->font, p->ax, c->ppt, c->f->font_size, cols, &p->lm);
            if (p->lm.w <= al->cell.w) break;
        }
        stv__legend_measure(c->font, p->ax, c->ppt, c->f->font_size, cols, &p->lm);
    }
    decorations(c, p);
}

/* Equal scales on x and y: the longer data range sets the scale, the other
 * axis widens around its middle. */
static void equal_aspect(const stv_axes *ax, stv_axes_layout *al)
{
    axis_limits(ax, 'x', &al->x.lo, &al->x.hi);
    axis_limits(ax, 'y', &al->y.lo, &al->y.hi);
    double sx = al->plot.w / fabs(al->x.hi - al->x.lo), sy = al->plot.h / fabs(al->y.hi - al->y.lo);
    if (sx > sy) {
        double mid = (al->x.lo + al->x.hi) / 2, half = (al->x.hi - al->x.lo) / 2 * sx / sy;
        al->x.lo = mid - half;
        al->x.hi = mid + half;
    } else {
        double mid = (al->y.lo + al->y.hi) / 2, half = (al->y.hi - al->y.lo) / 2 * sy / sx;
        al->y.lo = mid - half;
        al->y.hi = mid + half;
    }
}

/* Plot areas from the decorations, the edges aligned across each grid
 * column and row (frameless panels keep their own). */
static void align_plots(const stv_figure *f, panel_work *pw)
{
    float colL[8] = {0}, colR[8] = {0}, rowT[8] = {0}, rowB[8] = {0};
    for (size_t i = 0; i < f->n_axes; i++) {
        const stv_axes *ax = pw[i].ax;
        int cr = ax->col + ax->colspan - 1, rb = ax->row + ax->rowspan - 1;
        colL[ax->col] = fmaxf(colL[ax->col], pw[i].dl);
        colR[cr] = fmaxf(colR[cr], pw[i].dr);
        rowT[ax->row] = fmaxf(rowT[ax->row], pw[i].dt);
        rowB[rb] = fmaxf(rowB[rb], pw[i].db);
    }
    for (size_t i = 0; i < f->n_axes; i++) {
        panel_work *p = &pw[i];
        const stv_axes *ax = p->ax;
        stv_axes_layout *al = p->al;
        float l = colL[ax->col], r = colR[ax->col + ax->colspan - 1];
        float t = rowT[ax->row], b = rowB[ax->row + ax->rowspan - 1];
        if (ax->frameless) {
            l = p->dl;
            r = p->dr;
            t = p->dt;
            b = p->db;
        }
        al->plot = rect(al->cell.x + l, al->cell.y + t, al->cell.w - l - r, al->cell.h - t - b);
        if (al->plot.w < 4) al->plot.w = 4;
        if (al->plot.h < 4) al->plot.h = 4;
        if (ax->equal_aspect && !al->x.log && !al->y.log) equal_aspect(ax, al);
    }
}

/* Legend "best", decided once the plot areas are final: a legend that
 * would hide data wherever it goes, or is too big for the plot, moves
 * outside. Returns 1 if one moved (the plots must be sized again). */
static int resolve_best_legends(const ctx *c, const stv_figure *f, panel_work *pw)
{
    int again = 0;
    for (size_t i = 0; i < f->n_axes; i++) {
        panel_work *p = &pw[i];
        if (!p->n_legend || p->ax->legend != STV_LEGEND_BEST || p->legend != STV_LEGEND_BEST)
            continue;
        stv_axes_layout *al = p->al;
        set_axis_px(al, &al->x, 'x');
        int bk;
        double best = best_spot(p->ax, al, p->lm.w, p->lm.h, c->fs, &bk);
        if (best > 0.5 * (p->lm.w + p->lm.h) || p->lm.w > al->plot.w * 0.6f ||
            p->lm.h > al->plot.h * 0.7f) {
            p->legend = (al->cell.w > 3.5f * p->lm.w) ? STV_LEGEND_OUTSIDE_RIGHT
                                                      : STV_LEGEND_OUTSIDE_BOTTOM;
            again = 1;
        }
    }
    return again;
}

/* Iterates: ticks depend on the plot size, decorations on the ticks. */
static void size_plots(const ctx *c, panel_work *pw)
{
    const stv_figure *f = c->f;
    int pass_limit = 4;
    for (int pass = 0; pass < pass_limit; pass++) {
        for (size_t i = 0; i < f->n_axes; i++) size_panel(c, &pw[i], pass == 0);
        align_plots(f, pw);
        if (pass == pass_limit - 2 && resolve_best_legends(c, f, pw) && pass_limit < 6)
            pass_limit++;
    }
}

/* Final placement of one panel's ticks, labels, title and legend. */
static void place_panel(const ctx *c, panel_work *p)
{
    const float fs = c->fs, tick_px = fs;
    stv_axes_layout *al = p->al;
    const stv_axes *ax = p->ax;
    if (!ax->frameless) {
        place_axis(c, p, &p->x, tick_px);
        place_axis(c, p, &p->y, tick_px);
        if (al->y2.present) place_axis(c, p, &p->y2, tick_px);
        for (int k = 0; k < 3; k++) {
            stv_axis_layout *o = k == 0 ? &al->x : k == 1 ? &al->y : &al->y2;
            char which = k == 0 ? 'x' : k == 1 ? 'y' : '2';
            for (size_t m = 0; m < o->n_minor; m++)
                o->minor_pos[m] = (float)stv_axis_to_px(al, which, o->minor_pos[m]);
        }
    }
    if (ax->title) {
        stv__text_ext e = measure(c, ax->title, al->title_px, 0);
        float expo = fmaxf(p->y.exp_h, p->y2.exp_h);
        float y =
            al->plot.y - STV__TITLE_PAD_PT * c->ppt - (expo ? expo + fs * 0.3f : 0) - p->title_h;
        /* panels of one row share the top decoration: titles line up */
        if (!ax->frameless && y > al->cell.y) y = al->cell.y;
        /* centred over the plot, but inside the cell */
        float x = al->plot.x + (al->plot.w - e.w) * 0.5f;
        if (x + e.w > al->cell.x + al->cell.w) x = al->cell.x + al->cell.w - e.w;
        if (x < al->cell.x) x = al->cell.x;
        al->title_box = rect(x, y, e.w, p->title_h);
    }
    if (p->n_legend) {
        float w = p->lm.w, h = p->lm.h;
        if (p->legend == STV_LEGEND_OUTSIDE_RIGHT) {
            float x = al->plot.x + al->plot.w + p->dr - w - fs * 0.2f;
            al->legend_box = rect(x, al->plot.y, w, h);
        } else if (p->legend == STV_LEGEND_OUTSIDE_BOTTOM) {
            /* centred under the plot, but inside the cell */
            float x = al->plot.x + (al->plot.w - w) * 0.5f;
            if (x + w > al->cell.x + al->cell.w) x = al->cell.x + al->cell.w - w;
            if (x < al->cell.x) x = al->cell.x;
            al->legend_box = rect(x, al->plot.y + al->plot.h + p->db - h, w, h);
        } else if (p->legend == STV_LEGEND_BEST) {
            int bk;
            best_spot(ax, al, w, h, fs, &bk);
            al->legend_box = legend_at(STV_LEGEND_BEST, bk, al->plot, w, h, fs * 0.5f);
        } else {
            al->legend_box = legend_at(p->legend, 0, al->plot, w, h, fs * 0.5f);
        }
    }
}

/* The box of one annotation as the renderer draws it: anchored, aligned,
 * rotated, an unrotated one kept inside the figure, with its white box. */
static int annotation_box(const ctx *c, const stv_axes_layout *al, const stv__shape *s,
                          stv_rect *out)
{
    double x, y;
    const stv_text_desc *t = &s->t;
    if (t->coord == STV_COORD_PIXEL) {
        x = s->p[0];
        y = s->p[1];
    } else if (t->coord == STV_COORD_AXES) {
        x = al->plot.x + s->p[0] * al->plot.w;
        y = al->plot.y + (1 - s->p[1]) * al->plot.h;
    } else {
        x = stv_axis_to_px(al, 'x', s->p[0]);
        y = stv_axis_to_px(al, t->y2 ? '2' : 'y', s->p[1]);
    }
    if (!isfinite(x) || !isfinite(y) || !s->text || !*s->text) return 0;
    float px = (t->size > 0 ? t->size : c->f->font_size) * c->ppt;
    stv__text_ext e = measure(c, s->text, px, t->raw);
    stv_align ha = t->halign == STV_ALIGN_DEFAULT ? STV_ALIGN_LEFT : t->halign;
    stv_align va = t->valign == STV_ALIGN_DEFAULT ? STV_ALIGN_MIDDLE : t->valign;
    float dx = ha == STV_ALIGN_CENTER ? -e.w * 0.5f : ha == STV_ALIGN_RIGHT ? -e.w : 0;
    float dy = va == STV_ALIGN_TOP      ? e.ascent
               : va == STV_ALIGN_BOTTOM ? -e.descent
                                        : (e.ascent - e.descent) * 0.5f;
    float X = (float)x, Y = (float)y, W = (float)c->f->width, H = (float)c->f->height;
    float a = t->rotation * (float)(3.14159265358979323846 / 180.0), cs = cosf(a), sn = sinf(a);
    if (t->rotation == 90) cs = 0, sn = 1;
    if (t->rotation == 0) { /* as the renderer: kept inside the figure */
        float pad = px * 0.35f;
        if (X + dx + e.w + pad > W) dx = W - pad - e.w - X;
        if (X + dx < pad) dx = pad - X;
        if (Y + dy - e.ascent < pad) dy = pad + e.ascent - Y;
        if (Y + dy + e.descent + pad > H) dy = H - pad - e.descent - Y;
    }
    float bp = t->box ? px * 0.3f : 0;
    float lx[2] = {dx - bp, dx + e.w + bp}, ly[2] = {dy - e.ascent - bp, dy + e.descent + bp};
    float x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
    for (int i = 0; i < 4; i++) {
        float u = lx[i & 1], v = ly[i >> 1];
        float qx = X + u * cs + v * sn, qy = Y - u * sn + v * cs;
        x0 = fminf(x0, qx), x1 = fmaxf(x1, qx), y0 = fminf(y0, qy), y1 = fmaxf(y1, qy);
    }
    *out = rect(x0, y0, x1 - x0, y1 - y0);
    return 1;
}

/* The boxes of all annotations, panels' first (in order), then the figure's. */
static int place_annotations(const ctx *c, stv_figure_layout *L)
{
    const stv_figure *f = c->f;
    size_t n = f->n_texts;
    for (size_t i = 0; i < f->n_axes; i++) n += f->axes[i]->n_shapes;
    L->texts = n ? calloc(n, sizeof *L->texts) : NULL;
    if (n && !L->texts) return -1;
    stv_axes_layout whole = {.plot = {0, 0, (float)f->width, (float)f->height}};
    for (size_t i = 0; i <= f->n_axes; i++) {
        const int fig = i == f->n_axes;
        const stv__shape *sh = fig ? f->texts : f->axes[i]->shapes;
        const size_t ns = fig ? f->n_texts : f->axes[i]->n_shapes;
        for (size_t k = 0; k < ns; k++) {
            if (sh[k].kind != STV__TEXT) continue;
            stv_text_layout *t = &L->texts[L->n_texts];
            if (!annotation_box(c, fig ? &whole : &L->axes[i], &sh[k], &t->box)) continue;
            t->axes = fig ? -1 : (int)i;
            t->clipped = sh[k].t.clip != 0;
            L->n_texts++;
        }
    }
    return 0;
}

int stv__layout(const stv_figure *f, stv__font *font, stv_figure_layout **out, stv_error *err)
{
    *out = NULL;
    if (!f) return stv_error_set(err, STV_ERR_INPUT, "layout: NULL figure");
    if (f->err.code) return stv_error_set(err, f->err.code, "%s", f->err.msg);
    stv_figure_layout *L = calloc(1, sizeof *L);
    stv_axes_layout *als = f->n_axes ? calloc(f->n_axes, sizeof *als) : NULL;
    panel_work *pw = f->n_axes ? calloc(f->n_axes, sizeof *pw) : NULL;
    if (!L || (f->n_axes && (!als || !pw))) {
        free(L);
        free(als);
        free(pw);
        return stv_error_set(err, STV_ERR_NOMEM, "layout: out of memory");
    }
    ctx c = {f, font, f->dpi / 72.0f, 0};
    c.fs = f->font_size * c.ppt;
    L->width = f->width;
    L->height = f->height;
    L->dpi = f->dpi;
    L->px_per_pt = c.ppt;
    L->n_axes = f->n_axes;
    L->axes = als;
    const float fs = c.fs, pad = fs * 0.7f, gap = fs * 0.8f;
    float top, bottom;
    place_figure_text(&c, L, pad, &top, &bottom);
    float cw = ((float)f->width - 2 * pad - gap * (float)(f->cols - 1)) / (float)f->cols;
    float ch = (bottom - top - gap * (float)(f->rows - 1)) / (float)f->rows;
    if (cw < 8) cw = 8;
    if (ch < 8) ch = 8;
    for (size_t i = 0; i < f->n_axes; i++) {
        const stv_axes *ax = f->axes[i];
        init_panel(&c, &pw[i], ax, &als[i],
                   rect(pad + (float)ax->col * (cw + gap), top + (float)ax->row * (ch + gap),
                        cw * (float)ax->colspan + gap * (float)(ax->colspan - 1),
                        ch * (float)ax->rowspan + gap * (float)(ax->rowspan - 1)));
    }
    size_plots(&c, pw);
    for (size_t i = 0; i < f->n_axes; i++) place_panel(&c, &pw[i]);
    free(pw);
    if (place_annotations(&c, L)) {
        stv_figure_layout_free(L);
        return stv_error_set(err, STV_ERR_NOMEM, "layout: out of memory");
    }
    *out = L;
    return 0;
}

void stv_figure_layout_free(stv_figure_layout *l)
{
    if (!l) return;
    free(l->axes);
    free(l->texts);
    free(l);
}

int stv_figure_layout_compute(const stv_figure *f, const char *font, stv_figure_layout **out,
                              stv_error *err)
{
    *out = NULL;
    stv__font *fo;
    int rc = stv__font_open(&fo, font, err);
    if (rc) return rc;
    rc = stv__layout(f, fo, out, err);
    stv__font_close(fo);
    return rc;
}

double stv_axis_to_px(const stv_axes_layout *a, char which, double v)
{
    const stv_axis_layout *o = which == 'x' ? &a->x : which == 'y' ? &a->y : &a->y2;
    double lo = o->lo, hi = o->hi;
    if (o->log) {
        if (!(v > 0)) return NAN;
        v = log10(v);
        lo = log10(lo);
        hi = log10(hi);
    }
    double t = (v - lo) / (hi - lo);
    if (which == 'x') return a->plot.x + t * a->plot.w;
    return a->plot.y + (1 - t) * a->plot.h;
}

double stv_axis_from_px(const stv_axes_layout *a, char which, double px)
{
    const stv_axis_layout *o = which == 'x' ? &a->x : which == 'y' ? &a->y : &a->y2;
    double t = which == 'x' ? (px - a->plot.x) / a->plot.w : 1 - (px - a->plot.y) / a->plot.h;
    double lo = o->lo, hi = o->hi;
    if (o->log) return pow(10, log10(lo) + t * (log10(hi) - log10(lo)));
    return lo + t * (hi - lo);
}

static int overlap(stv_rect a, stv_rect b)
{
    if (a.w <= 0 || b.w <= 0) return 0;
    const float e = 0.5f;
    return a.x + e < b.x + b.w && b.x + e < a.x + a.w && a.y + e < b.y + b.h && b.y + e < a.y + a.h;
}

int stv_figure_layout_has_overlap(const stv_figure_layout *l)
{
    size_t cap = 8 + l->n_axes * (3 * (STV_MAX_TICKS + 2) + 2), n = 0;
    stv_rect *r = malloc(cap * sizeof *r);
    if (!r) return 1;
    r[n++] = l->title_box;
    r[n++] = l->footer_box;
    for (size_t i = 0; i < l->n_axes; i++) {
        const stv_axes_layout *a = &l->axes[i];
        r[n++] = a->title_box;
        const stv_axis_layout *ax[3] = {&a->x, &a->y, &a->y2};
        for (int k = 0; k < 3; k++) {
            if (!ax[k]->present) continue;
            for (size_t t = 0; t < ax[k]->n_ticks; t++) r[n++] = ax[k]->ticks[t].label_box;
            r[n++] = ax[k]->label_box;
            r[n++] = ax[k]->exponent_box;
        }
    }
    int hit = 0;
    for (size_t i = 0; i < n && !hit; i++)
        for (size_t j = i + 1; j < n && !hit; j++) hit = overlap(r[i], r[j]);
    free(r);
    return hit;
}
