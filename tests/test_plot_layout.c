/* test_plot_layout.c: the computed layout as data (ticks, label boxes,
 * plot areas, legend), measured with the real font but not rendered. */
#include <math.h>

#include "check.h"
#include "stv/figure.h"

static int inside(stv_rect r, float W, float H)
{
    return r.w <= 0 ||
           (r.x >= -0.5f && r.y >= -0.5f && r.x + r.w <= W + 0.5f && r.y + r.h <= H + 0.5f);
}

static void every_box_inside(const stv_figure_layout *l)
{
    float W = (float)l->width, H = (float)l->height;
    CHECK(inside(l->title_box, W, H));
    CHECK(inside(l->footer_box, W, H));
    for (size_t i = 0; i < l->n_axes; i++) {
        const stv_axes_layout *a = &l->axes[i];
        CHECK(inside(a->plot, W, H));
        CHECK(inside(a->title_box, W, H));
        CHECK(inside(a->legend_box, W, H));
        const stv_axis_layout *ax[3] = {&a->x, &a->y, &a->y2};
        for (int k = 0; k < 3; k++) {
            if (!ax[k]->present) continue;
            CHECK(inside(ax[k]->label_box, W, H));
            for (size_t t = 0; t < ax[k]->n_ticks; t++)
                CHECK_MSG(inside(ax[k]->ticks[t].label_box, W, H),
                          "tick label %s at %.1f,%.1f outside", ax[k]->ticks[t].label,
                          ax[k]->ticks[t].label_box.x, ax[k]->ticks[t].label_box.y);
        }
    }
}

static stv_figure *line_figure(int w, int h, int rows, int cols, int log_x)
{
    stv_figure *f = stv_figure_new(&(stv_figure_desc){.width = w,
                                                      .height = h,
                                                      .rows = rows,
                                                      .cols = cols,
                                                      .title = "Frequency response",
                                                      .footer = "vehicle_A"});
    double x[200], y[200];
    for (int i = 0; i < 200; i++) {
        x[i] = log_x ? 0.1 * pow(10, 3.0 * i / 199) : -123456.0 + i * 1000.0;
        y[i] = 1e-4 * sin(i * 0.05);
    }
    for (int r = 0; r < rows; r++)
        for (int c = 0; c < cols; c++) {
            stv_axes *ax = stv_fig_axes(
                f, r, c,
                &(stv_axes_desc){.title = "Mass perturbation, m ± 20%",
                                 .x = {.label = "frequency f [Hz]",
                                       .scale = log_x ? STV_SCALE_LOG : STV_SCALE_LINEAR},
                                 .y = {.label = "amplitude |θ/u| [rad/m]"}});
            stv_fig_line(ax, x, y, 200, &(stv_line_desc){.label = "m = 1200 kg"});
        }
    return f;
}

static void tick_labels_should_never_overlap(void)
{
    int sizes[][4] = {{1600, 1000, 1, 1}, {1600, 1000, 2, 2}, {640, 400, 1, 1},
                      {400, 300, 2, 1},   {1600, 1600, 3, 2}, {800, 1600, 4, 1}};
    for (size_t s = 0; s < sizeof sizes / sizeof sizes[0]; s++)
        for (int lg = 0; lg < 2; lg++) {
            stv_figure *f = line_figure(sizes[s][0], sizes[s][1], sizes[s][2], sizes[s][3], lg);
            stv_figure_layout *l = NULL;
            stv_error err = {0};
            CHECK(stv_figure_layout_compute(f, NULL, &l, &err) == 0);
            if (!l) {
                stv_figure_free(f);
                continue;
            }
            CHECK_MSG(!stv_figure_layout_has_overlap(l), "%dx%d grid %dx%d log %d overlaps",
                      sizes[s][0], sizes[s][1], sizes[s][2], sizes[s][3], lg);
            every_box_inside(l);
            for (size_t i = 0; i < l->n_axes; i++) {
                const stv_axes_layout *a = &l->axes[i];
                CHECK(a->x.n_ticks >= 2 && a->y.n_ticks >= 2);
                for (size_t t = 0; t < a->x.n_ticks; t++) {
                    CHECK(a->x.ticks[t].pos >= a->plot.x - 0.5f &&
                          a->x.ticks[t].pos <= a->plot.x + a->plot.w + 0.5f);
                    if (t) CHECK(a->x.ticks[t].pos > a->x.ticks[t - 1].pos);
                }
                for (size_t t = 1; t < a->y.n_ticks; t++)
                    CHECK(a->y.ticks[t].pos < a->y.ticks[t - 1].pos);
                CHECK(a->plot.x >= a->cell.x &&
                      a->plot.x + a->plot.w <= a->cell.x + a->cell.w + 0.5f);
            }
            stv_figure_layout_free(l);
            stv_figure_free(f);
        }
}

