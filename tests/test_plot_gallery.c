/* test_plot_gallery.c: renders one figure of every kind into
 * $STV_TEST_OUT/gallery/ for a human to look at, and checks each for
 * overlapping labels and that it was written. */
#include <math.h>
#include <sys/stat.h>

#include "check.h"
#include "stv/render.h"

#define PI 3.14159265358979323846
#define N  400

static stv_renderer *R;
static char dir[1024];

static void save(stv_figure *f, const char *name)
{
    stv_error err = {0};
    CHECK_MSG(stv_figure_status(f, &err) == 0, "%s: %s", name, err.msg);
    stv_figure_layout *l = NULL;
    CHECK(stv_renderer_layout(R, f, &l, &err) == 0);
    if (l) CHECK_MSG(!stv_figure_layout_has_overlap(l), "%s: labels overlap", name);
    stv_figure_layout_free(l);
    char path[1200];
    snprintf(path, sizeof path, "%s/%s.png", dir, name);
    CHECK_MSG(stv_render_png_file(R, f, path, &err) == 0, "%s: %s", name, err.msg);
    struct stat st;
    CHECK(stat(path, &st) == 0 && st.st_size > 1000);
    stv_figure_free(f);
}

static void springs(void)
{
    stv_figure *f = stv_figure_new(&(stv_figure_desc){.title = "Spring characteristics",
                                                      .footer = "Thesis vehicle (digest 3f2a9c)"});
    stv_axes *ax = stv_fig_axes(
        f, 0, 0,
        &(stv_axes_desc){.x = {.label = "deflection s [mm]"}, .y = {.label = "force F [kN]"}});
    double x[N], lin[N], pro[N], reg[N];
    for (int i = 0; i < N; i++) {
        x[i] = -60 + 120.0 * i / (N - 1);
        lin[i] = 0.2 * x[i];
        pro[i] = 0.2 * x[i] + 2e-5 * pow(x[i], 3);
        reg[i] = 12 * tanh(x[i] / 60);
    }
    stv_fig_line(ax, x, lin, N, &(stv_line_desc){.label = "linear", .color = STV_BLUE});
    stv_fig_line(
        ax, x, pro, N,
        &(stv_line_desc){.label = "progressive", .color = STV_RED, .dash = STV_DASH_DASHED});
    stv_fig_line(
        ax, x, reg, N,
        &(stv_line_desc){.label = "regressive", .color = STV_GREEN, .dash = STV_DASH_DASHDOT});
    stv_fig_hline(ax, 0,
                  &(stv_line_desc){.color = STV_GRAY, .width = 0.8f, .dash = STV_DASH_SOLID});
    save(f, "01-lines-legend");
}

static void bode(void)
{
    stv_figure *f = stv_figure_new(&(stv_figure_desc){
        .title = "Amplitude and phase vs frequency: bounce", .footer = "Thesis vehicle"});
    stv_axes *ax =
        stv_fig_axes(f, 0, 0,
                     &(stv_axes_desc){.x = {.label = "frequency f [Hz]", .scale = STV_SCALE_LOG},
                                      .y = {.label = "amplitude |y/u| [-]", .scale = STV_SCALE_LOG},
                                      .y2 = {.label = "phase φ [°]"},
                                      .legend = STV_LEGEND_LOWER_LEFT});
    double fr[N], amp[N], ph[N];
    for (int i = 0; i < N; i++) {
        fr[i] = 0.1 * pow(10, 2.5 * i / (N - 1));
        double r = fr[i] / 1.3, z = 0.25;
        amp[i] = sqrt((1 + pow(2 * z * r, 2)) / (pow(1 - r * r, 2) + pow(2 * z * r, 2)));
        ph[i] = -atan2(2 * z * r * r * r, 1 - r * r + pow(2 * z * r, 2)) * 180 / PI;
    }
    stv_fig_line(ax, fr, amp, N, &(stv_line_desc){.label = "|y/u|", .color = STV_BOUNCE});
    stv_fig_line(
        ax, fr, ph, N,
        &(stv_line_desc){
            .label = "φ (right axis)", .color = STV_GRAY, .dash = STV_DASH_DASHED, .y2 = 1});
    stv_fig_vline(ax, 1.3,
                  &(stv_line_desc){.color = STV_BLACK, .width = 0.8f, .dash = STV_DASH_DOTTED});
    stv_fig_text(ax, 1.35, 0.02, "f_n = 1.30 Hz", &(stv_text_desc){.valign = STV_ALIGN_BOTTOM});
    save(f, "02-log-log-second-axis");
}

