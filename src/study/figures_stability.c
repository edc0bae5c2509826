/* figures_stability.c: figures 50-53, out-of-plane stability (beyond the thesis): eigenvalues
 * against speed with the self-stable range, the root locus coloured by speed, and the weave and
 * capsize speeds against trail and steer-axis tilt. */
#include "study/figures_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

static const char *missing(const stv_study *s)
{
    return s->stab.run ? NULL
                       : "no [stability] section in the study file: out-of-plane stability not run";
}

/* One colour per mode, fixed, so the four figures read alike. */
static stv_color mode_color(stv_lateral_mode m)
{
    return m == STV_MODE_WEAVE ? STV_BLUE : m == STV_MODE_CAPSIZE ? STV_RED : STV_GREEN;
}

static const char *track_csv_name(int k)
{
    static const char *names[STV_STABILITY_TRACKS] = {"weave 1", "weave 2", "capsize", "castering"};
    return names[k];
}

/* "4.292 m/s" or "none in 0 .. 10 m/s". */
static void speed_text(char *buf, size_t n, double v, double vmax)
{
    if (isfinite(v)) {
        char num[32];
        stv__fmt_value(num, sizeof num, v);
        snprintf(buf, n, "%s m/s", num);
    } else {
        char top[32];
        stv__fmt_value(top, sizeof top, vmax);
        snprintf(buf, n, "none in 0–%s m/s", top);
    }
}

/* Figure 50: real (solid) and imaginary (dashed) parts against speed, as in
 * the benchmark's Fig. 3; the self-stable range shaded. */
int stv__fig_stability_speed(stv__figctx *c)
{
    const stv_study *s = c->s;
    if (missing(s)) return stv__fig_empty(c, missing(s));
    const stv_stability *st = &s->stab.st;
    const int n = st->points;
    const double vmax = st->speed[n - 1];
    double *re[STV_STABILITY_TRACKS], *im = malloc((size_t)n * sizeof(double));
    int ok = im != NULL;
    for (int k = 0; k < STV_STABILITY_TRACKS; k++) {
        re[k] = malloc((size_t)n * sizeof(double));
        ok = ok && re[k];
    }
    int rc = ok ? stv__fig_new(c, 1, 1)
                : stv_error_set(c->err, STV_ERR_NOMEM, "out of memory for figure 50");
    /* The y range holds weave and capsize; castering (fast, strongly damped)
     * may leave it below, as in the paper's figure. */
    double lim = 1;
    for (int i = 0; !rc && i < n; i++) {
        im[i] = fabs(cimag(st->ev[0][i]));
        for (int k = 0; k < STV_STABILITY_TRACKS; k++) {
            re[k][i] = creal(st->ev[k][i]);
            if (k < 3) lim = fmax(lim, fmax(fabs(re[k][i]), fabs(cimag(st->ev[k][i]))));
        }
    }
    lim *= 1.1;
    stv_axes *ax =
        rc ? NULL
           : stv_fig_axes(
                 c->fig, 0, 0,
                 &(stv_axes_desc){
                     .title = "Eigenvalues of the Whipple model against speed",
                     .x = {.label = "speed v [m/s]", .fixed = 1, .min = 0, .max = vmax},
                     .y = {.label = "Re λ, Im λ [1/s]", .fixed = 1, .min = -lim, .max = lim},
                     .legend = STV_LEGEND_OUTSIDE_RIGHT});
    if (ax && st->stable) {
        double xs[2] = {st->stable_lo, st->stable_hi}, lo[2] = {-lim, -lim}, hi[2] = {lim, lim};
        char lab[96], a[32], b[32];
        stv__fmt_value(a, sizeof a, st->stable_lo);
        stv__fmt_value(b, sizeof b, st->stable_hi);
        snprintf(lab, sizeof lab, "self-stable %s–%s%s m/s", a, st->stable_open ? "> " : "", b);
        stv_fig_fill(ax, xs, lo, hi, 2,
                     &(stv_fill_desc){.label = lab, .color = STV_GREEN, .alpha = 0.15f});
    }
    if (ax) {
        stv_fig_hline(ax, 0, &(stv_line_desc){.color = STV_GRAY, .width = 0.8f});
        for (int k = 0; k < STV_STABILITY_TRACKS; k++) {
            stv_lateral_mode m = stv_stability_track_mode(k);
            char lab[48];
            snprintf(lab, sizeof lab, "%s, Re λ", stv_stability_mode_name(m));
            stv_fig_line(ax, st->speed, re[k], (size_t)n,
                         &(stv_line_desc){
                             .label = k == 1 ? NULL : lab, .color = mode_color(m), .width = 2.0f});
        }
        stv_fig_line(ax, st->speed, im, (size_t)n,
                     &(stv_line_desc){.label = "weave, |Im λ|",
                                      .color = mode_color(STV_MODE_WEAVE),
                                      .dash = STV_DASH_DASHED,
                                      .width = 1.5f});
        const double marks[2] = {st->weave_speed, st->capsize_speed};
        const char *names[2] = {"v_w", "v_c"};
        for (int j = 0; j < 2; j++) {
            if (!isfinite(marks[j])) continue;
            stv_fig_vline(ax, marks[j],
                          &(stv_line_desc){
                              .color = STV_RGB(0x555555), .width = 0.9f, .dash = STV_DASH_DOTTED});
            char t[48], v[32];
            stv__fmt_value(v, sizeof v, marks[j]);
            snprintf(t, sizeof t, "%s = %s m/s", names[j], v);
            /* v_w left of its line and v_c right of its own, where there is
             * room (v_w < v_c), else one above the other: close speeds must
             * not stack their boxes. */
            const int left =
                j == 0 && isfinite(marks[1]) && marks[0] < marks[1] && marks[0] > 0.25 * vmax;
            const int low = j == 1 && isfinite(marks[0]) && !(marks[0] > 0.25 * vmax);
            stv_fig_text(ax, marks[j], lim * (low ? 0.78 : 0.95), t,
                         &(stv_text_desc){.size = 8.0f,
                                          .halign = left ? STV_ALIGN_RIGHT : STV_ALIGN_LEFT,
                                          .valign = STV_ALIGN_TOP,
                                          .box = 1});
        }
        char wv[64], cv[64], key[200];
        speed_text(wv, sizeof wv, st->weave_speed, vmax);
        speed_text(cv, sizeof cv, st->capsize_speed, vmax);
        snprintf(key, sizeof key, "v_w %s, v_c %s%s; rigid tyres: no wobble", wv, cv,
                 st->stable ? "" : ", no self-stable speed");
        stv__fig_key(c, key);
    }
    /* CSV: speed, then Re and Im of each track. */
    stv__csv_text(c->csv, 0, "speed [m/s]");
    for (int k = 0; k < STV_STABILITY_TRACKS; k++) {
        char h[64];
        snprintf(h, sizeof h, "%s Re [1/s]", track_csv_name(k));
        stv__csv_text(c->csv, 1, h);
        snprintf(h, sizeof h, "%s Im [1/s]", track_csv_name(k));
        stv__csv_text(c->csv, 1, h);
    }
    stv__csv_end(c->csv);
    for (int i = 0; !rc && i < n; i++) {
        stv__csv_num(c->csv, 0, st->speed[i]);
        for (int k = 0; k < STV_STABILITY_TRACKS; k++) {
            stv__csv_num(c->csv, 1, creal(st->ev[k][i]));
            stv__csv_num(c->csv, 1, cimag(st->ev[k][i]));
        }
        stv__csv_end(c->csv);
    }
    free(im);
    for (int k = 0; k < STV_STABILITY_TRACKS; k++) free(re[k]);
    return rc;
}