static void short_log_axes_in_narrow_panels_should_drop_labels_not_overlap(void)
{
    /* Less than a decade on log x in a quarter-width panel: 1-2-5 ticks whose
     * labels cannot all fit (figure 49's parameter scans). */
    static const double ranges[][2] = {{265, 4250}, {425, 6800}, {11, 180}, {18, 290}};
    stv_figure *f =
        stv_figure_new(&(stv_figure_desc){.width = 1600, .height = 1000, .rows = 2, .cols = 3});
    for (int k = 0; k < 4; k++) {
        stv_axes *ax =
            stv_fig_axes(f, k / 2, k % 2,
                         &(stv_axes_desc){.x = {.label = "k [N/m]", .scale = STV_SCALE_LOG},
                                          .y = {.label = "J"},
                                          .y2 = {.label = "s [m]"}});
        double x[2] = {ranges[k][0], ranges[k][1]}, y[2] = {0.02, 0.25};
        stv_fig_line(ax, x, y, 2, NULL);
        stv_fig_line(ax, x, y, 2, &(stv_line_desc){.y2 = 1});
    }
    stv_figure_layout *l = NULL;
    CHECK(stv_figure_layout_compute(f, NULL, &l, NULL) == 0);
    if (l) {
        CHECK(!stv_figure_layout_has_overlap(l));
        for (size_t i = 0; i < l->n_axes; i++) {
            int labelled = 0;
            for (size_t t = 0; t < l->axes[i].x.n_ticks; t++)
                labelled += l->axes[i].x.ticks[t].label[0] != 0;
            CHECK(labelled >= 1);
        }
    }
    stv_figure_layout_free(l);
    stv_figure_free(f);
}

static void log_axis_ticks_should_be_decades_evenly_spaced(void)
{
    stv_figure *f = line_figure(1600, 1000, 1, 1, 1);
    stv_figure_layout *l;
    CHECK(stv_figure_layout_compute(f, NULL, &l, NULL) == 0);
    const stv_axis_layout *x = &l->axes[0].x;
    CHECK(x->log == 1);
    CHECK(x->n_ticks == 4); /* 0.1 1 10 100 */
    for (size_t t = 0; t < x->n_ticks; t++)
        CHECK_NEAR(log10(x->ticks[t].value), round(log10(x->ticks[t].value)), 1e-12);
    for (size_t t = 2; t < x->n_ticks; t++)
        CHECK_NEAR(x->ticks[t].pos - x->ticks[t - 1].pos, x->ticks[1].pos - x->ticks[0].pos, 0.01);
    CHECK(x->n_minor >= 8);
    CHECK(strcmp(x->ticks[0].label, "0.1") == 0);
    /* tiny values on y get a x10^k note instead of long labels */
    CHECK(l->axes[0].y.exponent_box.w > 0);
    stv_figure_layout_free(l);
    stv_figure_free(f);
}

static void fixed_and_reversed_limits_should_be_kept(void)
{
    stv_figure *f = stv_figure_new(NULL);
    stv_axes *ax = stv_fig_axes(f, 0, 0, &(stv_axes_desc){.y = {.fixed = 1, .min = 1, .max = -1}});
    double x[3] = {0, 1, 2}, y[3] = {0, 5, 1e300};
    stv_fig_line(ax, x, y, 3, NULL);
    stv_axes_xlim(ax, 0.5, NAN);
    stv_figure_layout *l;
    CHECK(stv_figure_layout_compute(f, NULL, &l, NULL) == 0);
    const stv_axes_layout *a = &l->axes[0];
    CHECK(a->y.lo == 1 && a->y.hi == -1);
    CHECK(a->x.lo == 0.5);
    CHECK_NEAR(a->x.hi, 2, 1e-12);
    /* reversed: the larger value is at the bottom */
    CHECK_NEAR(stv_axis_to_px(a, 'y', 1), a->plot.y + a->plot.h, 1e-3);
    CHECK_NEAR(stv_axis_from_px(a, 'y', stv_axis_to_px(a, 'y', 0.3)), 0.3, 1e-9);
    stv_figure_layout_free(l);
    stv_figure_free(f);
}

