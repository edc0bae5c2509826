/* figure.c: building a figure spec; every builder copies what it is given. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plot/plot.h"

int stv__fig_fail(stv_figure *f, int code, const char *fmt, ...)
{
    if (f && !f->err.code) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(f->err.msg, sizeof f->err.msg, fmt, ap);
        va_end(ap);
        f->err.code = code;
    }
    return code;
}

static char *dup_str(stv_figure *f, const char *s)
{
    if (!s) return NULL;
    size_t n = strlen(s) + 1;
    char *p = malloc(n);
    if (!p) {
        stv__fig_fail(f, STV_ERR_NOMEM, "figure: out of memory");
        return NULL;
    }
    memcpy(p, s, n);
    return p;
}

static double *dup_doubles(stv_figure *f, const double *v, size_t n)
{
    if (!v || !n) return NULL;
    if (n > ((size_t)-1) / sizeof *v) {
        stv__fig_fail(f, STV_ERR_NOMEM, "figure: too many points");
        return NULL;
    }
    double *p = malloc(n * sizeof *v);
    if (!p) {
        stv__fig_fail(f, STV_ERR_NOMEM, "figure: out of memory for %zu points", n);
        return NULL;
    }
    memcpy(p, v, n * sizeof *v);
    return p;
}

/* Grows an array of elements of size sz; returns 0 on failure. */
static int grow(stv_figure *f, void **arr, size_t *cap, size_t need, size_t sz)
{
    if (need <= *cap) return 1;
    size_t c = *cap ? *cap * 2 : 8;
    while (c < need) c *= 2;
    void *p = realloc(*arr, c * sz);
    if (!p) {
        stv__fig_fail(f, STV_ERR_NOMEM, "figure: out of memory");
        return 0;
    }
    *arr = p;
    *cap = c;
    return 1;
}

static int color_is_default(stv_color c)
{
    return c.r == 0 && c.g == 0 && c.b == 0 && c.a == 0;
}

stv_color stv_color_cycle(int i)
{
    static const unsigned hex[10] = {0x1f77b4, 0xff7f0e, 0x2ca02c, 0xd62728, 0x9467bd,
                                     0x8c564b, 0xe377c2, 0x7f7f7f, 0xbcbd22, 0x17becf};
    i %= 10;
    if (i < 0) i += 10;
    return STV_RGB(hex[i]);
}

stv_color stv_color_mix(stv_color a, stv_color b, float t)
{
    return (stv_color){a.r + (b.r - a.r) * t, a.g + (b.g - a.g) * t, a.b + (b.b - a.b) * t,
                       a.a + (b.a - a.a) * t};
}

/* viridis sampled at 17 points (from matplotlib's table). */
static const float viridis[17][3] = {
    {0.2670f, 0.0049f, 0.3294f}, {0.2823f, 0.0950f, 0.4173f}, {0.2788f, 0.1755f, 0.4834f},
    {0.2590f, 0.2515f, 0.5247f}, {0.2297f, 0.3224f, 0.5457f}, {0.1994f, 0.3876f, 0.5546f},
    {0.1727f, 0.4488f, 0.5579f}, {0.1490f, 0.5081f, 0.5573f}, {0.1276f, 0.5669f, 0.5506f},
    {0.1206f, 0.6258f, 0.5335f}, {0.1579f, 0.6838f, 0.5017f}, {0.2461f, 0.7389f, 0.4520f},
    {0.3692f, 0.7889f, 0.3829f}, {0.5160f, 0.8312f, 0.2943f}, {0.6785f, 0.8637f, 0.1895f},
    {0.8456f, 0.8873f, 0.0997f}, {0.9932f, 0.9062f, 0.1439f},
};

