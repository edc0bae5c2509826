/* layout_check.c: the rules every figure layout keeps, for any vehicle (texts inside the canvas
 * and apart, legends inside their plots, annotations off the markers and the frame), checked from
 * the layout and the spec alone, so a test can hold all figures of many vehicles to them. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

#include "plot/plot.h"

/* Slack for rounding: boxes are float, the renderer snaps to pixels. */
#define EPS 0.5f

typedef struct named_box {
    stv_rect r;
    int axes;         /* panel, -1 for the figure */
    const char *what; /* for the message */
} named_box;

typedef struct report {
    int n;
    char *why;
    size_t size;
} report;

static void problem(report *rp, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void problem(report *rp, const char *fmt, ...)
{
    if (rp->n++ || !rp->why || !rp->size) return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(rp->why, rp->size, fmt, ap);
    va_end(ap);
}

static int overlap(stv_rect a, stv_rect b)
{
    return a.x + EPS < b.x + b.w && b.x + EPS < a.x + a.w && a.y + EPS < b.y + b.h &&
           b.y + EPS < a.y + a.h;
}

static int inside(stv_rect in, stv_rect out)
{
    return in.x >= out.x - EPS && in.y >= out.y - EPS && in.x + in.w <= out.x + out.w + EPS &&
           in.y + in.h <= out.y + out.h + EPS;
}

static stv_rect clip_to(stv_rect a, stv_rect c)
{
    float x0 = fmaxf(a.x, c.x), y0 = fmaxf(a.y, c.y);
    float x1 = fminf(a.x + a.w, c.x + c.w), y1 = fminf(a.y + a.h, c.y + c.h);
    return (stv_rect){x0, y0, x1 > x0 ? x1 - x0 : 0, y1 > y0 ? y1 - y0 : 0};
}

static void push(named_box *b, size_t *n, stv_rect r, int axes, const char *what)
{
    if (r.w > 0 && r.h > 0) b[(*n)++] = (named_box){r, axes, what};
}

/* Every text of the layout: titles, footer, tick and axis labels, exponents,
 * legends (as one box each) and annotations (clipped ones cut to the plot). */
static named_box *collect(const stv_figure_layout *l, size_t *n_out)
{
    size_t cap = 2 + l->n_texts + l->n_axes * (2 + 3 * (STV_MAX_TICKS + 2)), n = 0;
    named_box *b = malloc(cap * sizeof *b);
    if (!b) return NULL;
    push(b, &n, l->title_box, -1, "figure title");
    push(b, &n, l->footer_box, -1, "footer");
    for (size_t i = 0; i < l->n_axes; i++) {
        const stv_axes_layout *a = &l->axes[i];
        push(b, &n, a->title_box, (int)i, "panel title");
        push(b, &n, a->legend_box, (int)i, "legend");
        const stv_axis_layout *ax[3] = {&a->x, &a->y, &a->y2};
        static const char *const tick[3] = {"x tick label", "y tick label", "y2 tick label"};
        static const char *const label[3] = {"x label", "y label", "y2 label"};
        for (int k = 0; k < 3; k++) {
            if (!ax[k]->present) continue;
            for (size_t t = 0; t < ax[k]->n_ticks; t++)
                push(b, &n, ax[k]->ticks[t].label_box, (int)i, tick[k]);
            push(b, &n, ax[k]->label_box, (int)i, label[k]);
            push(b, &n, ax[k]->exponent_box, (int)i, "×10ⁿ note");
        }
    }
    for (size_t i = 0; i < l->n_texts; i++) {
        const stv_text_layout *t = &l->texts[i];
        stv_rect r = t->box;
        if (t->clipped && t->axes >= 0) r = clip_to(r, l->axes[t->axes].plot);
        push(b, &n, r, t->axes, "annotation");
    }
    *n_out = n;
    return b;
}

static void describe(char *buf, size_t n, const named_box *b)
{
    snprintf(buf, n, "%s (panel %d) at %.0f,%.0f %.0fx%.0f", b->what, b->axes, b->r.x, b->r.y,
             b->r.w, b->r.h);
}

/* Markers of scatter series inside the plot, as boxes of 80 % of their size
 * (a label may touch a marker's rim, not cover it). */
static void check_markers(const stv_figure *f, const stv_figure_layout *l, const named_box *b,
                          size_t nb, report *rp)
{
    for (size_t i = 0; i < f->n_axes && i < l->n_axes; i++) {
        const stv_axes *ax = f->axes[i];
        const stv_axes_layout *al = &l->axes[i];
        for (size_t s = 0; s < ax->n_series; s++) {
            const stv__series *se = &ax->series[s];
            if (se->kind != STV__SCATTER) continue;
            float r = se->marker_size * l->px_per_pt * 0.4f;
            for (size_t k = 0; k < se->n; k++) {
                double px = stv_axis_to_px(al, 'x', se->x[k]);
                double py = stv_axis_to_px(al, se->y2 ? '2' : 'y', se->y[k]);
                if (!isfinite(px) || !isfinite(py) || px < al->plot.x ||
                    px > al->plot.x + al->plot.w || py < al->plot.y || py > al->plot.y + al->plot.h)
                    continue;
                stv_rect m = {(float)px - r, (float)py - r, 2 * r, 2 * r};
                for (size_t j = 0; j < nb; j++) {
                    if (b[j].axes != (int)i || !overlap(b[j].r, m)) continue;
                    char d[160];
                    describe(d, sizeof d, &b[j]);
                    problem(rp, "%s covers a marker at %.0f,%.0f", d, px, py);
                }
            }
        }
    }
}

/* An annotation of a framed panel lies inside or outside the plot, never
 * across the frame (where it would sit on the spine). */
static void check_frames(const stv_figure *f, const stv_figure_layout *l, report *rp)
{
    for (size_t i = 0; i < l->n_texts; i++) {
        const stv_text_layout *t = &l->texts[i];
        if (t->axes < 0 || t->clipped || (size_t)t->axes >= f->n_axes ||
            f->axes[t->axes]->frameless)
            continue;
        stv_rect p = l->axes[t->axes].plot, r = t->box;
        if (!overlap(r, p) || inside(r, p)) continue;
        problem(rp, "annotation (panel %d) at %.0f,%.0f %.0fx%.0f crosses the plot frame", t->axes,
                r.x, r.y, r.w, r.h);
    }
}

int stv_figure_layout_check(const stv_figure *f, const stv_figure_layout *l, char *why, size_t n)
{
    report rp = {0, why, n};
    if (why && n) why[0] = '\0';
    size_t nb = 0;
    named_box *b = collect(l, &nb);
    if (!b) {
        problem(&rp, "out of memory");
        return rp.n;
    }
    const stv_rect canvas = {0, 0, (float)l->width, (float)l->height};
    char d1[160], d2[160];
    for (size_t i = 0; i < nb; i++) {
        if (inside(b[i].r, canvas)) continue;
        describe(d1, sizeof d1, &b[i]);
        problem(&rp, "%s runs off the %dx%d canvas", d1, l->width, l->height);
    }
    for (size_t i = 0; i < nb; i++)
        for (size_t j = i + 1; j < nb; j++) {
            if (!overlap(b[i].r, b[j].r)) continue;
            describe(d1, sizeof d1, &b[i]);
            describe(d2, sizeof d2, &b[j]);
            problem(&rp, "%s overlaps %s", d1, d2);
        }
    for (size_t i = 0; i < f->n_axes && i < l->n_axes; i++) {
        const stv_axes_layout *a = &l->axes[i];
        stv_legend_pos pos = f->axes[i]->legend;
        int outside = pos == STV_LEGEND_OUTSIDE_RIGHT || pos == STV_LEGEND_OUTSIDE_BOTTOM ||
                      !overlap(a->legend_box, a->plot); /* "best" moved it out */
        if (a->legend_box.w > 0 && !outside && !inside(a->legend_box, a->plot))
            problem(&rp, "legend of panel %zu (%.0fx%.0f) does not fit its plot area (%.0fx%.0f)",
                    i, a->legend_box.w, a->legend_box.h, a->plot.w, a->plot.h);
    }
    check_markers(f, l, b, nb, &rp);
    check_frames(f, l, &rp);
    free(b);
    return rp.n;
}
