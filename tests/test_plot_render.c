/* test_plot_render.c: rendered pixels and PNG bytes, checked by property:
 * size, colours along paths and not outside the plot, axes and text drawn,
 * antialiased edges, clipping of huge values, gaps, determinism, errors. */
#include <png.h>
#include <pthread.h>
#include <math.h>

#include "check.h"
#include "plot/plot.h"
#include "stv/render.h"

static stv_renderer *R;

/* memmem is a GNU extension; the tests build as plain C11 + POSIX. */
static int contains(const void *hay, size_t n, const char *needle)
{
    size_t m = strlen(needle);
    for (size_t i = 0; i + m <= n; i++)
        if (memcmp((const char *)hay + i, needle, m) == 0) return 1;
    return 0;
}

typedef struct img {
    unsigned char *p;
    int w, h;
} img;

static const unsigned char *px(const img *m, int x, int y)
{
    if (x < 0) x = 0;
    if (y < 0) y = 0;
    if (x >= m->w) x = m->w - 1;
    if (y >= m->h) y = m->h - 1;
    return m->p + ((size_t)y * (size_t)m->w + (size_t)x) * 3;
}

static int near_color(const unsigned char *c, stv_color want, int tol)
{
    return abs(c[0] - (int)lroundf(want.r * 255)) <= tol &&
           abs(c[1] - (int)lroundf(want.g * 255)) <= tol &&
           abs(c[2] - (int)lroundf(want.b * 255)) <= tol;
}

/* Is the colour within r pixels of (x, y)? */
static int color_near(const img *m, double x, double y, stv_color want, int r)
{
    for (int dy = -r; dy <= r; dy++)
        for (int dx = -r; dx <= r; dx++)
            if (near_color(px(m, (int)lround(x) + dx, (int)lround(y) + dy), want, 40)) return 1;
    return 0;
}

/* Counts pixels of a colour outside the rectangle (grown by g). */
static int count_outside(const img *m, stv_rect r, int g, stv_color want)
{
    int n = 0;
    for (int y = 0; y < m->h; y++)
        for (int x = 0; x < m->w; x++) {
            if (x >= r.x - g && x <= r.x + r.w + g && y >= r.y - g && y <= r.y + r.h + g) continue;
            if (near_color(px(m, x, y), want, 60)) n++;
        }
    return n;
}

static int render(const stv_figure *f, img *m)
{
    stv_error err = {0};
    int rc = stv_render_rgb(R, f, &m->p, &m->w, &m->h, &err);
    CHECK_MSG(rc == 0, "%s", err.msg);
    return rc;
}

static stv_figure *diagonal(stv_color col, double y_hi)
{
    stv_figure *f =
        stv_figure_new(&(stv_figure_desc){.width = 640, .height = 400, .title = "Diagonal"});
    stv_axes *ax =
        stv_fig_axes(f, 0, 0, &(stv_axes_desc){.x = {.label = "x [m]"}, .y = {.label = "y [m]"}});
    double x[2] = {0, 1}, y[2] = {0, y_hi};
    stv_fig_line(ax, x, y, 2, &(stv_line_desc){.color = col, .width = 2});
    return f;
}

static void image_should_have_the_exact_size_and_text_chunks(void)
{
    stv_figure *f = stv_figure_new(
        &(stv_figure_desc){.width = 333, .height = 217, .title = "Size θ", .source = "sha256:abc"});
    stv_fig_axes(f, 0, 0, NULL);
    stv_buf b = {0};
    stv_error err = {0};
    CHECK(stv_render_png_buf(R, f, &b, &err) == 0);
    png_image im;
    memset(&im, 0, sizeof im);
    im.version = PNG_IMAGE_VERSION;
    CHECK(png_image_begin_read_from_memory(&im, b.data, b.len));
    CHECK(im.width == 333 && im.height == 217);
    png_image_free(&im);
    /* text chunks, and no tIME chunk */
    CHECK(contains(b.data, b.len, "Title"));
    CHECK(contains(b.data, b.len, "Software"));
    CHECK(contains(b.data, b.len, "sha256:abc"));
    CHECK(!contains(b.data, b.len, "tIME"));
    stv_buf_free(&b);
    stv_figure_free(f);
}