static stv_color viridis_at(float t)
{
    float s = t * 16.0f;
    int i = (int)s;
    if (i >= 16) i = 15;
    if (i < 0) i = 0;
    float u = s - (float)i;
    return (stv_color){viridis[i][0] + (viridis[i + 1][0] - viridis[i][0]) * u,
                       viridis[i][1] + (viridis[i + 1][1] - viridis[i][1]) * u,
                       viridis[i][2] + (viridis[i + 1][2] - viridis[i][2]) * u, 1.0f};
}

stv_color stv_palette_color(stv_palette p, int i, int n)
{
    float t = n <= 1 ? 0.5f : (float)i / (float)(n - 1);
    if (t < 0) t = 0;
    if (t > 1) t = 1;
    if (p == STV_PALETTE_DIVERGING) {
        /* blue -> dark grey -> red: the nominal (middle) curve stays dark. */
        stv_color lo = STV_RGB(0x2166ac), mid = STV_RGB(0x404040), hi = STV_RGB(0xb2182b);
        return t < 0.5f ? stv_color_mix(lo, mid, t * 2) : stv_color_mix(mid, hi, (t - 0.5f) * 2);
    }
    /* The last 15% of viridis is too pale on white. */
    return viridis_at(t * 0.85f);
}

/* ---------------------------------------------------------------- figure */

int stv_figure_create(stv_figure **out, const stv_figure_desc *d, stv_error *err)
{
    *out = NULL;
    stv_figure_desc z = {0};
    if (!d) d = &z;
    int w = d->width ? d->width : 1600, h = d->height ? d->height : 1000;
    if (w < 16 || h < 16 || w > 8192 || h > 8192)
        return stv_error_set(err, STV_ERR_INPUT, "figure: size %dx%d out of range 16..8192", w, h);
    int rows = d->rows ? d->rows : 1, cols = d->cols ? d->cols : 1;
    if (rows < 1 || cols < 1 || rows > 8 || cols > 8)
        return stv_error_set(err, STV_ERR_INPUT, "figure: grid %dx%d out of range 1..8", rows,
                             cols);
    if (!(d->dpi >= 0) || d->dpi > 2000 || !(d->font_size >= 0) || d->font_size > 200)
        return stv_error_set(err, STV_ERR_INPUT, "figure: dpi or font size out of range");
    stv_figure *f = calloc(1, sizeof *f);
    if (!f) return stv_error_set(err, STV_ERR_NOMEM, "figure: out of memory");
    f->width = w;
    f->height = h;
    f->dpi = d->dpi > 0 ? d->dpi : fminf((float)w / 8.0f, (float)h / 5.0f);
    f->font_size = d->font_size > 0 ? d->font_size : 10.0f;
    f->rows = rows;
    f->cols = cols;
    f->background = color_is_default(d->background) ? STV_WHITE : d->background;
    f->title = dup_str(f, d->title);
    f->footer = dup_str(f, d->footer);
    f->source = dup_str(f, d->source);
    if (f->err.code) {
        stv_figure_free(f);
        return stv_error_set(err, STV_ERR_NOMEM, "figure: out of memory");
    }
    *out = f;
    return 0;
}

stv_figure *stv_figure_new(const stv_figure_desc *d)
{
    stv_figure *f;
    stv_figure_create(&f, d, NULL);
    return f;
}

static void free_axis(stv__axis *a)
{
    free(a->label);
    for (size_t i = 0; i < a->n_tick_labels; i++) free(a->tick_labels[i]);
    free(a->tick_labels);
}

static void free_shape(stv__shape *s)
{
    free(s->text);
    free(s->x);
    free(s->y);
}