/* Figure 51: the four tracks in the complex plane, one colour per band of
 * speed (viridis, slow dark to fast light). */
int stv__fig_stability_locus(stv__figctx *c)
{
    enum { BANDS = 10 };
    const stv_study *s = c->s;
    if (missing(s)) return stv__fig_empty(c, missing(s));
    const stv_stability *st = &s->stab.st;
    const int n = st->points;
    const double vmax = st->speed[n - 1];
    int rc = stv__fig_new(c, 1, 1);
    if (rc) return rc;
    char title[96], vm[32];
    stv__fmt_value(vm, sizeof vm, vmax);
    snprintf(title, sizeof title, "Root locus, speed 0 to %s m/s", vm);
    /* Fixed limits (the data's, 5 % wider, as the layout would choose), so
     * the mode names can be placed off the tracks' start markers. */
    double x0 = 0, x1 = 0, y0 = 0, y1 = 0;
    for (int k = 0; k < STV_STABILITY_TRACKS; k++)
        for (int i = 0; i < n; i++)
            if (isfinite(creal(st->ev[k][i])) && isfinite(cimag(st->ev[k][i]))) {
                x0 = fmin(x0, creal(st->ev[k][i])), x1 = fmax(x1, creal(st->ev[k][i]));
                y0 = fmin(y0, cimag(st->ev[k][i])), y1 = fmax(y1, cimag(st->ev[k][i]));
            }
    stv_auto_limits(&x0, &x1, 0.08, 0);
    stv_auto_limits(&y0, &y1, 0.12, 0);
    stv_axes *ax = stv_fig_axes(
        c->fig, 0, 0,
        &(stv_axes_desc){.title = title,
                         .x = {.label = "Re λ [1/s]", .fixed = 1, .min = x0, .max = x1},
                         .y = {.label = "Im λ [1/s]", .fixed = 1, .min = y0, .max = y1},
                         .legend = STV_LEGEND_OUTSIDE_RIGHT,
                         .legend_title = "speed [m/s]"});
    /* The plot takes about 0.77 of the width (legend right) and 0.72 of the height. */
    stv__placer pl;
    stv__placer_init(&pl, c, x0, x1, y0, y1, 0.77, 0.72);
    for (int k = 0; k < STV_STABILITY_TRACKS; k++)
        stv__placer_block(&pl, creal(st->ev[k][0]), cimag(st->ev[k][0]), 9);
    double *x = malloc((size_t)n * sizeof(double)), *y = malloc((size_t)n * sizeof(double));
    if (!x || !y) rc = stv_error_set(c->err, STV_ERR_NOMEM, "out of memory for figure 51");
    stv_fig_vline(ax, 0, &(stv_line_desc){.color = STV_GRAY, .width = 0.8f});
    stv_fig_hline(ax, 0, &(stv_line_desc){.color = STV_GRAY, .width = 0.8f});
    for (int b = 0; !rc && b < BANDS; b++) {
        /* Band b covers grid points i0..i1, sharing its ends with the
         * neighbours so each track stays one unbroken curve. */
        int i0 = (int)((long long)(n - 1) * b / BANDS),
            i1 = (int)((long long)(n - 1) * (b + 1) / BANDS);
        char lab[72], lo[32], hi[32]; /* "lo–hi": two numbers and a 3-byte dash */
        stv__fmt_value(lo, sizeof lo, st->speed[i0]);
        stv__fmt_value(hi, sizeof hi, st->speed[i1]);
        snprintf(lab, sizeof lab, "%s–%s", lo, hi);
        stv_color col = stv_palette_color(STV_PALETTE_VIRIDIS, b, BANDS);
        for (int k = 0; k < STV_STABILITY_TRACKS; k++) {
            size_t m = 0;
            for (int i = i0; i <= i1; i++, m++)
                x[m] = creal(st->ev[k][i]), y[m] = cimag(st->ev[k][i]);
            stv_fig_line(
                ax, x, y, m,
                &(stv_line_desc){.label = k == 0 ? lab : NULL, .color = col, .width = 2.0f});
        }
    }
    /* The names keep off the tracks and the axes where they can. */
    stv__placer_block_axes(&pl, 0.8);
    for (int k = 0; !rc && k < STV_STABILITY_TRACKS; k++) {
        for (int i = 0; i < n; i++) x[i] = creal(st->ev[k][i]), y[i] = cimag(st->ev[k][i]);
        stv__placer_block_line(&pl, x, y, (size_t)n);
    }
    /* Where each track starts (v = 0), and the name of each mode at the top speed. */
    for (int k = 0; !rc && k < STV_STABILITY_TRACKS; k++) {
        double sx = creal(st->ev[k][0]), sy = cimag(st->ev[k][0]);
        stv_fig_scatter(
            ax, &sx, &sy, 1,
            &(stv_scatter_desc){
                .color = STV_BLACK, .marker = STV_MARKER_CIRCLE, .size = 5, .hollow = 1, .z = 2});
    }
    for (int k = 0; !rc && k < STV_STABILITY_TRACKS; k++) {
        if (k == 1) continue;
        stv__placer_text(&pl, ax, creal(st->ev[k][n - 1]), cimag(st->ev[k][n - 1]),
                         stv_stability_mode_name(stv_stability_track_mode(k)), 8.5f,
                         mode_color(stv_stability_track_mode(k)));
    }
    char key[160];
    snprintf(key, sizeof key, "circles: v = 0 (two ± real pairs); names at %s m/s", vm);
    stv__fig_key(c, key);
    stv__csv_text(c->csv, 0, "speed [m/s]");
    stv__csv_text(c->csv, 1, "track [index]");
    stv__csv_text(c->csv, 1, "mode [name]");
    stv__csv_text(c->csv, 1, "Re [1/s]");
    stv__csv_text(c->csv, 1, "Im [1/s]");
    stv__csv_end(c->csv);
    for (int k = 0; !rc && k < STV_STABILITY_TRACKS; k++)
        for (int i = 0; i < n; i++) {
            stv__csv_num(c->csv, 0, st->speed[i]);
            stv__csv_num(c->csv, 1, k);
            stv__csv_text(c->csv, 1, stv_stability_mode_name(stv_stability_track_mode(k)));
            stv__csv_num(c->csv, 1, creal(st->ev[k][i]));
            stv__csv_num(c->csv, 1, cimag(st->ev[k][i]));
            stv__csv_end(c->csv);
        }
    free(x);
    free(y);
    return rc;
}

