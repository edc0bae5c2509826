/* figures_modal.c: time response (figure 5, and the panels of 27), poles in the s-plane (6) and the
 * eigenvectors of poles 1-4 (7-10). */
#include "study/figures_internal.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ------------------------------------------------------------ time response */

int stv__fig_time_panels(stv__figctx *c, const stv_timeseries *ts, const stv_timeseries *ref)
{
    static const char *const ylabel[3] = {"y [m]", "θ [rad]", "x_A [m]"};
    static const char *const csvname[3] = {"y [m]", "θ [rad]", "x_A [m]"};
    static const char *const csvref[3] = {"y without absorber [m]", "θ without absorber [rad]", ""};
    const stv_study *s = c->s;
    const stv_config *cfg = &s->cfg;
    /* Panels: bounce, pitch and the absorber when there is one (the last
     * coordinate); wheel coordinates are not drawn here. */
    const int n = ts->n < 2 ? ts->n : 2 + (ts->n & 1), col[3] = {0, 1, ts->n - 1};
    if (ref && (ref->samples != ts->samples || !ref->t)) ref = NULL;
    int rc = stv__fig_new(c, n, 1);
    if (rc) return rc;
    if (!ts->t || ts->samples == 0 || n < 1)
        return stv_error_set(c->err, STV_ERR_INPUT, "no time response");

    char w[32];
    stv__fmt_value(w, sizeof w, s->omega * stv__freq_scale(s));
    for (int j = 0; j < n; j++) {
        char title[160], xlabel[160];
        const stv__coord_info *ci = stv__coord(j < 2 ? (stv_dof_kind)j : STV_COORD_ABSORBER);
        /* With a reference the colours are explained in the titles: legends
         * beside the panels would shrink some and misalign the time axes. */
        const char *grey = ref && j < 2 && j < ref->n ? " (grey: without absorber)" : "";
        char start[96];
        if (j == STV__Y) {
            if (cfg->time.bounce_rate0 == 0)
                snprintf(start, sizeof start, "y_0 = %g m at rest", cfg->time.bounce0);
            else
                snprintf(start, sizeof start, "y_0 = %g m, dy/dt = %g m/s", cfg->time.bounce0,
                         cfg->time.bounce_rate0);
            snprintf(title, sizeof title, "bounce y(t) from %s%s", start, grey);
        } else if (j == STV__TH) {
            if (cfg->time.pitch_rate0 == 0)
                snprintf(start, sizeof start, "θ_0 = %g rad at rest", cfg->time.pitch0);
            else
                snprintf(start, sizeof start, "θ_0 = %g rad, dθ/dt = %g rad/s", cfg->time.pitch0,
                         cfg->time.pitch_rate0);
            snprintf(title, sizeof title, "pitch θ(t), nose-down positive, from %s%s", start, grey);
        } else {
            snprintf(title, sizeof title,
                     "absorber x_A(t), starting unstretched at rest (x_A(0) = %g m)",
                     ts->x[col[j]][0]);
        }
        snprintf(xlabel, sizeof xlabel, "t [s]   (force %g N sin ωt at the CG, %s = %s %s; %s)",
                 cfg->excitation.force, cfg->frequency.unit == STV_UNIT_HZ ? "f" : "ω", w,
                 stv__freq_unit(s),
                 ts->method == STV_TIME_ODE ? "numerical integration" : "closed form");
        stv_axes *ax = stv_fig_axes(c->fig, j, 0,
                                    &(stv_axes_desc){.title = title,
                                                     .x = {.label = j == n - 1 ? xlabel : NULL,
                                                           .fixed = 1,
                                                           .min = ts->t[0],
                                                           .max = ts->t[ts->samples - 1]},
                                                     .y = {.label = ylabel[j]},
                                                     .legend = STV_LEGEND_NONE});
        if (ref && j < 2 && j < ref->n)
            stv_fig_line(ax, ref->t, ref->x[j], ref->samples,
                         &(stv_line_desc){.label = "without absorber",
                                          .color = STV_GRAY,
                                          .width = 1.0f,
                                          .alpha = 0.8f,
                                          .z = 0});
        stv_fig_line(
            ax, ts->t, ts->x[col[j]], ts->samples,
            &(stv_line_desc){
                .label = ref ? "with absorber" : NULL, .color = ci->color, .width = 1.6f, .z = 1});
    }

    stv__csv_text(c->csv, 0, "t [s]");
    for (int j = 0; j < n; j++) stv__csv_text(c->csv, 1 + j, csvname[j]);
    const int nr = ref ? (ref->n < 2 ? ref->n : 2) : 0;
    for (int j = 0; j < nr; j++) stv__csv_text(c->csv, 1 + n + j, csvref[j]);
    stv__csv_end(c->csv);
    for (size_t k = 0; k < ts->samples; k++) {
        stv__csv_num(c->csv, 0, ts->t[k]);
        for (int j = 0; j < n; j++) stv__csv_num(c->csv, 1 + j, ts->x[col[j]][k]);
        for (int j = 0; j < nr; j++) stv__csv_num(c->csv, 1 + n + j, ref->x[j][k]);
        stv__csv_end(c->csv);
    }
    return 0;
}