void stv_figure_free(stv_figure *f)
{
    if (!f) return;
    for (size_t i = 0; i < f->n_axes; i++) {
        stv_axes *a = f->axes[i];
        free(a->title);
        free(a->legend_title);
        free_axis(&a->x);
        free_axis(&a->y);
        free_axis(&a->y2);
        for (size_t k = 0; k < a->n_series; k++) {
            free(a->series[k].label);
            free(a->series[k].x);
            free(a->series[k].y);
            free(a->series[k].y_lo);
        }
        free(a->series);
        for (size_t k = 0; k < a->n_shapes; k++) free_shape(&a->shapes[k]);
        free(a->shapes);
        free(a);
    }
    free(f->axes);
    for (size_t k = 0; k < f->n_texts; k++) free_shape(&f->texts[k]);
    free(f->texts);
    free(f->title);
    free(f->footer);
    free(f->source);
    free(f);
}

int stv_figure_status(const stv_figure *f, stv_error *err)
{
    if (!f) return stv_error_set(err, STV_ERR_INPUT, "figure: NULL");
    if (f->err.code) return stv_error_set(err, f->err.code, "%s", f->err.msg);
    return 0;
}

int stv_figure_width(const stv_figure *f)
{
    return f ? f->width : 0;
}
int stv_figure_height(const stv_figure *f)
{
    return f ? f->height : 0;
}
float stv_figure_dpi(const stv_figure *f)
{
    return f ? f->dpi : 0;
}
const char *stv_figure_title(const stv_figure *f)
{
    return f ? f->title : NULL;
}
const char *stv_figure_source(const stv_figure *f)
{
    return f ? f->source : NULL;
}

/* ------------------------------------------------------------------ axes */

static void copy_axis(stv_figure *f, stv__axis *a, const stv_axis_desc *d)
{
    a->label = dup_str(f, d->label);
    a->scale = d->scale == STV_SCALE_LOG ? STV_SCALE_LOG : STV_SCALE_LINEAR;
    if (d->fixed) {
        a->fixed_lo = a->fixed_hi = 1;
        a->lo = d->min;
        a->hi = d->max;
        if (!isfinite(d->min) || !isfinite(d->max))
            stv__fig_fail(f, STV_ERR_INPUT, "axes: fixed limits must be finite");
        if (a->scale == STV_SCALE_LOG && (d->min <= 0 || d->max <= 0))
            stv__fig_fail(f, STV_ERR_INPUT, "axes: log limits must be > 0");
    }
    a->include_zero = d->include_zero;
    a->margin = d->margin == 0 ? -2 : d->margin < 0 ? 0 : d->margin; /* -2: default */
    a->no_grid = d->no_grid;
    a->enabled = d->enabled || d->label;
    if (d->tick_labels && d->n_tick_labels) {
        a->tick_labels = calloc(d->n_tick_labels, sizeof *a->tick_labels);
        if (!a->tick_labels) {
            stv__fig_fail(f, STV_ERR_NOMEM, "axes: out of memory");
            return;
        }
        a->n_tick_labels = d->n_tick_labels;
        for (size_t i = 0; i < d->n_tick_labels; i++)
            a->tick_labels[i] = dup_str(f, d->tick_labels[i] ? d->tick_labels[i] : "");
    }
}

stv_axes *stv_fig_axes(stv_figure *f, int row, int col, const stv_axes_desc *d)
{
    if (!f) return NULL;
    if (row < 0 || col < 0 || row >= f->rows || col >= f->cols) {
        stv__fig_fail(f, STV_ERR_INPUT, "axes: cell (%d, %d) outside the %dx%d grid", row, col,
                      f->rows, f->cols);
        return NULL;
    }
    for (size_t i = 0; i < f->n_axes; i++)
        if (f->axes[i]->row == row && f->axes[i]->col == col) return f->axes[i];
    stv_axes_desc z = {0};
    if (!d) d = &z;
    if (!grow(f, (void **)&f->axes, &f->cap_axes, f->n_axes + 1, sizeof *f->axes)) return NULL;
    stv_axes *a = calloc(1, sizeof *a);
    if (!a) {
        stv__fig_fail(f, STV_ERR_NOMEM, "axes: out of memory");
        return NULL;
    }
    a->fig = f;
    a->index = (int)f->n_axes;
    a->row = row;
    a->col = col;
    a->rowspan = d->rowspan > 0 ? d->rowspan : 1;
    a->colspan = d->colspan > 0 ? d->colspan : 1;
    if (row + a->rowspan > f->rows) a->rowspan = f->rows - row;
    if (col + a->colspan > f->cols) a->colspan = f->cols - col;
    a->title = dup_str(f, d->title);
    a->legend = d->legend;
    a->legend_title = dup_str(f, d->legend_title);
    a->legend_columns = d->legend_columns;
    a->frameless = d->frameless;
    a->equal_aspect = d->equal_aspect;
    copy_axis(f, &a->x, &d->x);
    copy_axis(f, &a->y, &d->y);
    copy_axis(f, &a->y2, &d->y2);
    f->axes[f->n_axes++] = a;
    return a;
}