/* Figures 52 and 53: weave and capsize speeds against trail (mm on the
 * axis) or steer-axis tilt (degrees), the range between them shaded. */
static int sweep_figure(stv__figctx *c, int which)
{
    const stv_study *s = c->s;
    if (missing(s)) return stv__fig_empty(c, missing(s));
    const stv_stab_sweep *sw = &s->stab.sweep[which];
    const double vmax = s->cfg.stability.speed_max;
    const double scale = which == 0 ? 1000.0 : 180.0 / M_PI;
    const int n = sw->points;
    double x[STV_STAB_SWEEP_POINTS], lo[STV_STAB_SWEEP_POINTS], hi[STV_STAB_SWEEP_POINTS];
    for (int k = 0; k < n; k++) {
        x[k] = sw->x[k] * scale;
        /* Between weave turning stable and capsize turning unstable (or the
         * top of the speed range when capsize stays stable). */
        double top = isfinite(sw->capsize[k]) ? sw->capsize[k] : vmax;
        int any = isfinite(sw->weave[k]) && sw->weave[k] < top;
        lo[k] = any ? sw->weave[k] : NAN;
        hi[k] = any ? top : NAN;
    }
    /* The speed axis ends at the top speed searched only where a speed was
     * not found below it (a gap, or a band up to it); when both speeds are
     * found everywhere, just above the highest, so they are not squeezed
     * into the bottom of the panel (the MT-07's reach 16 of 60 m/s). */
    double ytop = 0;
    int all_found = 1;
    for (int k = 0; k < n; k++) {
        all_found &= isfinite(sw->weave[k]) && isfinite(sw->capsize[k]);
        if (isfinite(sw->weave[k])) ytop = fmax(ytop, sw->weave[k]);
        if (isfinite(sw->capsize[k])) ytop = fmax(ytop, sw->capsize[k]);
    }
    double ymax = vmax;
    stv_ticks t;
    if (all_found && ytop > 0 && 1.1 * ytop < vmax && !stv_ticks_linear(0, 1.1 * ytop, 6, &t) &&
        t.step > 0)
        ymax = fmin(vmax, ceil(1.1 * ytop / t.step) * t.step);
    int rc = stv__fig_new(c, 1, 1);
    if (rc) return rc;
    stv_axes *ax = stv_fig_axes(
        c->fig, 0, 0,
        &(stv_axes_desc){.title = which == 0 ? "Weave and capsize speeds against trail"
                                             : "Weave and capsize speeds against steer-axis tilt",
                         .x = {.label = which == 0 ? "trail c [mm]" : "steer-axis tilt λ [°]",
                               .fixed = 1,
                               .min = x[0],
                               .max = x[n - 1]},
                         .y = {.label = "speed [m/s]", .fixed = 1, .min = 0, .max = ymax},
                         .legend = STV_LEGEND_OUTSIDE_RIGHT});
    stv_fig_fill(ax, x, lo, hi, (size_t)n,
                 &(stv_fill_desc){.label = "self-stable", .color = STV_GREEN, .alpha = 0.15f});
    const double *curve[2] = {sw->weave, sw->capsize};
    static const char *const name[2] = {"weave speed v_w", "capsize speed v_c"};
    for (int j = 0; j < 2; j++)
        stv_fig_line(ax, x, curve[j], (size_t)n,
                     &(stv_line_desc){.label = name[j],
                                      .color = mode_color(j ? STV_MODE_CAPSIZE : STV_MODE_WEAVE),
                                      .width = 2.0f,
                                      .marker = j ? STV_MARKER_SQUARE : STV_MARKER_CIRCLE,
                                      .marker_size = 4});
    const double nominal = x[n / 2];
    stv_fig_vline(ax, nominal,
                  &(stv_line_desc){.label = "nominal",
                                   .color = STV_RGB(0x555555),
                                   .width = 1.0f,
                                   .dash = STV_DASH_DASHED});
    if (!all_found) stv__fig_key(c, "gaps: no crossing below the top speed");
    char h[48];
    snprintf(h, sizeof h, "%s [%s]", sw->key, sw->unit);
    stv__csv_text(c->csv, 0, h);
    stv__csv_text(c->csv, 1, "weave speed [m/s]");
    stv__csv_text(c->csv, 1, "capsize speed [m/s]");
    stv__csv_end(c->csv);
    for (int k = 0; k < n; k++) {
        stv__csv_num(c->csv, 0, sw->x[k]);
        stv__csv_num(c->csv, 1, sw->weave[k]);
        stv__csv_num(c->csv, 1, sw->capsize[k]);
        stv__csv_end(c->csv);
    }
    return 0;
}

int stv__fig_stability_trail(stv__figctx *c)
{
    return sweep_figure(c, 0);
}

int stv__fig_stability_tilt(stv__figctx *c)
{
    return sweep_figure(c, 1);
}