static void line_colour_should_be_along_its_path_and_not_outside(void)
{
    stv_figure *f = diagonal(STV_RED, 1);
    img m;
    if (render(f, &m)) {
        stv_figure_free(f);
        return;
    }
    stv_figure_layout *l;
    stv_renderer_layout(R, f, &l, NULL);
    const stv_axes_layout *a = &l->axes[0];
    for (int i = 0; i <= 20; i++) {
        double t = i / 20.0;
        double x = stv_axis_to_px(a, 'x', t), y = stv_axis_to_px(a, 'y', t);
        CHECK_MSG(color_near(&m, x, y, STV_RED, 1), "no red at t=%g (%.1f, %.1f)", t, x, y);
    }
    CHECK(count_outside(&m, a->plot, 2, STV_RED) == 0);
    /* frame: dark pixels on the left spine; tick labels: ink in their boxes */
    int dark = 0;
    for (int y = (int)a->plot.y; y < (int)(a->plot.y + a->plot.h); y++)
        dark += px(&m, (int)floorf(a->plot.x), y)[0] < 80 ||
                px(&m, (int)floorf(a->plot.x) - 1, y)[0] < 80;
    CHECK(dark > a->plot.h * 0.9);
    for (size_t k = 0; k < a->x.n_ticks; k++) {
        stv_rect b = a->x.ticks[k].label_box;
        int ink = 0;
        for (int y = (int)b.y; y < b.y + b.h; y++)
            for (int x = (int)b.x; x < b.x + b.w; x++) ink += px(&m, x, y)[0] < 128;
        CHECK_MSG(ink > 3, "tick label %s not drawn", a->x.ticks[k].label);
    }
    CHECK(!stv_figure_layout_has_overlap(l));
    stv_figure_layout_free(l);
    free(m.p);
    stv_figure_free(f);
}

static void diagonal_edges_should_be_antialiased(void)
{
    stv_figure *f = diagonal(STV_BLACK, 1);
    img m;
    if (render(f, &m)) {
        stv_figure_free(f);
        return;
    }
    stv_figure_layout *l;
    stv_renderer_layout(R, f, &l, NULL);
    const stv_axes_layout *a = &l->axes[0];
    /* across the line at mid-height: a run from white to black and back
     * with intermediate greys on both edges */
    int y = (int)lround(stv_axis_to_px(a, 'y', 0.5));
    int x0 = (int)lround(stv_axis_to_px(a, 'x', 0.5));
    int partial = 0, black = 0;
    for (int x = x0 - 8; x <= x0 + 8; x++) {
        int v = px(&m, x, y)[0];
        if (v > 30 && v < 225) partial++;
        if (v <= 30) black++;
    }
    CHECK_MSG(partial >= 2, "only %d intermediate pixels", partial);
    CHECK(black >= 1);
    stv_figure_layout_free(l);
    free(m.p);
    stv_figure_free(f);
}

/* A black line on white: the coverage of a pixel column, summed across it,
 * is the width the line crosses there (its width / cos of its slope),
 * wherever it falls between pixel centres, and from 1 px inside either edge
 * it is opaque. Opaque strokes take their edges from a ramp texture
 * (plot.h), one quad a segment: a ramp sampled at the wrong texels changes
 * the sum or leaves the core grey. */
typedef struct crossing {
    double sum, want; /* px */
    int grey;         /* pixels inside the core that are not black */
} crossing;