static int set_lim(stv_axes *ax, stv__axis *a, double lo, double hi)
{
    if (!ax) return STV_ERR_INPUT;
    if (isinf(lo) || isinf(hi))
        return stv__fig_fail(ax->fig, STV_ERR_INPUT, "axes: infinite limit");
    if (a->scale == STV_SCALE_LOG && ((!isnan(lo) && lo <= 0) || (!isnan(hi) && hi <= 0)))
        return stv__fig_fail(ax->fig, STV_ERR_INPUT, "axes: log limits must be > 0");
    a->fixed_lo = !isnan(lo);
    a->fixed_hi = !isnan(hi);
    a->lo = lo;
    a->hi = hi;
    return 0;
}

int stv_axes_xlim(stv_axes *ax, double lo, double hi)
{
    return ax ? set_lim(ax, &ax->x, lo, hi) : STV_ERR_INPUT;
}
int stv_axes_ylim(stv_axes *ax, double lo, double hi)
{
    return ax ? set_lim(ax, &ax->y, lo, hi) : STV_ERR_INPUT;
}
int stv_axes_y2lim(stv_axes *ax, double lo, double hi)
{
    if (!ax) return STV_ERR_INPUT;
    ax->y2.enabled = 1;
    return set_lim(ax, &ax->y2, lo, hi);
}

/* ---------------------------------------------------------------- series */

static stv__series *new_series(stv_axes *ax, int kind, const char *label, stv_color color, int y2)
{
    stv_figure *f = ax->fig;
    if (!grow(f, (void **)&ax->series, &ax->cap_series, ax->n_series + 1, sizeof *ax->series))
        return NULL;
    stv__series *s = &ax->series[ax->n_series];
    memset(s, 0, sizeof *s);
    s->kind = kind;
    s->label = dup_str(f, label);
    if (label && !s->label) return NULL;
    if (color_is_default(color) && kind != STV__HLINE && kind != STV__VLINE)
        color = stv_color_cycle(ax->cycle++);
    s->color = color;
    s->y2 = y2;
    if (y2) ax->y2.enabled = 1;
    ax->n_series++;
    return s;
}

static int check_points(stv_axes *ax, const double *x, const double *y, size_t n)
{
    if (!ax) return STV_ERR_INPUT;
    if (n && (!x || !y))
        return stv__fig_fail(ax->fig, STV_ERR_INPUT, "series: NULL data with n = %zu", n);
    return 0;
}

int stv_fig_line(stv_axes *ax, const double *x, const double *y, size_t n, const stv_line_desc *d)
{
    int rc = check_points(ax, x, y, n);
    if (rc) return rc;
    stv_line_desc z = {0};
    if (!d) d = &z;
    stv__series *s = new_series(ax, STV__LINE, d->label, d->color, d->y2);
    if (!s) return ax->fig->err.code;
    s->width = d->width > 0 ? d->width : 1.5f;
    s->dash = d->dash;
    s->marker = d->marker;
    s->marker_size = d->marker_size > 0 ? d->marker_size : 6.0f;
    s->mark_every = d->mark_every > 0 ? d->mark_every : 1;
    s->z = d->z;
    if (d->alpha > 0 && d->alpha < 1) s->color.a *= d->alpha;
    s->n = n;
    s->x = dup_doubles(ax->fig, x, n);
    s->y = dup_doubles(ax->fig, y, n);
    return ax->fig->err.code;
}

