/* figures_background.c: the background figures: spring and damper characteristics (1, 2), absorber
 * resonance (3), the half-vehicle schematic (4). */
#include "study/figures_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stv/absorber.h"

enum { NCHAR = 201 };

/* A positive rate to draw the illustrative curves with: the vehicle's own,
 * or 1 (said in the title) when it is zero. */
static double usable_rate(double v, int *substituted)
{
    *substituted = !(v > 0);
    return v > 0 ? v : 1.0;
}

/* Three characteristics sharing x, all meeting the linear one at both ends
 * of the range, so only their shape differs. */
static int three_curves(stv__figctx *c, const char *title, const char *xlabel, const char *ylabel,
                        const double *x, double *const y[3], const char *const names[3],
                        const char *const csv_x, const char *const csv_y[3])
{
    stv_axes *ax = stv_fig_axes(c->fig, 0, 0,
                                &(stv_axes_desc){.title = title,
                                                 .x = {.label = xlabel},
                                                 .y = {.label = ylabel},
                                                 .legend = STV_LEGEND_UPPER_LEFT});
    static const stv_color col[3] = {STV_RGB(0x333333), STV_RGB(0xff7f0e), STV_RGB(0x9467bd)};
    static const stv_dash dash[3] = {STV_DASH_DASHED, STV_DASH_SOLID, STV_DASH_SOLID};
    for (int k = 0; k < 3; k++)
        stv_fig_line(
            ax, x, y[k], NCHAR,
            &(stv_line_desc){.label = names[k], .color = col[k], .dash = dash[k], .width = 2.0f});
    stv_fig_hline(ax, 0, &(stv_line_desc){.color = STV_RGB(0x888888), .width = 0.8f});
    stv_fig_vline(ax, 0, &(stv_line_desc){.color = STV_RGB(0x888888), .width = 0.8f});
    stv__csv_text(c->csv, 0, csv_x);
    for (int k = 0; k < 3; k++) stv__csv_text(c->csv, 1 + k, csv_y[k]);
    stv__csv_end(c->csv);
    for (int i = 0; i < NCHAR; i++) {
        stv__csv_num(c->csv, 0, x[i]);
        for (int k = 0; k < 3; k++) stv__csv_num(c->csv, 1 + k, y[k][i]);
        stv__csv_end(c->csv);
    }
    return 0;
}

int stv__fig_springs(stv__figctx *c)
{
    int sub;
    const double k = usable_rate(c->s->cfg.vehicle.front_stiffness, &sub), d = 0.1;
    int rc = stv__fig_new(c, 1, 1);
    if (rc) return rc;
    double x[NCHAR], lin[NCHAR], pro[NCHAR], reg[NCHAR];
    for (int i = 0; i < NCHAR; i++) {
        x[i] = d * (2.0 * i / (NCHAR - 1) - 1);
        double u2 = (x[i] / d) * (x[i] / d);
        lin[i] = k * x[i];
        pro[i] = k * x[i] * (0.5 + 0.5 * u2); /* rate 0.5 k -> 2 k */
        reg[i] = k * x[i] * (1.4 - 0.4 * u2); /* rate 1.4 k -> 0.2 k */
    }
    char title[160], kv[32];
    stv__fmt_value(kv, sizeof kv, k);
    snprintf(title, sizeof title,
             "illustrative characteristics around the front spring rate k_F = %s N/m%s", kv,
             sub ? " (k_F = 0: drawn for 1 N/m)" : "");
    static const char *const names[3] = {"linear: constant rate k_F",
                                         "progressive: rate rises with deflection",
                                         "regressive: rate falls with deflection"};
    static const char *const csv_y[3] = {"linear force [N]", "progressive force [N]",
                                         "regressive force [N]"};
    double *y[3] = {lin, pro, reg};
    return three_curves(c, title, "spring deflection x [m] (illustrative range)",
                        "spring force F [N]", x, y, names, "deflection [m]", csv_y);
}