static crossing cross_line(double y0, double y1, double width_pt)
{
    crossing c = {-1, 0, 0};
    stv_figure *f = stv_figure_new(&(stv_figure_desc){.width = 800, .height = 500});
    stv_axes *ax =
        stv_fig_axes(f, 0, 0,
                     &(stv_axes_desc){.x = {.fixed = 1, .min = 0, .max = 1, .no_grid = 1},
                                      .y = {.fixed = 1, .min = 0, .max = 1, .no_grid = 1}});
    double x[2] = {0, 1}, y[2] = {y0, y1};
    stv_fig_line(ax, x, y, 2, &(stv_line_desc){.color = STV_BLACK, .width = width_pt});
    img m;
    stv_figure_layout *l = NULL;
    if (!render(f, &m) && !stv_renderer_layout(R, f, &l, NULL)) {
        const stv_axes_layout *a = &l->axes[0];
        const double w = width_pt * l->px_per_pt;
        const double dx = stv_axis_to_px(a, 'x', 1) - stv_axis_to_px(a, 'x', 0);
        const double dy = stv_axis_to_px(a, 'y', y1) - stv_axis_to_px(a, 'y', y0);
        const double across = hypot(dx, dy) / fabs(dx); /* 1 / cos of the slope */
        const int col = (int)lround(stv_axis_to_px(a, 'x', 0.55));
        const double yc =
            stv_axis_to_px(a, 'y', y0 + (col - stv_axis_to_px(a, 'x', 0)) / dx * (y1 - y0));
        c.want = w * across;
        c.sum = 0;
        for (int yy = (int)yc - 40; yy <= (int)yc + 40; yy++) {
            const int v = px(&m, col, yy)[0];
            c.sum += (255 - v) / 255.0;
            if (fabs(yy - yc) + 1.5 < 0.5 * c.want && v > 3) c.grey++;
        }
        free(m.p);
    }
    stv_figure_layout_free(l);
    stv_figure_free(f);
    return c;
}

static void a_stroke_should_cover_its_width(void)
{
    const double widths[] = {0.3, 1, 2, 4}; /* pt; under 1 px a line fades instead */
    for (size_t k = 0; k < sizeof widths / sizeof *widths; k++)
        for (int shift = 0; shift < 4; shift++) {
            const double y = 0.5 + shift * 0.0011; /* about a quarter pixel apart */
            for (int sloped = 0; sloped < 2; sloped++) {
                crossing c = cross_line(y - 0.3 * sloped, y + 0.3 * sloped, widths[k]);
                CHECK_MSG(fabs(c.sum - c.want) < 0.05 * (1 + c.want / 4),
                          "width %.1f pt%s at y %.4f: a column crosses %.3f px, want %.3f",
                          widths[k], sloped ? ", sloped" : "", y, c.sum, c.want);
                CHECK_MSG(c.grey == 0, "width %.1f pt: %d grey pixels inside the line", widths[k],
                          c.grey);
            }
        }
}

static void huge_values_should_be_clipped_not_wrapped(void)
{
    stv_figure *f = stv_figure_new(&(stv_figure_desc){.width = 640, .height = 400});
    stv_axes *ax = stv_fig_axes(f, 0, 0, &(stv_axes_desc){.y = {.fixed = 1, .min = 0, .max = 1}});
    double x[6] = {0, 1, 2, 3, 4, 5}, y[6] = {0.5, 1e300, -1e300, 0.5, 0.5, INFINITY};
    stv_fig_line(ax, x, y, 6, &(stv_line_desc){.color = STV_BLUE});
    img m;
    if (render(f, &m)) {
        stv_figure_free(f);
        return;
    }
    stv_figure_layout *l;
    stv_renderer_layout(R, f, &l, NULL);
    const stv_axes_layout *a = &l->axes[0];
    CHECK(count_outside(&m, a->plot, 2, STV_BLUE) == 0);
    /* the segment from +1e300 to -1e300 crosses the whole plot at x = 1.5,
     * near the top and near the bottom; the flat end is intact */
    double xm = stv_axis_to_px(a, 'x', 1.5);
    CHECK(color_near(&m, xm, a->plot.y + 6, STV_BLUE, 2));
    CHECK(color_near(&m, xm, a->plot.y + a->plot.h / 2, STV_BLUE, 2));
    CHECK(color_near(&m, xm, a->plot.y + a->plot.h - 6, STV_BLUE, 2));
    CHECK(color_near(&m, stv_axis_to_px(a, 'x', 3.5), stv_axis_to_px(a, 'y', 0.5), STV_BLUE, 2));
    stv_figure_layout_free(l);
    free(m.p);
    stv_figure_free(f);
}