int stv_fig_scatter(stv_axes *ax, const double *x, const double *y, size_t n,
                    const stv_scatter_desc *d)
{
    int rc = check_points(ax, x, y, n);
    if (rc) return rc;
    stv_scatter_desc z = {0};
    if (!d) d = &z;
    stv__series *s = new_series(ax, STV__SCATTER, d->label, d->color, d->y2);
    if (!s) return ax->fig->err.code;
    s->marker = d->marker ? d->marker : STV_MARKER_CIRCLE;
    s->marker_size = d->size > 0 ? d->size : 7.0f;
    s->edge_width = d->edge_width > 0 ? d->edge_width
                    : (s->marker == STV_MARKER_CROSS || s->marker == STV_MARKER_PLUS || d->hollow)
                        ? 1.5f
                        : 0;
    s->hollow = d->hollow;
    s->dash = STV_DASH_NONE;
    s->mark_every = 1;
    s->z = d->z;
    s->n = n;
    s->x = dup_doubles(ax->fig, x, n);
    s->y = dup_doubles(ax->fig, y, n);
    return ax->fig->err.code;
}

int stv_fig_stem(stv_axes *ax, const double *x, const double *y, size_t n, const stv_stem_desc *d)
{
    int rc = check_points(ax, x, y, n);
    if (rc) return rc;
    stv_stem_desc z = {0};
    if (!d) d = &z;
    stv__series *s = new_series(ax, STV__STEM, d->label, d->color, d->y2);
    if (!s) return ax->fig->err.code;
    s->width = d->width > 0 ? d->width : 1.5f;
    s->marker = d->marker ? d->marker : STV_MARKER_CIRCLE;
    s->marker_size = d->marker_size > 0 ? d->marker_size : 6.0f;
    s->baseline = isfinite(d->baseline) ? d->baseline : 0;
    s->mark_every = 1;
    s->z = d->z;
    s->n = n;
    s->x = dup_doubles(ax->fig, x, n);
    s->y = dup_doubles(ax->fig, y, n);
    return ax->fig->err.code;
}

int stv_fig_bars(stv_axes *ax, const double *y, size_t n, const stv_bar_desc *d)
{
    if (!ax) return STV_ERR_INPUT;
    if (n && !y) return stv__fig_fail(ax->fig, STV_ERR_INPUT, "bars: NULL data");
    stv_bar_desc z = {0};
    if (!d) d = &z;
    stv__series *s = new_series(ax, STV__BARS, d->label, d->color, d->y2);
    if (!s) return ax->fig->err.code;
    s->group_width = d->group_width > 0 && d->group_width <= 1 ? d->group_width : 0.8;
    s->bar_index = ax->n_bars++;
    s->z = d->z;
    s->n = n;
    s->y = dup_doubles(ax->fig, y, n);
    s->x = n ? malloc(n * sizeof *s->x) : NULL;
    if (n && !s->x) return stv__fig_fail(ax->fig, STV_ERR_NOMEM, "bars: out of memory");
    for (size_t i = 0; i < n; i++) s->x[i] = (double)i;
    return ax->fig->err.code;
}

int stv_fig_fill(stv_axes *ax, const double *x, const double *y1, const double *y2, size_t n,
                 const stv_fill_desc *d)
{
    int rc = check_points(ax, x, y1, n);
    if (rc) return rc;
    stv_fill_desc z = {0};
    if (!d) d = &z;
    stv__series *s = new_series(ax, STV__FILL, d->label, d->color, d->y2);
    if (!s) return ax->fig->err.code;
    s->color.a *= d->alpha > 0 && d->alpha <= 1 ? d->alpha : 0.25f;
    s->z = d->z ? d->z : -1;
    s->n = n;
    s->x = dup_doubles(ax->fig, x, n);
    s->y = dup_doubles(ax->fig, y1, n);
    s->y_lo = dup_doubles(ax->fig, y2, n);
    return ax->fig->err.code;
}