int stv__fig_dampers(stv__figctx *c)
{
    int sub;
    const double cf = usable_rate(c->s->cfg.vehicle.front_damping, &sub), vmax = 0.5, soft = 0.5;
    int rc = stv__fig_new(c, 1, 1);
    if (rc) return rc;
    double v[NCHAR], lin[NCHAR], pro[NCHAR], reg[NCHAR];
    for (int i = 0; i < NCHAR; i++) {
        v[i] = vmax * (2.0 * i / (NCHAR - 1) - 1);
        /* Compression (v < 0) softer than extension, as road dampers are. */
        double cc = v[i] < 0 ? soft * cf : cf, u = fabs(v[i]) / vmax;
        lin[i] = cc * v[i];
        pro[i] = cc * v[i] * (0.4 + 0.6 * u);
        reg[i] = cc * v[i] * (1.6 - 0.6 * u);
    }
    char title[200], cv[32];
    stv__fmt_value(cv, sizeof cv, cf);
    snprintf(title, sizeof title,
             "illustrative, around c_F = %s N s/m%s; compression %g × as stiff as extension", cv,
             sub ? " (c_F = 0: drawn for 1 N s/m)" : "", soft);
    static const char *const names[3] = {"linear: constant coefficient",
                                         "progressive: coefficient rises with speed",
                                         "regressive: coefficient falls with speed"};
    static const char *const csv_y[3] = {"linear force [N]", "progressive force [N]",
                                         "regressive force [N]"};
    double *y[3] = {lin, pro, reg};
    return three_curves(c, title, "damper velocity v [m/s]   (compression < 0 < extension)",
                        "damper force F [N]", v, y, names, "velocity [m/s]", csv_y);
}

int stv__fig_absorber_resonance(stv__figctx *c)
{
    enum { NG = 1601, NCURVES = 6 };
    double mu = c->s->cfg.absorber.mass_ratio;
    const int sub = !(mu > 0);
    if (sub) mu = 0.1;
    double fopt, zopt;
    stv_den_hartog_optimum(mu, &fopt, &zopt);
    const double peak = stv_den_hartog_peak(mu);
    int rc = stv__fig_new(c, 1, 1);
    if (rc) return rc;

    double *g = malloc((size_t)NG * (NCURVES + 1) * sizeof *g);
    if (!g) return stv_error_set(c->err, STV_ERR_NOMEM, "out of memory");
    double *amp[NCURVES];
    for (int k = 0; k < NCURVES; k++) amp[k] = g + (size_t)NG * (k + 1);
    for (int i = 0; i < NG; i++) g[i] = 2.0 * i / (NG - 1);
    /* no absorber; undamped absorber tuned to the primary (the thesis's);
     * Den Hartog tuning f = 1/(1+μ) with ζ = 0.05, the optimum, 0.4, locked. */
    struct {
        double mu, f, zeta;
    } cv[NCURVES] = {
        {0, 1, 0},        {mu, 1, 0},      {mu, fopt, 0.05},
        {mu, fopt, zopt}, {mu, fopt, 0.4}, {mu, fopt, INFINITY},
    };
    for (int k = 0; k < NCURVES; k++) stv_tmd_curve(cv[k].mu, cv[k].f, cv[k].zeta, g, NG, amp[k]);

    char title[200], names[NCURVES][96];
    snprintf(title, sizeof title,
             "single-mass primary, mass ratio μ = %g%s; dampers tuned to f = 1/(1+μ) = %.3f", mu,
             sub ? " (none configured: shown for 0.1)" : "", fopt);
    snprintf(names[0], sizeof names[0], "no absorber");
    snprintf(names[1], sizeof names[1], "undamped absorber f = 1 (thesis)");
    snprintf(names[2], sizeof names[2], "damper ζ = 0.05");
    snprintf(names[3], sizeof names[3], "damper ζ = %.3f (Den Hartog optimum)", zopt);
    snprintf(names[4], sizeof names[4], "damper ζ = 0.4");
    snprintf(names[5], sizeof names[5], "damper ζ → ∞ (locked)");
    stv_axes *ax = stv_fig_axes(
        c->fig, 0, 0,
        &(stv_axes_desc){
            .title = title,
            .x = {.label = "frequency ratio g = ω/ω_p [-]", .fixed = 1, .min = 0, .max = 2},
            .y = {.label = "primary amplitude ratio |X/x_{st}| [-]",
                  .scale = STV_SCALE_LOG,
                  .fixed = 1,
                  .min = 0.005,
                  .max = 100},
            /* Below the curves' flat start: the one region they leave free. */
            .legend = STV_LEGEND_LOWER_LEFT});
    for (int k = 0; k < NCURVES; k++) {
        stv_color col = k == 0   ? STV_RGB(0x333333)
                        : k == 1 ? STV_ABSORBER
                                 : stv_palette_color(STV_PALETTE_VIRIDIS, k - 2, NCURVES - 2);
        stv_fig_line(ax, g, amp[k], NG,
                     &(stv_line_desc){.label = names[k],
                                      .color = col,
                                      .dash = k == 0 ? STV_DASH_DASHED : STV_DASH_SOLID,
                                      .width = k == 3 ? 2.8f : 1.6f,
                                      .z = k == 3 ? 2 : 1});
    }
    /* The fixed points every damping ratio passes through, at equal height
     * for the optimum tuning. */
    const double r = sqrt(mu / (2 + mu));
    double gp[2] = {sqrt((1 - r) / (1 + mu)), sqrt((1 + r) / (1 + mu))}, hp[2] = {peak, peak};
    char hl[96];
    snprintf(hl, sizeof hl, "fixed points: equal peaks √(1+2/μ) = %.3g", peak);
    stv_fig_scatter(
        ax, gp, hp, 2,
        &(stv_scatter_desc){.label = hl, .color = STV_BLACK, .size = 8, .hollow = 1, .z = 3});

    stv__csv_text(c->csv, 0, "frequency ratio g [-]");
    static const char *const csv_names[NCURVES] = {
        "no absorber |X/x_st| [-]",        "undamped absorber f = 1 |X/x_st| [-]",
        "damper zeta = 0.05 |X/x_st| [-]", "damper Den Hartog optimum |X/x_st| [-]",
        "damper zeta = 0.4 |X/x_st| [-]",  "damper locked |X/x_st| [-]"};
    for (int k = 0; k < NCURVES; k++) stv__csv_text(c->csv, 1 + k, csv_names[k]);
    stv__csv_end(c->csv);
    for (int i = 0; i < NG; i++) {
        stv__csv_num(c->csv, 0, g[i]);
        for (int k = 0; k < NCURVES; k++) stv__csv_num(c->csv, 1 + k, amp[k][i]);
        stv__csv_end(c->csv);
    }
    free(g);
    return 0;
}