static void nan_should_leave_a_gap(void)
{
    stv_figure *f = stv_figure_new(&(stv_figure_desc){.width = 640, .height = 400});
    stv_axes *ax = stv_fig_axes(f, 0, 0, NULL);
    double x[5] = {0, 1, 2, 3, 4}, y[5] = {1, 1, NAN, 1, 1};
    stv_fig_line(ax, x, y, 5, &(stv_line_desc){.color = STV_GREEN, .width = 3});
    img m;
    if (render(f, &m)) {
        stv_figure_free(f);
        return;
    }
    stv_figure_layout *l;
    stv_renderer_layout(R, f, &l, NULL);
    const stv_axes_layout *a = &l->axes[0];
    double yy = stv_axis_to_px(a, 'y', 1);
    CHECK(color_near(&m, stv_axis_to_px(a, 'x', 0.5), yy, STV_GREEN, 1));
    CHECK(color_near(&m, stv_axis_to_px(a, 'x', 3.5), yy, STV_GREEN, 1));
    CHECK(!color_near(&m, stv_axis_to_px(a, 'x', 2.0), yy, STV_GREEN, 3));
    stv_figure_layout_free(l);
    free(m.p);
    stv_figure_free(f);
}

static void log_axis_should_draw_decade_ticks(void)
{
    stv_figure *f = stv_figure_new(&(stv_figure_desc){.width = 800, .height = 500});
    stv_axes *ax =
        stv_fig_axes(f, 0, 0, &(stv_axes_desc){.x = {.scale = STV_SCALE_LOG, .label = "f [Hz]"}});
    double x[2] = {0.01, 1000}, y[2] = {0, 1};
    stv_fig_line(ax, x, y, 2, NULL);
    img m;
    if (render(f, &m)) {
        stv_figure_free(f);
        return;
    }
    stv_figure_layout *l;
    stv_renderer_layout(R, f, &l, NULL);
    const stv_axes_layout *a = &l->axes[0];
    CHECK(a->x.n_ticks == 6);
    for (size_t k = 0; k < a->x.n_ticks; k++) {
        CHECK_NEAR(log10(a->x.ticks[k].value), round(log10(a->x.ticks[k].value)), 1e-12);
        /* the tick mark is drawn just below the frame */
        int tx = (int)floorf(a->x.ticks[k].pos), ty = (int)lroundf(a->plot.y + a->plot.h + 3);
        int mark =
            px(&m, tx - 1, ty)[0] < 100 || px(&m, tx, ty)[0] < 100 || px(&m, tx + 1, ty)[0] < 100;
        CHECK_MSG(mark, "no tick mark at %g", a->x.ticks[k].value);
    }
    stv_figure_layout_free(l);
    free(m.p);
    stv_figure_free(f);
}

static void same_spec_should_give_the_same_bytes(void)
{
    stv_figure *f = diagonal(STV_RED, 1);
    stv_fig_text(stv_fig_axes(f, 0, 0, NULL), 0.2, 0.8, "k_F = 2·10^4 N/m, ω^2", NULL);
    stv_buf a = {0}, b = {0}, c = {0};
    CHECK(stv_render_png_buf(R, f, &a, NULL) == 0);
    CHECK(stv_render_png_buf(R, f, &b, NULL) == 0);
    stv_renderer *r2;
    CHECK(stv_renderer_open(&r2, NULL, NULL) == 0);
    CHECK(stv_render_png_buf(r2, f, &c, NULL) == 0);
    stv_renderer_close(r2);
    CHECK(a.len > 0 && a.len == b.len && memcmp(a.data, b.data, a.len) == 0);
    CHECK(a.len == c.len && memcmp(a.data, c.data, a.len) == 0);
    stv_buf_free(&a);
    stv_buf_free(&b);
    stv_buf_free(&c);
    stv_figure_free(f);
}

/* RGB of f drawn with the atlas filter forced (-1: the renderer's choice). */
static unsigned char *drawn_with(stv_figure *f, int linear, size_t *n)
{
    stv__renderer_force_atlas_filter(R, linear);
    img m = {0};
    render(f, &m);
    stv__renderer_force_atlas_filter(R, -1);
    *n = (size_t)m.w * (size_t)m.h * 3;
    return m.p;
}

static int same_pixels(stv_figure *f, int linear_a, int linear_b)
{
    size_t na, nb;
    unsigned char *a = drawn_with(f, linear_a, &na), *b = drawn_with(f, linear_b, &nb);
    int same = a && b && na == nb && !memcmp(a, b, na);
    free(a);
    free(b);
    return same;
}

/* Glyphs upright or quarter-turned at whole pixels are sampled at the
 * nearest texel, for speed: it must give the linear filter's pixels. A
 * glyph at another angle must still be sampled linearly, and there the two
 * filters differ (so this test sees a wrong choice). */