static int ref_line(stv_axes *ax, int kind, double v, const stv_line_desc *d)
{
    if (!ax) return STV_ERR_INPUT;
    stv_line_desc z = {0};
    if (!d) d = &z;
    stv__series *s = new_series(ax, kind, d->label, d->color, d->y2);
    if (!s) return ax->fig->err.code;
    if (color_is_default(s->color)) s->color = STV_GRAY;
    s->width = d->width > 0 ? d->width : 1.0f;
    s->dash = d->dash; /* zero is solid, as everywhere */
    s->z = d->z;
    s->n = 1;
    s->x = dup_doubles(ax->fig, &v, 1);
    s->y = dup_doubles(ax->fig, &v, 1);
    return ax->fig->err.code;
}

int stv_fig_hline(stv_axes *ax, double y, const stv_line_desc *d)
{
    return ref_line(ax, STV__HLINE, y, d);
}
int stv_fig_vline(stv_axes *ax, double x, const stv_line_desc *d)
{
    return ref_line(ax, STV__VLINE, x, d);
}

/* ------------------------------------------------ annotations and shapes */

static stv__shape *new_shape_in(stv_figure *f, stv__shape **arr, size_t *n, size_t *cap, int kind)
{
    if (!grow(f, (void **)arr, cap, *n + 1, sizeof **arr)) return NULL;
    stv__shape *s = &(*arr)[(*n)++];
    memset(s, 0, sizeof *s);
    s->kind = kind;
    return s;
}

static stv__shape *new_shape(stv_axes *ax, int kind, const stv_shape_desc *d)
{
    stv__shape *s = new_shape_in(ax->fig, &ax->shapes, &ax->n_shapes, &ax->cap_shapes, kind);
    if (!s) return NULL;
    stv_shape_desc z = {0};
    s->d = d ? *d : z;
    if (color_is_default(s->d.color)) s->d.color = STV__INK;
    if (s->d.width == 0) s->d.width = 1.25f;
    if (s->d.head <= 0) s->d.head = 8.0f;
    if (s->d.heads != 2) s->d.heads = 1;
    if (s->d.coils <= 0) s->d.coils = 6;
    if (s->d.size <= 0) s->d.size = 14.0f;
    if (s->d.y2) ax->y2.enabled = 1;
    return s;
}

static int check_finite(stv_axes *ax, const double *v, int n)
{
    for (int i = 0; i < n; i++)
        if (!isfinite(v[i]))
            return stv__fig_fail(ax->fig, STV_ERR_INPUT, "shape: non-finite coordinate");
    return 0;
}

static int shape_pts(stv_axes *ax, int kind, const stv_shape_desc *d, const double *p, int np)
{
    if (!ax) return STV_ERR_INPUT;
    int rc = check_finite(ax, p, np);
    if (rc) return rc;
    stv__shape *s = new_shape(ax, kind, d);
    if (!s) return ax->fig->err.code;
    memcpy(s->p, p, (size_t)np * sizeof *p);
    return 0;
}

static void text_defaults(stv_text_desc *t, const stv_text_desc *d)
{
    stv_text_desc z = {0};
    *t = d ? *d : z;
    if (color_is_default(t->color)) t->color = STV__INK;
}