int stv__fig_time_response(stv__figctx *c)
{
    return stv__fig_time_panels(c, &c->s->time, NULL);
}

/* ------------------------------------------------------------ s-plane */

typedef struct view {
    double x0, x1, y0, y1;
} view;

/* Where the ray from the origin along (dx, dy) leaves the view (the origin
 * is inside). Returns the ray parameter. */
static double ray_exit(const view *v, double dx, double dy)
{
    double t = INFINITY;
    if (dx > 0) t = fmin(t, v->x1 / dx);
    if (dx < 0) t = fmin(t, v->x0 / dx);
    if (dy > 0) t = fmin(t, v->y1 / dy);
    if (dy < 0) t = fmin(t, v->y0 / dy);
    return t;
}

/* Position of a point on the view's border as a fraction of the perimeter
 * (top edge, then left edge downwards), to keep guide labels apart. */
static double border_pos(const view *v, double x, double y)
{
    double w = v->x1 - v->x0, h = v->y1 - v->y0;
    if (fabs(y - v->y1) <= 1e-9 * h) return (v->x1 - x) / w; /* top: 0..1 */
    return 1 + (v->y1 - y) / h;                              /* left: 1..2 */
}

static void guide_zeta(stv_axes *ax, const view *v, stv__placer *pl)
{
    static const double zetas[] = {0.01, 0.02, 0.05, 0.1, 0.2, 0.3, 0.5, 0.7};
    double kept[16];
    int nk = 0;
    const stv_color guide = STV_RGB(0x999999);
    for (size_t i = 0; i < sizeof zetas / sizeof zetas[0]; i++) {
        double z = zetas[i], dx = -z, dy = sqrt(1 - z * z);
        double t = ray_exit(v, dx, dy);
        if (!isfinite(t) || t <= 0) continue;
        double ex = dx * t, ey = dy * t;
        /* Guides whose labels would touch a kept one are left out: in a view
         * tall and narrow (poles near the axis) the big ζ all leave near 0. */
        double pos = border_pos(v, ex, ey);
        int close = 0;
        for (int k = 0; k < nk; k++) close |= fabs(pos - kept[k]) < 0.07;
        if (close || nk >= 16) continue;
        kept[nk++] = pos;
        double xs[3] = {dx * t, 0, dx * t}, ys[3] = {dy * t, 0, -dy * t};
        stv_fig_line(
            ax, xs, ys, 3,
            &(stv_line_desc){.color = guide, .width = 0.8f, .dash = STV_DASH_DASHED, .z = -2});
        stv__placer_block_line(pl, xs, ys, 3);
        char label[32];
        snprintf(label, sizeof label, "ζ = %g", z);
        /* Inside the border by 1.5 % of the view, on the ray, clear of the
         * frame: right of the ray under the top, above it at the left. */
        int top = fabs(ey - v->y1) <= 1e-9 * (v->y1 - v->y0);
        double lx, ly;
        if (top) {
            ly = v->y1 - 0.015 * (v->y1 - v->y0);
            lx = dx / dy * ly - 0.004 * (v->x1 - v->x0);
            /* near the left corner: keep the label's left end inside */
            const double wl = 7 * 0.6 * 7.5 * pl->dpi / 72.0 / pl->sx;
            if (lx - wl < v->x0 + 0.01 * (v->x1 - v->x0)) lx = v->x0 + 0.01 * (v->x1 - v->x0) + wl;
        } else {
            lx = v->x0 + 0.01 * (v->x1 - v->x0);
            ly = dy / dx * lx + 0.01 * (v->y1 - v->y0);
            /* near the top corner: keep the label's top inside */
            const double hl = 1.3 * 7.5 * pl->dpi / 72.0 / pl->sy;
            if (ly + hl > v->y1 - 0.015 * (v->y1 - v->y0))
                ly = v->y1 - 0.015 * (v->y1 - v->y0) - hl;
        }
        const stv_align ha = top ? STV_ALIGN_RIGHT : STV_ALIGN_LEFT,
                        va = top ? STV_ALIGN_TOP : STV_ALIGN_BOTTOM;
        stv_fig_text(
            ax, lx, ly, label,
            &(stv_text_desc){.size = 7.5f, .color = STV_RGB(0x666666), .halign = ha, .valign = va});
        stv__placer_block_text(pl, lx, ly, label, 7.5f, ha, va);
    }
}

