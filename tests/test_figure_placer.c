/* test_figure_placer.c: the label placer of the pole figures keeps labels off markers, off other
 * labels and, where any spot allows, off guide lines; a label with no clear spot still gets one,
 * on a white box, rather than being lost. */
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "plot/plot.h"
#include "study/figures_internal.h"

/* A placer over [-1, 1] x [-1, 1] in a 1600 x 1000 figure, and an axes to draw into. */
static stv__placer placer(stv_figure **fig, stv_axes **ax)
{
    static const stv_figure_style st = {.width = 1600, .height = 1000};
    stv__figctx c = {.st = &st};
    *fig = stv_figure_new(&(stv_figure_desc){.width = 1600, .height = 1000});
    *ax = stv_fig_axes(*fig, 0, 0, NULL);
    stv__placer p;
    stv__placer_init(&p, &c, -1, 1, -1, 1, 0.87, 0.6);
    return p;
}

/* Does the segment (px) cross the box (px), sampled finely? */
static int seg_hits(const double *s, const double *b)
{
    for (int k = 0; k <= 1000; k++) {
        double x = s[0] + (s[2] - s[0]) * k / 1000.0, y = s[1] + (s[3] - s[1]) * k / 1000.0;
        if (x > b[0] && x < b[2] && y > b[1] && y < b[3]) return 1;
    }
    return 0;
}

static void a_label_should_go_where_no_line_crosses_it(void)
{
    stv_figure *f;
    stv_axes *ax;
    stv__placer p = placer(&f, &ax);
    /* lines through the point's below, above and right spots */
    const double hx[2] = {-1, 1}, hy[2] = {-0.08, -0.08}, ux[2] = {-1, 1}, uy[2] = {0.08, 0.08};
    const double vx[2] = {0.12, 0.12}, vy[2] = {-1, 1};
    stv__placer_block_line(&p, hx, hy, 2);
    stv__placer_block_line(&p, ux, uy, 2);
    stv__placer_block_line(&p, vx, vy, 2);
    CHECK(p.nseg == 3);
    stv__placer_block(&p, 0, 0, 11);
    CHECK(stv__placer_text(&p, ax, 0, 0, "2.048 rad/s, ζ 0.0434", 7.5f, STV_BLACK) == 1);
    const double *b = p.box[p.n - 1];
    for (int i = 0; i < p.nseg; i++) CHECK_MSG(!seg_hits(p.seg[i], b), "crosses line %d", i);
    CHECK(b[2] <= (0 - p.x0) * p.sx); /* the free side: left of the point */
    const stv__shape *t = &ax->shapes[ax->n_shapes - 1];
    CHECK(t->kind == STV__TEXT && t->t.box == 0); /* clear of lines: no box */
    stv_figure_free(f);
}

static void a_label_with_no_clear_spot_should_be_drawn_on_a_box(void)
{
    stv_figure *f;
    stv_axes *ax;
    stv__placer p = placer(&f, &ax);
    /* a fine grid of lines: every spot crosses one */
    for (int k = 0; k <= 80; k++) {
        const double v = -1 + 2.0 * k / 80, xs[2] = {v, v}, ys[2] = {-1, 1}, xh[2] = {-1, 1},
                     yh[2] = {v, v};
        stv__placer_block_line(&p, xs, ys, 2);
        stv__placer_block_line(&p, xh, yh, 2);
    }
    /* NaN breaks a line: no segment across the gap */
    const int before = p.nseg;
    const double nx[3] = {-1, NAN, 1}, ny[3] = {0.5, NAN, 0.5};
    stv__placer_block_line(&p, nx, ny, 3);
    CHECK(p.nseg == before);
    CHECK(stv__placer_text(&p, ax, 0, 0, "1.773 rad/s, ζ 0.0212", 7.5f, STV_RGB(0xd62728)) == 1);
    const stv__shape *t = &ax->shapes[ax->n_shapes - 1];
    CHECK(t->kind == STV__TEXT && t->t.box == 1 && !strcmp(t->text, "1.773 rad/s, ζ 0.0212"));
    stv_figure_free(f);
}

int main(void)
{
    RUN(a_label_should_go_where_no_line_crosses_it);
    RUN(a_label_with_no_clear_spot_should_be_drawn_on_a_box);
    return check_finish();
}