int stv_fig_text(stv_axes *ax, double x, double y, const char *text, const stv_text_desc *d)
{
    if (!ax) return STV_ERR_INPUT;
    if (!text) return stv__fig_fail(ax->fig, STV_ERR_INPUT, "text: NULL string");
    double p[2] = {x, y};
    int rc = check_finite(ax, p, 2);
    if (rc) return rc;
    stv__shape *s = new_shape(ax, STV__TEXT, NULL);
    if (!s) return ax->fig->err.code;
    text_defaults(&s->t, d);
    s->d.coord = s->t.coord;
    s->d.y2 = s->t.y2;
    s->d.clip = s->t.clip;
    s->p[0] = x;
    s->p[1] = y;
    s->text = dup_str(ax->fig, text);
    return ax->fig->err.code;
}

int stv_fig_figtext(stv_figure *f, double x, double y, const char *text, const stv_text_desc *d)
{
    if (!f) return STV_ERR_INPUT;
    if (!text || !isfinite(x) || !isfinite(y))
        return stv__fig_fail(f, STV_ERR_INPUT, "figtext: bad argument");
    stv__shape *s = new_shape_in(f, &f->texts, &f->n_texts, &f->cap_texts, STV__TEXT);
    if (!s) return f->err.code;
    text_defaults(&s->t, d);
    s->t.coord = STV_COORD_PIXEL;
    s->p[0] = x;
    s->p[1] = y;
    s->text = dup_str(f, text);
    return f->err.code;
}

int stv_fig_segment(stv_axes *ax, double x0, double y0, double x1, double y1,
                    const stv_shape_desc *d)
{
    return shape_pts(ax, STV__SEGMENT, d, (double[]){x0, y0, x1, y1}, 4);
}

int stv_fig_arrow(stv_axes *ax, double x0, double y0, double x1, double y1, const stv_shape_desc *d)
{
    return shape_pts(ax, STV__ARROW, d, (double[]){x0, y0, x1, y1}, 4);
}

int stv_fig_arc_arrow(stv_axes *ax, double cx, double cy, double r, double a0, double a1,
                      const stv_shape_desc *d)
{
    return shape_pts(ax, STV__ARC, d, (double[]){cx, cy, r, a0, a1}, 5);
}

int stv_fig_rect(stv_axes *ax, double x, double y, double w, double h, const stv_shape_desc *d)
{
    return shape_pts(ax, STV__RECT, d, (double[]){x, y, w, h}, 4);
}

int stv_fig_circle(stv_axes *ax, double cx, double cy, double r, const stv_shape_desc *d)
{
    return shape_pts(ax, STV__CIRCLE, d, (double[]){cx, cy, r}, 3);
}

int stv_fig_spring(stv_axes *ax, double x0, double y0, double x1, double y1,
                   const stv_shape_desc *d)
{
    return shape_pts(ax, STV__SPRING, d, (double[]){x0, y0, x1, y1}, 4);
}

int stv_fig_damper(stv_axes *ax, double x0, double y0, double x1, double y1,
                   const stv_shape_desc *d)
{
    return shape_pts(ax, STV__DAMPER, d, (double[]){x0, y0, x1, y1}, 4);
}

int stv_fig_ground(stv_axes *ax, double x0, double x1, double y, const stv_shape_desc *d)
{
    return shape_pts(ax, STV__GROUND, d, (double[]){x0, x1, y}, 3);
}

int stv_fig_polygon(stv_axes *ax, const double *x, const double *y, size_t n,
                    const stv_shape_desc *d)
{
    int rc = check_points(ax, x, y, n);
    if (rc) return rc;
    if (n < 3) return stv__fig_fail(ax->fig, STV_ERR_INPUT, "polygon: needs >= 3 points");
    if ((rc = check_finite(ax, x, (int)n)) || (rc = check_finite(ax, y, (int)n))) return rc;
    stv__shape *s = new_shape(ax, STV__POLYGON, d);
    if (!s) return ax->fig->err.code;
    s->n = n;
    s->x = dup_doubles(ax->fig, x, n);
    s->y = dup_doubles(ax->fig, y, n);
    return ax->fig->err.code;
}