static void guide_wn(const stv_study *s, stv_axes *ax, const view *v, double wn_max,
                     stv__placer *pl)
{
    /* The view is in the frequency unit already (see stv__fig_poles). */
    stv_ticks t;
    if (stv_ticks_linear(0, wn_max, 5, &t)) return;
    const stv_color guide = STV_RGB(0x999999);
    enum { N = 1201 };
    double *xs = malloc(2 * N * sizeof *xs);
    if (!xs) return;
    double *ys = xs + N;
    for (size_t i = 0; i < t.n; i++) {
        double r = t.v[i];
        if (!(r > 0) || r > hypot(fmax(fabs(v->x0), fabs(v->x1)), fmax(fabs(v->y0), fabs(v->y1))))
            continue;
        /* Sampled along x across the view (both halves, joined by a gap),
         * so the arc reaches the borders whatever the view's shape. */
        const int H = N / 2;
        for (int p = 0; p < H; p++) {
            double x = v->x0 + (v->x1 - v->x0) * p / (H - 1);
            double y = fabs(x) <= r ? sqrt(r * r - x * x) : NAN;
            xs[p] = xs[H + 1 + p] = x;
            ys[p] = y <= v->y1 ? y : NAN;
            ys[H + 1 + p] = -y >= v->y0 ? -y : NAN;
        }
        xs[H] = ys[H] = NAN;
        stv_fig_line(
            ax, xs, ys, 2 * H + 1,
            &(stv_line_desc){.color = guide, .width = 0.8f, .dash = STV_DASH_DOTTED, .z = -2});
        stv__placer_block_line(pl, xs, ys, 2 * H + 1);
        /* Labelled right of the imaginary axis, where a stable system's
         * view is empty (the ζ labels take the left and top borders). */
        double lx = 0.01 * (v->x1 - v->x0), ly = sqrt(fmax(r * r - lx * lx, 0));
        if (ly > 0.92 * v->y1 || lx > v->x1) continue; /* the text would cross the border */
        char val[32], label[48];
        stv__fmt_value(val, sizeof val, t.v[i]);
        snprintf(label, sizeof label, "ω_n = %s %s", val, stv__freq_unit(s));
        if (s->cfg.frequency.unit == STV_UNIT_HZ) snprintf(label, sizeof label, "f_n = %s Hz", val);
        stv_fig_text(
            ax, lx, ly, label,
            &(stv_text_desc){.size = 7.5f, .color = STV_RGB(0x666666), .valign = STV_ALIGN_BOTTOM});
        stv_fig_text(
            ax, lx, -ly, label,
            &(stv_text_desc){.size = 7.5f, .color = STV_RGB(0x666666), .valign = STV_ALIGN_TOP});
        stv__placer_block_text(pl, lx, ly, label, 7.5f, STV_ALIGN_LEFT, STV_ALIGN_BOTTOM);
        stv__placer_block_text(pl, lx, -ly, label, 7.5f, STV_ALIGN_LEFT, STV_ALIGN_TOP);
    }
    free(xs);
}

static void add_poles(stv_axes *ax, const stv_modal *md, double unit, const char *label,
                      stv_color col, float size)
{
    double x[STV_MAX_STATE], y[STV_MAX_STATE];
    for (int k = 0; k < md->npoles; k++) {
        x[k] = creal(md->pole[k].s) * unit;
        y[k] = cimag(md->pole[k].s) * unit;
    }
    stv_fig_scatter(ax, x, y, (size_t)md->npoles,
                    &(stv_scatter_desc){.label = label,
                                        .color = col,
                                        .marker = STV_MARKER_CROSS,
                                        .size = size,
                                        .edge_width = 2.0f,
                                        .z = 5});
}