static void poles(void)
{
    stv_figure *f = stv_figure_new(
        &(stv_figure_desc){.width = 1200, .height = 1000, .title = "Poles in the s-plane"});
    stv_axes *ax = stv_fig_axes(
        f, 0, 0, &(stv_axes_desc){.x = {.label = "Re s [1/s]"}, .y = {.label = "Im s [rad/s]"}});
    double re[4] = {-1.9, -1.9, -3.1, -3.1}, im[4] = {7.5, -7.5, 10.2, -10.2};
    stv_fig_hline(ax, 0,
                  &(stv_line_desc){.color = STV_GRAY, .width = 0.8f, .dash = STV_DASH_SOLID});
    stv_fig_vline(ax, 0,
                  &(stv_line_desc){.color = STV_GRAY, .width = 0.8f, .dash = STV_DASH_SOLID});
    stv_fig_scatter(
        ax, re, im, 2,
        &(stv_scatter_desc){
            .label = "bounce", .color = STV_BOUNCE, .marker = STV_MARKER_CROSS, .size = 12});
    stv_fig_scatter(
        ax, re + 2, im + 2, 2,
        &(stv_scatter_desc){
            .label = "pitch", .color = STV_PITCH, .marker = STV_MARKER_CROSS, .size = 12});
    stv_axes_xlim(ax, -4, 0.5);
    stv_fig_text(ax, -1.9, 7.5, "  ζ = 0.25, ω_n = 7.7 rad/s",
                 &(stv_text_desc){.halign = STV_ALIGN_LEFT});
    save(f, "03-scatter-poles");
}

static void modes(void)
{
    stv_figure *f = stv_figure_new(
        &(stv_figure_desc){.title = "Mode 1: eigenvector components", .footer = "Thesis vehicle"});
    static const char *const comps[] = {"y", "θ", "ẏ", "θ̇"};
    stv_axes *ax = stv_fig_axes(
        f, 0, 0,
        &(stv_axes_desc){.x = {.label = "component", .tick_labels = comps, .n_tick_labels = 4},
                         .y = {.label = "value [-]"},
                         .legend = STV_LEGEND_UPPER_RIGHT});
    double re[4] = {1.0, -0.12, -1.9, 0.2}, im[4] = {0, 0.05, 7.4, -0.9}, ab[4];
    for (int i = 0; i < 4; i++) ab[i] = hypot(re[i], im[i]);
    stv_fig_bars(ax, re, 4, &(stv_bar_desc){.label = "real", .color = STV_BLUE});
    stv_fig_bars(ax, im, 4, &(stv_bar_desc){.label = "imaginary", .color = STV_ORANGE});
    stv_fig_bars(ax, ab, 4, &(stv_bar_desc){.label = "abs", .color = STV_GRAY});
    save(f, "04-grouped-bars");
}

static void stems(void)
{
    stv_figure *f = stv_figure_new(&(stv_figure_desc){
        .width = 1200, .height = 750, .title = "Sensitivity of the peak amplitude"});
    stv_axes *ax = stv_fig_axes(
        f, 0, 0,
        &(stv_axes_desc){.x = {.label = "parameter index"}, .y = {.label = "∂A/∂p · p/A [-]"}});
    double x[8], y[8];
    for (int i = 0; i < 8; i++) {
        x[i] = i + 1;
        y[i] = (i % 3 - 1) * 0.4 + 0.1 * i;
    }
    stv_fig_stem(ax, x, y, 8,
                 &(stv_stem_desc){.label = "normalised sensitivity", .color = STV_PURPLE});
    save(f, "05-stems");
}