/* ------------------------------------------------------------ schematic */

/* Rounded rectangle as a polygon (stv_fig_rect has square corners). */
static void rounded_rect(stv_axes *ax, double x0, double y0, double x1, double y1, double r,
                         const stv_shape_desc *d)
{
    enum { ARC = 8 };
    double xs[4 * (ARC + 1)], ys[4 * (ARC + 1)];
    const double cx[4] = {x1 - r, x0 + r, x0 + r, x1 - r}, cy[4] = {y1 - r, y1 - r, y0 + r, y0 + r};
    int n = 0;
    for (int q = 0; q < 4; q++)
        for (int i = 0; i <= ARC; i++) {
            double a = (q * 90.0 + 90.0 * i / ARC) * M_PI / 180;
            xs[n] = cx[q] + r * cos(a);
            ys[n++] = cy[q] + r * sin(a);
        }
    stv_fig_polygon(ax, xs, ys, (size_t)n, d);
}

/* The centre-of-gravity symbol: a circle with two opposite quarters black. */
static void cg_symbol(stv_axes *ax, double x, double y, double r)
{
    stv_fig_circle(ax, x, y, r, &(stv_shape_desc){.fill = STV_WHITE, .width = 1.2f, .z = 3});
    for (int q = 0; q < 2; q++) {
        double xs[12], ys[12];
        xs[0] = x;
        ys[0] = y;
        for (int i = 0; i <= 10; i++) {
            double a = (q * 180.0 + 9.0 * i) * M_PI / 180;
            xs[i + 1] = x + r * cos(a);
            ys[i + 1] = y + r * sin(a);
        }
        stv_fig_polygon(ax, xs, ys, 12, &(stv_shape_desc){.fill = STV_BLACK, .width = -1, .z = 4});
    }
}