static void glyph_sampling_should_never_change_the_pixels(void)
{
    stv_figure *f = diagonal(STV_RED, 1);
    stv_axes *ax = stv_fig_axes(f, 0, 0, NULL);
    stv_fig_text(ax, 0.2, 0.8, "k_F = 2·10^4 N/m, ω^2", NULL);
    stv_fig_text(ax, 0.6, 0.5, "vertical ζ", &(stv_text_desc){.rotation = 90, .size = 13});
    CHECK(same_pixels(f, -1, 1));
    stv_figure *g = diagonal(STV_RED, 1);
    stv_fig_text(stv_fig_axes(g, 0, 0, NULL), 0.3, 0.5, "slanted θ at 30°",
                 &(stv_text_desc){.rotation = 30, .size = 13});
    CHECK(same_pixels(g, -1, 1));
    CHECK(!same_pixels(g, 0, 1));
    stv_figure_free(f);
    stv_figure_free(g);
}

typedef struct job {
    const stv_figure *f;
    stv_buf out;
    int rc;
} job;

static void *worker(void *p)
{
    job *j = p;
    stv_renderer *r;
    j->rc = stv_renderer_open(&r, NULL, NULL);
    for (int i = 0; i < 3 && !j->rc; i++) {
        stv_buf_reset(&j->out);
        j->rc = stv_render_png_buf(r, j->f, &j->out, NULL);
    }
    stv_renderer_close(r);
    return NULL;
}

static void renderers_in_threads_should_agree(void)
{
    stv_figure *f = diagonal(STV_BLUE, 2);
    job j[3] = {{f, {0}, 0}, {f, {0}, 0}, {f, {0}, 0}};
    pthread_t t[3];
    for (int i = 0; i < 3; i++) pthread_create(&t[i], NULL, worker, &j[i]);
    for (int i = 0; i < 3; i++) pthread_join(t[i], NULL);
    for (int i = 0; i < 3; i++) CHECK(j[i].rc == 0);
    CHECK(j[0].out.len == j[1].out.len && memcmp(j[0].out.data, j[1].out.data, j[0].out.len) == 0);
    CHECK(j[0].out.len == j[2].out.len && memcmp(j[0].out.data, j[2].out.data, j[0].out.len) == 0);
    for (int i = 0; i < 3; i++) stv_buf_free(&j[i].out);
    stv_figure_free(f);
}

static void failures_should_be_reported_not_fatal(void)
{
    stv_error err = {0};
    stv_figure *f = diagonal(STV_RED, 1);
    CHECK(stv_render_png_file(R, f, "/nonexistent-dir/x.png", &err) == STV_ERR_IO);
    CHECK_STR_CONTAINS(err.msg, "/nonexistent-dir/x.png");
    stv_fig_axes(f, 3, 3, NULL); /* makes the figure failed */
    stv_buf b = {0};
    CHECK(stv_render_png_buf(R, f, &b, &err) == STV_ERR_INPUT);
    CHECK_STR_CONTAINS(err.msg, "grid");
    stv_buf_free(&b);
    stv_figure_free(f);
    stv_renderer *r;
    CHECK(stv_renderer_open(&r, &(stv_render_options){.font = "No Such Font XYZ"}, &err) ==
          STV_ERR_GL);
    CHECK(r == NULL);
    CHECK_STR_CONTAINS(err.msg, "font");
    stv_renderer_close(NULL);
}

int main(void)
{
    stv_error err = {0};
    if (stv_renderer_open(&R, NULL, &err)) {
        fprintf(stderr, "cannot open a renderer: %s\n", err.msg);
        return 1;
    }
    RUN(image_should_have_the_exact_size_and_text_chunks);
    RUN(line_colour_should_be_along_its_path_and_not_outside);
    RUN(diagonal_edges_should_be_antialiased);
    RUN(a_stroke_should_cover_its_width);
    RUN(huge_values_should_be_clipped_not_wrapped);
    RUN(nan_should_leave_a_gap);
    RUN(log_axis_should_draw_decade_ticks);
    RUN(same_spec_should_give_the_same_bytes);
    RUN(glyph_sampling_should_never_change_the_pixels);
    RUN(renderers_in_threads_should_agree);
    RUN(failures_should_be_reported_not_fatal);
    stv_renderer_close(R);
    return check_finish();
}