static void label_poles(const stv_study *s, stv_axes *ax, const stv_modal *md, int upper,
                        stv_color col, const view *v, stv__placer *pl)
{
    double done[STV_MAX_STATE][2];
    int nd = 0;
    const double unit = stv__freq_scale(s);
    for (int k = 0; k < md->npoles; k++) {
        const stv_pole *p = &md->pole[k];
        const double complex ps = p->s * unit; /* in the view's unit */
        /* Real poles (to rounding) are labelled once, with the vehicle's. */
        const double scale = fmax(fmax(fabs(v->x0), fabs(v->x1)), fabs(v->y1));
        const int real = fabs(cimag(ps)) <= 1e-9 * cabs(ps) || cabs(ps) < 1e-6 * scale;
        if (real ? !upper : upper ? cimag(p->s) < 0 : cimag(p->s) > 0) continue;
        /* Poles crowded together (real poles near the origin) get one label. */
        double u = (creal(ps) - v->x0) / (v->x1 - v->x0),
               w0 = (cimag(ps) - v->y0) / (v->y1 - v->y0);
        int crowded = 0;
        for (int d = 0; d < nd; d++)
            crowded |= fabs(u - done[d][0]) < 0.16 && fabs(w0 - done[d][1]) < 0.06;
        if (crowded) continue;
        done[nd][0] = u;
        done[nd++][1] = w0;
        char w[32], z[32], label[96];
        stv__fmt_value(w, sizeof w, p->wn * stv__freq_scale(s));
        stv__fmt_sig(z, sizeof z, fabs(p->zeta) < 1e-12 ? 0.0 : p->zeta, 3);
        snprintf(label, sizeof label, "%s %s, ζ %s", w, stv__freq_unit(s),
                 isfinite(p->zeta) ? z : "n/a");
        stv__placer_text(pl, ax, creal(ps), cimag(ps), label, 7.5f, col);
    }
}