static void time_response(void)
{
    stv_figure *f = stv_figure_new(&(stv_figure_desc){
        .rows = 2, .cols = 1, .title = "System dynamic response", .footer = "Thesis vehicle"});
    stv_axes *a = stv_fig_axes(f, 0, 0, &(stv_axes_desc){.y = {.label = "y [mm]"}});
    stv_axes *b = stv_fig_axes(
        f, 1, 0, &(stv_axes_desc){.x = {.label = "time t [s]"}, .y = {.label = "θ [mrad]"}});
    double t[N], y[N], th[N], env[N], nenv[N];
    for (int i = 0; i < N; i++) {
        t[i] = 5.0 * i / (N - 1);
        env[i] = 20 * exp(-0.9 * t[i]);
        nenv[i] = -env[i];
        y[i] = env[i] * cos(7.5 * t[i]);
        th[i] = 3 * exp(-1.3 * t[i]) * sin(10.2 * t[i]);
    }
    stv_fig_fill(a, t, env, nenv, N,
                 &(stv_fill_desc){.label = "envelope", .color = STV_BOUNCE, .alpha = 0.15f});
    stv_fig_line(a, t, y, N, &(stv_line_desc){.label = "y(t)", .color = STV_BOUNCE});
    stv_fig_line(b, t, th, N, &(stv_line_desc){.label = "θ(t)", .color = STV_PITCH});
    save(f, "06-two-panels-fill");
}

static void family(void)
{
    stv_figure *f = stv_figure_new(&(stv_figure_desc){
        .title = "Mass perturbation: amplitude, bounce", .footer = "Thesis vehicle"});
    stv_axes *ax = stv_fig_axes(f, 0, 0,
                                &(stv_axes_desc){.x = {.label = "frequency f [Hz]"},
                                                 .y = {.label = "|y/u| [-]"},
                                                 .legend_title = "mass m"});
    double fr[N], amp[N];
    for (int k = 0; k < 7; k++) {
        double m = 0.7 + 0.1 * k;
        for (int i = 0; i < N; i++) {
            fr[i] = 0.2 + 4.8 * i / (N - 1);
            double r = fr[i] / (1.3 / sqrt(m)), z = 0.2;
            amp[i] = sqrt((1 + pow(2 * z * r, 2)) / (pow(1 - r * r, 2) + pow(2 * z * r, 2)));
        }
        char label[64];
        snprintf(label, sizeof label, "%+.0f %%", (m - 1) * 100);
        stv_fig_line(ax, fr, amp, N,
                     &(stv_line_desc){
                         .label = label,
                         .color = k == 3 ? STV_BLACK : stv_palette_color(STV_PALETTE_VIRIDIS, k, 7),
                         .width = k == 3 ? 2.2f : 1.3f});
    }
    save(f, "07-palette-family");
}