static void best_legend_should_avoid_the_curve(void)
{
    stv_figure *f = stv_figure_new(NULL);
    stv_axes *ax = stv_fig_axes(f, 0, 0, NULL);
    double x[100], y[100];
    for (int i = 0; i < 100; i++) {
        x[i] = i;
        y[i] = i < 50 ? 0 : (i - 50) * 2.0;
    } /* flat, then up right */
    stv_fig_line(ax, x, y, 100, &(stv_line_desc){.label = "response"});
    stv_figure_layout *l;
    CHECK(stv_figure_layout_compute(f, NULL, &l, NULL) == 0);
    const stv_axes_layout *a = &l->axes[0];
    CHECK(a->legend_box.w > 0);
    /* the upper-left corner is the free one */
    CHECK(a->legend_box.x < a->plot.x + a->plot.w / 2);
    CHECK(a->legend_box.y < a->plot.y + a->plot.h / 2);
    stv_figure_layout_free(l);
    stv_figure_free(f);
}

static void equal_aspect_should_give_equal_scales(void)
{
    stv_figure *f = stv_figure_new(NULL);
    stv_axes *ax = stv_fig_axes(f, 0, 0, &(stv_axes_desc){.frameless = 1, .equal_aspect = 1});
    stv_fig_rect(ax, 0, 0, 1, 1, NULL);
    stv_figure_layout *l;
    CHECK(stv_figure_layout_compute(f, NULL, &l, NULL) == 0);
    const stv_axes_layout *a = &l->axes[0];
    double sx = stv_axis_to_px(a, 'x', 1) - stv_axis_to_px(a, 'x', 0);
    double sy = stv_axis_to_px(a, 'y', 0) - stv_axis_to_px(a, 'y', 1);
    CHECK_REL(sx, sy, 1e-6);
    CHECK(a->x.n_ticks == 0);
    stv_figure_layout_free(l);
    stv_figure_free(f);
}

static void builders_should_fail_softly_and_stick(void)
{
    stv_figure *f = stv_figure_new(&(stv_figure_desc){.rows = 1, .cols = 2});
    CHECK(stv_figure_status(f, NULL) == 0);
    CHECK(stv_fig_axes(f, 0, 5, NULL) == NULL);
    CHECK(stv_fig_line(NULL, NULL, NULL, 0, NULL) == STV_ERR_INPUT);
    stv_error err = {0};
    CHECK(stv_figure_status(f, &err) == STV_ERR_INPUT);
    CHECK_STR_CONTAINS(err.msg, "outside");
    stv_figure_free(f);
    CHECK(stv_figure_new(&(stv_figure_desc){.width = 100000}) == NULL);
    stv_figure *g;
    CHECK(stv_figure_create(&g, &(stv_figure_desc){.rows = 9}, &err) == STV_ERR_INPUT);
    CHECK(g == NULL);
    stv_figure_free(NULL);
}

static void figure_should_own_copies_of_its_data(void)
{
    stv_figure *f = stv_figure_new(NULL);
    stv_axes *ax = stv_fig_axes(f, 0, 0, NULL);
    double *x = malloc(3 * sizeof *x), *y = malloc(3 * sizeof *y);
    char *label = strdup("bounce");
    for (int i = 0; i < 3; i++) {
        x[i] = i;
        y[i] = 10 + i;
    }
    stv_fig_line(ax, x, y, 3, &(stv_line_desc){.label = label});
    free(x);
    free(y);
    free(label);
    stv_figure_layout *l;
    CHECK(stv_figure_layout_compute(f, NULL, &l, NULL) == 0);
    CHECK(l->axes[0].y.lo < 10 && l->axes[0].y.hi > 12);
    stv_figure_layout_free(l);
    stv_figure_free(f);
}

static void missing_font_should_be_a_clear_error(void)
{
    stv_figure *f = stv_figure_new(NULL);
    stv_figure_layout *l;
    stv_error err = {0};
    CHECK(stv_figure_layout_compute(f, "No Such Font Family XYZ", &l, &err) == STV_ERR_GL);
    CHECK_STR_CONTAINS(err.msg, "No Such Font");
    CHECK(l == NULL);
    stv_figure_free(f);
}

int main(void)
{
    RUN(tick_labels_should_never_overlap);
    RUN(short_log_axes_in_narrow_panels_should_drop_labels_not_overlap);
    RUN(log_axis_ticks_should_be_decades_evenly_spaced);
    RUN(fixed_and_reversed_limits_should_be_kept);
    RUN(best_legend_should_avoid_the_curve);
    RUN(equal_aspect_should_give_equal_scales);
    RUN(builders_should_fail_softly_and_stick);
    RUN(figure_should_own_copies_of_its_data);
    RUN(missing_font_should_be_a_clear_error);
    return check_finish();
}