int stv__fig_poles(stv__figctx *c)
{
    const stv_study *s = c->s;
    const stv_modal *mds[2] = {&s->modal,
                               stv_model_absorber_dof(&s->model_abs) >= 0 ? &s->modal_abs : NULL};
    int rc = stv__fig_new(c, 1, 1);
    if (rc) return rc;

    /* The s-plane in the [frequency] unit: s/2π for Hz, a uniform scale, so the
     * constant-ζ rays and constant-ω_n circles keep their shapes. */
    const double unit = stv__freq_scale(s);
    const int hz = s->cfg.frequency.unit == STV_UNIT_HZ;
    double re0 = 0, re1 = 0, im = 0, wn_max = 0;
    for (int m = 0; m < 2; m++)
        for (int k = 0; mds[m] && k < mds[m]->npoles; k++) {
            double complex p = mds[m]->pole[k].s * unit;
            re0 = fmin(re0, creal(p));
            re1 = fmax(re1, creal(p));
            im = fmax(im, fabs(cimag(p)));
            wn_max = fmax(wn_max, cabs(p));
        }
    double span = re1 - re0;
    if (!(span > 0)) span = 0.1 * fmax(im, 1.0);
    if (!(im > 0)) im = 0.6 * span;
    /* Room right of the axis for the ω_n labels. */
    view v = {re0 - 0.3 * span, re1 + 0.3 * span, -1.18 * im, 1.18 * im};

    stv_axes *ax = stv_fig_axes(
        c->fig, 0, 0,
        &(stv_axes_desc){.title = hz ? "poles s/2π = −ζf_n ± if_n√(1−ζ^2), with guides of "
                                       "constant ζ and f_n"
                                     : "poles s = −ζω_n ± iω_n√(1−ζ^2), with guides of constant "
                                       "ζ and ω_n",
                         /* The guides replace the grid, which would read as ω_n arcs. */
                         .x = {.label = hz ? "Re s/2π [Hz]" : "Re s [rad/s]",
                               .fixed = 1,
                               .min = v.x0,
                               .max = v.x1,
                               .no_grid = 1},
                         .y = {.label = hz ? "Im s/2π [Hz]" : "Im s [rad/s]",
                               .fixed = 1,
                               .min = v.y0,
                               .max = v.y1,
                               .no_grid = 1},
                         .legend = STV_LEGEND_OUTSIDE_BOTTOM});
    /* The axes as solid lines (reference lines are always dashed). */
    const double ax_x[2] = {v.x0, v.x1}, ax_y[2] = {v.y0, v.y1}, zero[2] = {0, 0};
    stv_fig_line(ax, ax_x, zero, 2,
                 &(stv_line_desc){.color = STV_RGB(0x444444), .width = 0.8f, .z = -1});
    stv_fig_line(ax, zero, ax_y, 2,
                 &(stv_line_desc){.color = STV_RGB(0x444444), .width = 0.8f, .z = -1});
    /* The plot takes about 0.87 of the width and 0.6 of the height (title
     * above; ticks, label, legend and footer below). */
    stv__placer pl;
    stv__placer_init(&pl, c, v.x0, v.x1, v.y0, v.y1, 0.87, 0.6);
    stv__placer_block_axes(&pl, 0.8);
    for (int m = 0; m < 2; m++)
        for (int k = 0; mds[m] && k < mds[m]->npoles; k++)
            stv__placer_block(&pl, creal(mds[m]->pole[k].s) * unit, cimag(mds[m]->pole[k].s) * unit,
                              m ? 11 : 13);
    guide_zeta(ax, &v, &pl);
    guide_wn(s, ax, &v, wn_max * 1.15, &pl);
    add_poles(ax, &s->modal, unit, "vehicle", STV_BLACK, 11);
    if (mds[1]) {
        char lab[96];
        snprintf(lab, sizeof lab, "with absorber (μ = %g)", s->cfg.absorber.mass_ratio);
        add_poles(ax, mds[1], unit, lab, STV_ABSORBER, 9);
    }
    /* Each pole pair labelled once, just below its marker: the vehicle's in
     * the upper half, the absorber model's in the lower, so the two sets,
     * whose poles sit close together, never share a neighbourhood. */
    label_poles(s, ax, &s->modal, 1, STV_BLACK, &v, &pl);
    if (mds[1]) label_poles(s, ax, mds[1], 0, STV_ABSORBER, &v, &pl);
    if (s->modal.flags & STV_MODAL_UNSTABLE)
        stv__fig_note(ax, 0.99, 0.98, STV_ALIGN_RIGHT, STV_ALIGN_TOP,
                      "unstable: a pole with Re s > 0");

    stv__csv_text(c->csv, 0, "model (0 vehicle; 1 with absorber) [-]");
    stv__csv_text(c->csv, 1, "pole index [-]");
    stv__csv_text(c->csv, 2, hz ? "Re s/2π [Hz]" : "Re s [rad/s]");
    stv__csv_text(c->csv, 3, hz ? "Im s/2π [Hz]" : "Im s [rad/s]");
    stv__csv_text(c->csv, 4, hz ? "natural frequency [Hz]" : "natural frequency [rad/s]");
    stv__csv_text(c->csv, 5, "damping ratio [-]");
    stv__csv_end(c->csv);
    for (int m = 0; m < 2; m++)
        for (int k = 0; mds[m] && k < mds[m]->npoles; k++) {
            const stv_pole *p = &mds[m]->pole[k];
            stv__csv_num(c->csv, 0, m);
            stv__csv_num(c->csv, 1, k + 1);
            stv__csv_num(c->csv, 2, creal(p->s) * unit);
            stv__csv_num(c->csv, 3, cimag(p->s) * unit);
            stv__csv_num(c->csv, 4, p->wn * unit);
            stv__csv_num(c->csv, 5, p->zeta);
            stv__csv_end(c->csv);
        }
    return 0;
}

/* ------------------------------------------------------------ modes */

static void fmt_complex(char *buf, size_t size, double complex z)
{
    char re[48], im[48];
    stv__fmt_sig(re, sizeof re, creal(z), 4);
    stv__fmt_sig(im, sizeof im, fabs(cimag(z)), 4);
    if (cimag(z) == 0)
        snprintf(buf, size, "%s", re);
    else
        snprintf(buf, size, "%s %s %si", re, cimag(z) < 0 ? "−" : "+", im);
}