static void schematic(void)
{
    stv_figure *f = stv_figure_new(
        &(stv_figure_desc){.title = "The model: half-vehicle", .footer = "Thesis vehicle"});
    stv_axes *ax = stv_fig_axes(f, 0, 0, &(stv_axes_desc){.frameless = 1, .equal_aspect = 1});
    double a = 1.2, b = 1.5, H = 0.5, yb = 1.0;
    stv_shape_desc body = {.fill = STV_RGB(0xdde6f0), .width = 1.5f};
    stv_fig_rect(ax, -a - 0.4, yb, a + b + 0.8, H, &body);
    stv_fig_circle(ax, 0, yb + H / 2, 0.07, &(stv_shape_desc){.fill = STV_BLACK});
    stv_fig_text(ax, 0.1, yb + H / 2 + 0.1, "CG (m, I)", NULL);
    for (int s = 0; s < 2; s++) {
        double x = s ? b : -a;
        stv_fig_spring(ax, x - 0.18, 0.15, x - 0.18, yb, &(stv_shape_desc){.coils = 6});
        stv_fig_damper(ax, x + 0.18, 0.15, x + 0.18, yb, NULL);
        stv_fig_segment(ax, x - 0.3, 0.15, x + 0.3, 0.15, &(stv_shape_desc){.width = 1.5f});
        stv_fig_ground(ax, x - 0.4, x + 0.4, 0.0, NULL);
        stv_fig_segment(ax, x, 0.0, x, 0.15, NULL);
        stv_fig_text(ax, x - 0.3, 0.58, s ? "k_R" : "k_F",
                     &(stv_text_desc){.halign = STV_ALIGN_RIGHT});
        stv_fig_text(ax, x + 0.3, 0.58, s ? "c_R" : "c_F", NULL);
    }
    /* dimensions a and b */
    double yd = yb + H + 0.25;
    stv_fig_segment(ax, -a, yb + H + 0.05, -a, yd + 0.08, &(stv_shape_desc){.width = 0.8f});
    stv_fig_segment(ax, 0, yb + H + 0.05, 0, yd + 0.08, &(stv_shape_desc){.width = 0.8f});
    stv_fig_segment(ax, b, yb + H + 0.05, b, yd + 0.08, &(stv_shape_desc){.width = 0.8f});
    stv_fig_arrow(ax, -a, yd, 0, yd, &(stv_shape_desc){.heads = 2, .width = 1});
    stv_fig_arrow(ax, 0, yd, b, yd, &(stv_shape_desc){.heads = 2, .width = 1});
    stv_fig_text(ax, -a / 2, yd + 0.04, "a",
                 &(stv_text_desc){.halign = STV_ALIGN_CENTER, .valign = STV_ALIGN_BOTTOM});
    stv_fig_text(ax, b / 2, yd + 0.04, "b",
                 &(stv_text_desc){.halign = STV_ALIGN_CENTER, .valign = STV_ALIGN_BOTTOM});
    /* y and θ */
    stv_fig_arrow(ax, b + 0.75, yb + H / 2 - 0.25, b + 0.75, yb + H / 2 + 0.45,
                  &(stv_shape_desc){.color = STV_BOUNCE, .width = 2});
    stv_fig_text(ax, b + 0.85, yb + H / 2 + 0.35, "y",
                 &(stv_text_desc){.color = STV_BOUNCE, .size = 14});
    stv_fig_arc_arrow(ax, 0, yb + H / 2, 0.45, 200, 340,
                      &(stv_shape_desc){.color = STV_PITCH, .width = 2});
    stv_fig_text(ax, 0.5, yb - 0.02, "θ", &(stv_text_desc){.color = STV_PITCH, .size = 14});
    stv_fig_text(ax, -a - 0.6, 0.58, "front",
                 &(stv_text_desc){.halign = STV_ALIGN_RIGHT, .color = STV_GRAY});
    stv_fig_text(ax, b + 0.6, 0.58, "rear", &(stv_text_desc){.color = STV_GRAY});
    save(f, "08-schematic");
}