/* A spring (left) and damper (right) from the ground to the body at x. */
static void suspension_unit(stv_axes *ax, double x, double top, const char *k, const char *cdamp)
{
    const double dx = 0.05;
    stv_fig_ground(ax, x - 0.11, x + 0.11, 0, &(stv_shape_desc){.width = 1.2f});
    stv_fig_spring(ax, x - dx, 0, x - dx, top,
                   &(stv_shape_desc){.coils = 6, .size = 11, .width = 1.5f});
    stv_fig_damper(ax, x + dx, 0, x + dx, top, &(stv_shape_desc){.size = 11, .width = 1.5f});
    stv_fig_text(ax, x - dx - 0.045, top * 0.5, k,
                 &(stv_text_desc){.halign = STV_ALIGN_RIGHT, .size = 11});
    stv_fig_text(ax, x + dx + 0.045, top * 0.5, cdamp,
                 &(stv_text_desc){.halign = STV_ALIGN_LEFT, .size = 11});
}

int stv__fig_schematic(stv__figctx *c)
{
    const stv_study *s = c->s;
    const stv_vehicle *v = &s->cfg.vehicle;
    int rc = stv__fig_new(c, 1, 1);
    if (rc) return rc;
    /* Drawn in units of the wheelbase, CG at x = 0, front to the right. */
    const double L = v->cg_to_front + v->cg_to_rear;
    const double xf = v->cg_to_front / L, xr = -v->cg_to_rear / L;
    const double bot = 0.42, top = 0.70, ycg = 0.56;
    const double X0 = xr - 0.22, X1 = xf + 0.95, Y0 = -0.3, Y1 = 1.0;
    stv_axes *ax = stv_fig_axes(
        c->fig, 0, 0,
        &(stv_axes_desc){
            .title =
                "half-vehicle (side view): rigid sprung mass on front and rear spring-damper units",
            .frameless = 1,
            .equal_aspect = 1,
            .x = {.fixed = 1, .min = X0, .max = X1},
            .y = {.fixed = 1, .min = Y0, .max = Y1}});

    rounded_rect(
        ax, xr - 0.12, bot, xf + 0.12, top, 0.05,
        &(stv_shape_desc){.fill = STV_RGB(0xdce4ee), .color = STV_RGB(0x34495e), .width = 1.8f});
    suspension_unit(ax, xf, bot, "k_F", "c_F");
    suspension_unit(ax, xr, bot, "k_R", "c_R");
    cg_symbol(ax, 0, ycg, 0.03);
    stv_fig_text(ax, -0.045, ycg - 0.045, "CG",
                 &(stv_text_desc){.halign = STV_ALIGN_RIGHT, .size = 10});

    /* Coordinates: y up at the CG, θ clockwise here (front on the right, so
     * nose-down is clockwise), the ISO 8855 sign. */
    stv_fig_arrow(ax, 0, ycg + 0.035, 0, Y1 - 0.08, &(stv_shape_desc){.width = 1.8f, .head = 10});
    stv_fig_text(ax, 0.025, Y1 - 0.1, "y (up)", &(stv_text_desc){.size = 12});
    stv_fig_arc_arrow(ax, 0, ycg, 0.1, 60, -60, &(stv_shape_desc){.width = 1.8f, .head = 9});
    stv_fig_text(ax, 0.115, ycg, "θ (nose-down +)", &(stv_text_desc){.size = 12});

    /* Driving direction above the front. */
    stv_fig_arrow(ax, xf - 0.12, top + 0.09, xf + 0.12, top + 0.09,
                  &(stv_shape_desc){.width = 1.5f});
    stv_fig_text(ax, xf - 0.14, top + 0.09, "front",
                 &(stv_text_desc){.halign = STV_ALIGN_RIGHT, .size = 11});

    /* Dimensions a and b below the ground, from the CG to the units. */
    const double yd = -0.16;
    const stv_shape_desc ext = {.color = STV_RGB(0x888888), .width = 0.8f, .dash = STV_DASH_DASHED};
    stv_fig_segment(ax, 0, ycg - 0.035, 0, yd - 0.04, &ext);
    stv_fig_segment(ax, xf, bot, xf, yd - 0.04, &ext);
    stv_fig_segment(ax, xr, bot, xr, yd - 0.04, &ext);
    stv_fig_arrow(ax, 0, yd, xf, yd, &(stv_shape_desc){.heads = 2, .width = 1.2f});
    stv_fig_arrow(ax, xr, yd, 0, yd, &(stv_shape_desc){.heads = 2, .width = 1.2f});
    char buf[160]; /* the absorber line: three numbers of up to 31 bytes and their units */
    snprintf(buf, sizeof buf, "a = %.3f m", v->cg_to_front);
    stv_fig_text(
        ax, xf / 2, yd + 0.015, buf,
        &(stv_text_desc){.halign = STV_ALIGN_CENTER, .valign = STV_ALIGN_BOTTOM, .size = 11});
    snprintf(buf, sizeof buf, "b = %.3f m", v->cg_to_rear);
    stv_fig_text(
        ax, xr / 2, yd + 0.015, buf,
        &(stv_text_desc){.halign = STV_ALIGN_CENTER, .valign = STV_ALIGN_BOTTOM, .size = 11});

    /* The values, as a small table right of the drawing. */
    char val[8][96], num[32];
    struct {
        const char *sym, *unit;
        double x;
    } rows[8] = {
        {"m", "kg", v->mass},
        {"I", "kg m^2", v->pitch_inertia},
        {"a", "m", v->cg_to_front},
        {"b", "m", v->cg_to_rear},
        {"k_F", "N/m", v->front_stiffness},
        {"k_R", "N/m", v->rear_stiffness},
        {"c_F", "N s/m", v->front_damping},
        {"c_R", "N s/m", v->rear_damping},
    };
    const double tx = xf + 0.32, ty = top + 0.2, dy = 0.085;
    stv_fig_text(ax, tx, ty, "parameters",
                 &(stv_text_desc){.size = 11, .valign = STV_ALIGN_BOTTOM});
    for (int i = 0; i < 8; i++) {
        snprintf(num, sizeof num, "%.6g", rows[i].x);
        snprintf(val[i], sizeof val[i], "%s = %s %s", rows[i].sym, num, rows[i].unit);
        stv_fig_text(ax, tx, ty - dy * (i + 0.7), val[i], &(stv_text_desc){.size = 10});
    }
    snprintf(buf, sizeof buf, "force F_0 sin ωt at the CG, F_0 = %g N", s->cfg.excitation.force);
    stv_fig_text(ax, tx, ty - dy * 8.9, buf,
                 &(stv_text_desc){.size = 9, .color = STV_RGB(0x555555)});
    if (stv_model_absorber_dof(&s->model_abs) >= 0) {
        char m[32], k[32], cA[32], e[32];
        stv__fmt_sig(m, sizeof m, s->absorber.mass, 4);
        stv__fmt_sig(k, sizeof k, s->absorber.stiffness, 4);
        stv__fmt_sig(cA, sizeof cA, s->absorber.damping, 4);
        stv__fmt_sig(e, sizeof e, s->absorber.position, 3);
        snprintf(buf, sizeof buf, "absorber (not drawn): m_A = %s kg,", m);
        stv_fig_text(ax, tx, ty - dy * 9.7, buf,
                     &(stv_text_desc){.size = 9, .color = STV_RGB(0x555555)});
        snprintf(buf, sizeof buf, "k_A = %s N/m, c_A = %s N s/m, e = %s m", k, cA, e);
        stv_fig_text(ax, tx, ty - dy * 10.5, buf,
                     &(stv_text_desc){.size = 9, .color = STV_RGB(0x555555)});
    }

    static const char *const csv_head[8] = {"m [kg]",      "I [kg m^2]", "a [m]",
                                            "b [m]",       "k_F [N/m]",  "k_R [N/m]",
                                            "c_F [N s/m]", "c_R [N s/m]"};
    for (int i = 0; i < 8; i++) stv__csv_text(c->csv, i, csv_head[i]);
    stv__csv_end(c->csv);
    for (int i = 0; i < 8; i++) stv__csv_num(c->csv, i, rows[i].x);
    stv__csv_end(c->csv);
    return 0;
}