int stv__fig_mode(stv__figctx *c)
{
    static const char *const comp[4] = {"y", "θ", "dy/dt", "dθ/dt"};
    const stv_study *s = c->s;
    const stv_modal *md = &s->modal;
    const int k = c->e->number - 7;
    if (k >= md->npoles) {
        char why[96];
        snprintf(why, sizeof why, "no such mode: the system has %d poles", md->npoles);
        return stv__fig_empty(c, why);
    }
    const stv_pole *p = &md->pole[k];
    int rc = stv__fig_new(c, 1, 1);
    if (rc) return rc;
    char sv[128], w[32], title[256], pole[32];
    /* The pole in the [frequency] unit: s/2π in Hz. */
    fmt_complex(sv, sizeof sv, p->s * stv__freq_scale(s));
    snprintf(pole, sizeof pole, "s_%d%s", k + 1, s->cfg.frequency.unit == STV_UNIT_HZ ? "/2π" : "");
    stv__fmt_value(w, sizeof w, p->wn * stv__freq_scale(s));
    if (cimag(p->s) != 0) {
        char z[32];
        stv__fmt_sig(z, sizeof z, p->zeta, 3);
        snprintf(title, sizeof title, "pole %s = %s %s:  %s = %s %s,  ζ = %s", pole, sv,
                 stv__freq_unit(s), s->cfg.frequency.unit == STV_UNIT_HZ ? "f_n" : "ω_n", w,
                 stv__freq_unit(s), z);
    } else
        snprintf(title, sizeof title, "pole %s = %s %s: %s", pole, sv, stv__freq_unit(s),
                 creal(p->s) == 0 ? "zero pole, a rigid-body mode (no oscillation)"
                                  : "real, no such mode (over-damped)");
    const int ncomp = 2 * md->n < 4 ? 2 * md->n : 4;
    /* What kind of pole, in the x label: a box in the plot hides bars. */
    char xlabel[192];
    if (cimag(p->s) == 0) {
        snprintf(xlabel, sizeof xlabel, "eigenvector component   (of a non-oscillating pole)");
    } else if (!isfinite(creal(p->shape))) {
        snprintf(xlabel, sizeof xlabel, "eigenvector component   (pure bounce: r_θ = 0)");
    } else {
        char r[112]; /* fmt_complex: two numbers, a sign and "i" */
        /* The shape of a lightly damped mode is real to a few digits; show the
         * imaginary part only when it matters. */
        if (fabs(cimag(p->shape)) > 1e-3 * cabs(p->shape))
            fmt_complex(r, sizeof r, p->shape);
        else
            stv__fmt_sig(r, sizeof r, creal(p->shape), 4);
        snprintf(xlabel, sizeof xlabel, "eigenvector component   (mode shape r_y/r_θ = %s m/rad)",
                 r);
    }
    stv_axes *ax = stv_fig_axes(
        c->fig, 0, 0,
        &(stv_axes_desc){.title = title,
                         .x = {.label = xlabel,
                               .tick_labels = comp,
                               .n_tick_labels = (size_t)ncomp,
                               .no_grid = 1},
                         .y = {.label = "component [-] (largest |Re|+|Im| = 1)", .include_zero = 1},
                         .legend = STV_LEGEND_BEST});
    double re[4], im[4], ab[4];
    for (int i = 0; i < ncomp; i++) {
        re[i] = creal(md->v[k][i]);
        im[i] = cimag(md->v[k][i]);
        ab[i] = cabs(md->v[k][i]);
    }
    stv_fig_bars(ax, re, (size_t)ncomp, &(stv_bar_desc){.label = "real", .color = STV_PURPLE});
    stv_fig_bars(ax, im, (size_t)ncomp, &(stv_bar_desc){.label = "imaginary", .color = STV_ORANGE});
    stv_fig_bars(ax, ab, (size_t)ncomp, &(stv_bar_desc){.label = "absolute", .color = STV_GRAY});

    stv__csv_text(c->csv, 0, "component (1 y; 2 θ; 3 dy/dt; 4 dθ/dt) [-]");
    stv__csv_text(c->csv, 1, "real part [-]");
    stv__csv_text(c->csv, 2, "imaginary part [-]");
    stv__csv_text(c->csv, 3, "absolute value [-]");
    stv__csv_end(c->csv);
    for (int i = 0; i < ncomp; i++) {
        stv__csv_num(c->csv, 0, i + 1);
        stv__csv_num(c->csv, 1, re[i]);
        stv__csv_num(c->csv, 2, im[i]);
        stv__csv_num(c->csv, 3, ab[i]);
        stv__csv_end(c->csv);
    }
    return 0;
}