static void sensitivity(void)
{
    stv_figure *f = stv_figure_new(
        &(stv_figure_desc){.title = "Front spring sensitivity", .footer = "Thesis vehicle"});
    stv_axes *ax = stv_fig_axes(
        f, 0, 0, &(stv_axes_desc){.x = {.label = "k_F [kN/m]"}, .y = {.label = "f_1 [Hz]"}});
    double k[N], fr[N], tan_x[2] = {15, 45}, tan_y[2];
    for (int i = 0; i < N; i++) {
        k[i] = 10 + 40.0 * i / (N - 1);
        fr[i] = 0.35 * sqrt(k[i]);
    }
    double k0 = 30, f0 = 0.35 * sqrt(k0), d = 0.35 * 0.5 / sqrt(k0);
    tan_y[0] = f0 + d * (tan_x[0] - k0);
    tan_y[1] = f0 + d * (tan_x[1] - k0);
    stv_fig_line(ax, k, fr, N, &(stv_line_desc){.label = "f_1(k_F)", .color = STV_BOUNCE});
    stv_fig_line(
        ax, tan_x, tan_y, 2,
        &(stv_line_desc){.label = "tangent at nominal", .color = STV_RED, .dash = STV_DASH_DASHED});
    stv_fig_scatter(ax, &k0, &f0, 1, &(stv_scatter_desc){.color = STV_BLACK, .size = 8});
    stv_fig_arrow(ax, 38, 1.5, k0 + 0.5, f0 - 0.05, &(stv_shape_desc){.width = 1});
    stv_fig_text(ax, 38.3, 1.5, "nominal k_F = 30 kN/m, ∂f_1/∂k_F = 0.032 Hz·m/kN",
                 &(stv_text_desc){.box = 1, .valign = STV_ALIGN_TOP});
    save(f, "09-sensitivity-annotations");
}

static void stress(void)
{
    stv_figure *f = stv_figure_new(&(stv_figure_desc){
        .rows = 2, .cols = 2, .title = "Edge cases: gaps, clipping, tiny and huge ranges"});
    double x[N], y[N], tiny[N], huge[N], neg[N];
    for (int i = 0; i < N; i++) {
        x[i] = i / (double)(N - 1);
        y[i] = (i > 150 && i < 180) ? NAN : 1 / (x[i] - 0.5);
        tiny[i] = 3e-9 * sin(12 * x[i]);
        huge[i] = 4e7 * (1 + x[i] * x[i]);
        neg[i] = -x[i] * 50 - 10;
    }
    stv_axes *a = stv_fig_axes(f, 0, 0,
                               &(stv_axes_desc){.title = "1/(x − 0.5), NaN gap, y fixed",
                                                .y = {.fixed = 1, .min = -10, .max = 10}});
    stv_fig_line(a, x, y, N, &(stv_line_desc){.color = STV_RED});
    stv_axes *b =
        stv_fig_axes(f, 0, 1, &(stv_axes_desc){.title = "tiny values", .y = {.label = "u [m]"}});
    stv_fig_line(b, x, tiny, N, NULL);
    stv_axes *c =
        stv_fig_axes(f, 1, 0, &(stv_axes_desc){.title = "huge values", .y = {.label = "k [N/m]"}});
    stv_fig_line(
        c, x, huge, N,
        &(stv_line_desc){.marker = STV_MARKER_CIRCLE, .mark_every = 40, .label = "with markers"});
    stv_axes *d = stv_fig_axes(
        f, 1, 1,
        &(stv_axes_desc){.title = "reversed, negative", .x = {.fixed = 1, .min = 1, .max = 0}});
    stv_fig_line(d, x, neg, N, &(stv_line_desc){.dash = STV_DASH_DOTTED, .width = 2});
    save(f, "10-edge-cases");
}

int main(void)
{
    const char *out = getenv("STV_TEST_OUT");
    snprintf(dir, sizeof dir, "%s/gallery", out ? out : STV_TEST_OUT);
    mkdir(out ? out : STV_TEST_OUT, 0777);
    mkdir(dir, 0777);
    stv_error err = {0};
    if (stv_renderer_open(&R, NULL, &err)) {
        fprintf(stderr, "cannot open a renderer: %s\n", err.msg);
        return 1;
    }
    RUN(springs);
    RUN(bode);
    RUN(poles);
    RUN(modes);
    RUN(stems);
    RUN(time_response);
    RUN(family);
    RUN(schematic);
    RUN(sensitivity);
    RUN(stress);
    stv_renderer_close(R);
    fprintf(stderr, "gallery in %s\n", dir);
    return check_finish();
}
