/* figure.h: a figure as plain data (panels, series, labels, shapes), its
 * builder functions, and the computed layout (ticks, label boxes) as data.
 *
 * A figure knows nothing of vehicles and nothing of OpenGL: build it, test it,
 * hand it to a renderer (stv/render.h). The figure owns copies of everything
 * given to it, so builders may free their arrays right after each call.
 *
 * Quick tour:
 *
 *     stv_figure *f = stv_figure_new(&(stv_figure_desc){
 *         .width = 1600, .height = 1000, .rows = 2, .cols = 1,
 *         .title = "Amplitude vs frequency", .footer = "Thesis car",
 *         .source = digest });
 *     stv_axes *top = stv_fig_axes(f, 0, 0, &(stv_axes_desc){
 *         .x = { .label = "f [Hz]", .scale = STV_SCALE_LOG },
 *         .y = { .label = "|y/u| [-]" } });
 *     stv_fig_line(top, hz, amp, n, &(stv_line_desc){
 *         .label = "bounce", .color = STV_GREEN });
 *     ...
 *     if (stv_figure_status(f, &err)) ...;   // sticky builder errors
 *     stv_render_png_file(r, f, "fig11.png", &err);
 *     stv_figure_free(f);
 *
 * Conventions
 * - Every *_desc struct: zero means default (each field's comment says the
 *   default). Pass them as compound literals; NULL means all defaults.
 * - Sizes given in points (line widths, font sizes, marker sizes, arrow heads)
 *   are 1/72 inch at the figure's dpi. The default dpi makes any figure
 *   behave like an 8 x 5 inch figure: dpi = min(width / 8, height / 5), so a
 *   1600 x 1000 figure has 200 dpi and a 10 pt label is 27.8 px tall, the
 *   same proportions as matplotlib's savefig(dpi=200) of figsize=(8, 5).
 * - Pixel coordinates: origin at the figure's top-left corner, y down.
 * - Builders never fail loudly: on a bad argument or a failed allocation they
 *   return non-zero and the figure remembers the first error (sticky, like
 *   stv_buf). Check once with stv_figure_status() before rendering; the
 *   renderer refuses a failed figure. All builders accept a NULL axes or
 *   figure as a harmless no-op that returns STV_ERR_INPUT, so a chain of
 *   calls after one failed stv_fig_axes() does not crash.
 * - Text markup (labels, titles, annotations): UTF-8 (ω θ ζ μ ² ...), and
 *   `_` / `^` make the next character, or the {braced group}, a subscript /
 *   superscript: "k_F", "k_{F,r}", "ω^2", "10^{-3}". A backslash escapes:
 *   "\\_" is a literal underscore. The footer and the legend-free `raw` text
 *   option are drawn literally (vehicle names may contain underscores).
 * - Data may contain NaN or +-inf: the curve has a gap there. Values <= 0 on
 *   a log axis are gaps too. Huge values are clipped to the plot area.
 */
#ifndef STV_FIGURE_H
#define STV_FIGURE_H

#include <stddef.h>
#include <stdint.h>

#include "stv/error.h"

/* ---------------------------------------------------------------- colours */

/* Straight (not premultiplied) RGBA in 0..1. The all-zero colour {0,0,0,0}
 * means "default" in every desc; opaque black is STV_BLACK. */
typedef struct stv_color {
    float r, g, b, a;
} stv_color;

/* 0xRRGGBB as an opaque colour, and with an alpha. */
#define STV_RGB(hex)                                                                               \
    ((stv_color){((hex) >> 16 & 255) / 255.0f, ((hex) >> 8 & 255) / 255.0f, ((hex)&255) / 255.0f,  \
                 1.0f})
#define STV_RGBA(hex, alpha)                                                                       \
    ((stv_color){((hex) >> 16 & 255) / 255.0f, ((hex) >> 8 & 255) / 255.0f, ((hex)&255) / 255.0f,  \
                 (alpha)})

/* The study's named colours (the thesis: bounce green, pitch blue, absorber
 * red), matplotlib's tab10 shades, so figures look familiar. */
#define STV_GREEN    STV_RGB(0x2ca02c) /* bounce */
#define STV_BLUE     STV_RGB(0x1f77b4) /* pitch */
#define STV_RED      STV_RGB(0xd62728) /* absorber */
#define STV_ORANGE   STV_RGB(0xff7f0e)
#define STV_PURPLE   STV_RGB(0x9467bd)
#define STV_BROWN    STV_RGB(0x8c564b)
#define STV_PINK     STV_RGB(0xe377c2)
#define STV_GRAY     STV_RGB(0x7f7f7f)
#define STV_OLIVE    STV_RGB(0xbcbd22)
#define STV_CYAN     STV_RGB(0x17becf)
#define STV_BLACK    STV_RGB(0x000000)
#define STV_WHITE    STV_RGB(0xffffff)
#define STV_BOUNCE   STV_GREEN
#define STV_PITCH    STV_BLUE
#define STV_ABSORBER STV_RED

/* The i-th colour of the default cycle (tab10 order: blue, orange, green,
 * red, purple, ...), i taken modulo 10. Series without a colour get these in
 * the order they were added to their axes. */
stv_color stv_color_cycle(int i);

typedef enum stv_palette {
    STV_PALETTE_DEFAULT = 0, /* = STV_PALETTE_VIRIDIS */
    STV_PALETTE_VIRIDIS,     /* sequential, dark purple -> yellow-green; the
                                pale yellow end is left out so every colour
                                reads on white */
    STV_PALETTE_DIVERGING,   /* blue -> dark grey -> red, for levels below /
                                at / above a nominal value */
} stv_palette;

/* Colour i of n evenly spaced colours of a palette (i in 0..n-1; n = 1 gives
 * the middle colour). Use for perturbation families: level i of n. */
stv_color stv_palette_color(stv_palette p, int i, int n);

/* Linear mix: t = 0 gives a, t = 1 gives b. */
stv_color stv_color_mix(stv_color a, stv_color b, float t);

/* ---------------------------------------------------------------- figure */

typedef struct stv_figure stv_figure;
typedef struct stv_axes stv_axes;

typedef struct stv_figure_desc {
    int width, height;    /* pixels; default 1600 x 1000; 16..8192 each */
    float dpi;            /* pixels per inch for point sizes; default
                             min(width / 8, height / 5) */
    const char *title;    /* figure title (markup), top centre; NULL = none */
    const char *footer;   /* subtitle line at the bottom (raw text, the
                             vehicle's name goes here); NULL = none */
    const char *source;   /* PNG "Source" text chunk, e.g. the config
                             digest; NULL = none */
    int rows, cols;       /* panel grid; default 1 x 1 */
    float font_size;      /* base font size in points; default 10; titles
                             are 1.2x, the figure title 1.4x */
    stv_color background; /* default white */
} stv_figure_desc;

/* A new empty figure (copies every string of d), or NULL if out of memory or
 * d is invalid (size out of range, rows/cols out of 1..8). Free with
 * stv_figure_free(). */
stv_figure *stv_figure_new(const stv_figure_desc *d);

/* Like stv_figure_new, with the reason in err on failure. */
int stv_figure_create(stv_figure **out, const stv_figure_desc *d, stv_error *err);

/* Frees the figure and every copy it holds; NULL is a harmless no-op. */
void stv_figure_free(stv_figure *f);

/* 0 if every builder call so far succeeded; otherwise the first failure's
 * code, with its message copied to err (if not NULL). */
int stv_figure_status(const stv_figure *f, stv_error *err);

/* Figure size in pixels and effective dpi (after defaults). */
int stv_figure_width(const stv_figure *f);
int stv_figure_height(const stv_figure *f);
float stv_figure_dpi(const stv_figure *f);
const char *stv_figure_title(const stv_figure *f);  /* NULL if none */
const char *stv_figure_source(const stv_figure *f); /* NULL if none */

/* ------------------------------------------------------------------ axes */

typedef enum stv_scale {
    STV_SCALE_DEFAULT = 0, /* = linear */
    STV_SCALE_LINEAR,
    STV_SCALE_LOG, /* base 10; ticks at decades (and 2, 5 within a
                      short range); values <= 0 are gaps */
} stv_scale;

/* One axis (x, left y, or the optional right y2). Limits: leave min and max
 * both 0 for automatic limits; set `.fixed = 1` to use min/max as given
 * (min > max gives a reversed axis). With automatic limits the data range
 * (plus a 5% margin on y, and on x unless every series is a line or fill) is
 * used; ticks are "nice" (1, 2, 2.5, 5 x 10^k) and chosen so labels never
 * overlap. */
typedef struct stv_axis_desc {
    const char *label;              /* markup with units, e.g. "θ [rad]"; NULL = none */
    stv_scale scale;                /* default linear */
    int fixed;                      /* 1: use min/max as the limits */
    double min, max;                /* limits when fixed */
    int include_zero;               /* 1: automatic limits always include 0 */
    double margin;                  /* automatic-limit margin as a fraction of the
                                       range; default 0.05 (y) / see above (x); a
                                       negative value means no margin */
    int no_grid;                    /* 1: no grid lines along this axis */
    const char *const *tick_labels; /* categorical: label i at value i
                              (0..n_tick_labels-1), e.g. mode components */
    size_t n_tick_labels;
    int enabled; /* y2 only: 1 turns the right axis on (it also
                    turns on when a series is added to it or it
                    has a label) */
} stv_axis_desc;

typedef enum stv_legend_pos {
    STV_LEGEND_BEST = 0, /* inside, where it hides the least data; if
                            every spot hides much, outside right */
    STV_LEGEND_NONE,     /* no legend even if series have labels */
    STV_LEGEND_UPPER_RIGHT,
    STV_LEGEND_UPPER_LEFT,
    STV_LEGEND_LOWER_LEFT,
    STV_LEGEND_LOWER_RIGHT,
    STV_LEGEND_OUTSIDE_RIGHT,  /* right of the plot area (the panel shrinks) */
    STV_LEGEND_OUTSIDE_BOTTOM, /* below the x label, entries in a row */
} stv_legend_pos;

typedef struct stv_axes_desc {
    const char *title;        /* panel title (markup) above the plot area */
    stv_axis_desc x, y, y2;   /* y2: optional second y axis on the right */
    stv_legend_pos legend;    /* default best */
    const char *legend_title; /* optional heading inside the legend box */
    int legend_columns;       /* default 1 (OUTSIDE_BOTTOM: as many as fit) */
    int frameless;            /* 1: no frame, ticks, grid or labels: a canvas
                                 for drawings (the half-vehicle schematic) */
    int equal_aspect;         /* 1: one data unit is as long on x as on y
                                 (limits grow to fit); for schematics and
                                 pole maps */
    int rowspan, colspan;     /* cells covered from (row, col); default 1 */
} stv_axes_desc;

/* The panel at grid cell (row, col), created with d on the first call and
 * returned again (d ignored) on later calls. NULL if out of range or out of
 * memory (the figure records the error). */
stv_axes *stv_fig_axes(stv_figure *f, int row, int col, const stv_axes_desc *d);

/* Set limits after creation; NaN for a side keeps it automatic. Return 0. */
int stv_axes_xlim(stv_axes *ax, double min, double max);
int stv_axes_ylim(stv_axes *ax, double min, double max);
int stv_axes_y2lim(stv_axes *ax, double min, double max);

/* ---------------------------------------------------------------- series */

typedef enum stv_dash {
    STV_DASH_SOLID = 0,
    STV_DASH_DASHED, /* 3.7 on, 1.6 off (x width), as matplotlib */
    STV_DASH_DOTTED,
    STV_DASH_DASHDOT,
    STV_DASH_NONE, /* no line: markers only */
} stv_dash;

typedef enum stv_marker {
    STV_MARKER_NONE = 0,
    STV_MARKER_CIRCLE,
    STV_MARKER_SQUARE,
    STV_MARKER_DIAMOND,
    STV_MARKER_TRIANGLE,
    STV_MARKER_CROSS, /* x: the pole marker */
    STV_MARKER_PLUS,
} stv_marker;

typedef struct stv_line_desc {
    const char *label; /* legend entry (markup); NULL = not in legend */
    stv_color color;   /* default: next colour of the cycle */
    float width;       /* points; default 1.5 */
    stv_dash dash;     /* default solid */
    stv_marker marker; /* default none */
    float marker_size; /* points (diameter); default 6 */
    int mark_every;    /* marker on every n-th point; default 1 (but
                          markers are thinned so they are >= 1 marker
                          size apart) */
    int y2;            /* 1: against the right y axis */
    float alpha;       /* opacity 0..1 multiplied into color; default 1 */
    int z;             /* drawing order among series of the axes, low
                          first; default 0, ties in insertion order */
} stv_line_desc;

/* A polyline through n points (x[i], y[i]). */
int stv_fig_line(stv_axes *ax, const double *x, const double *y, size_t n, const stv_line_desc *d);

typedef struct stv_scatter_desc {
    const char *label; /* legend entry; NULL = none */
    stv_color color;   /* default: next of the cycle */
    stv_marker marker; /* default circle */
    float size;        /* points (diameter); default 7 */
    float edge_width;  /* points; default 1.5 for cross/plus, 0 else */
    int hollow;        /* 1: outline only */
    int y2;
    int z;
} stv_scatter_desc;

/* Markers at n points (pole maps: .marker = STV_MARKER_CROSS). */
int stv_fig_scatter(stv_axes *ax, const double *x, const double *y, size_t n,
                    const stv_scatter_desc *d);

typedef struct stv_stem_desc {
    const char *label;
    stv_color color;   /* default: next of the cycle */
    float width;       /* stem line width, points; default 1.5 */
    stv_marker marker; /* head marker; default circle */
    float marker_size; /* points; default 6 */
    double baseline;   /* stems start here; default 0 */
    int y2;
    int z;
} stv_stem_desc;

/* Vertical stems from baseline to (x[i], y[i]) with a marker on top. */
int stv_fig_stem(stv_axes *ax, const double *x, const double *y, size_t n, const stv_stem_desc *d);

typedef struct stv_bar_desc {
    const char *label;  /* legend entry, e.g. "real" */
    stv_color color;    /* default: next of the cycle */
    double group_width; /* fraction of the category pitch used by all the
                           bars of a group; default 0.8 */
    int y2;
    int z;
} stv_bar_desc;

/* One bar series: bar i at category i (x = 0..n-1) with height y[i]. The
 * bar series of an axes are grouped: with 3 series (real, imaginary, abs)
 * each category shows 3 adjacent bars. Use .x.tick_labels of the axes for
 * category names ("y", "θ", ...). A baseline at 0 is drawn. */
int stv_fig_bars(stv_axes *ax, const double *y, size_t n, const stv_bar_desc *d);

typedef struct stv_fill_desc {
    const char *label;
    stv_color color; /* default: next of the cycle */
    float alpha;     /* default 0.25 */
    int y2;
    int z; /* default -1: fills go under lines */
} stv_fill_desc;

/* The area between y1 and y2 over x (y2 NULL: between y1 and 0). Gaps
 * (NaN) split it. */
int stv_fig_fill(stv_axes *ax, const double *x, const double *y1, const double *y2, size_t n,
                 const stv_fill_desc *d);

/* Reference lines across the whole plot area (default: grey, 1 pt, solid;
 * pass .dash for dashed). They count for automatic limits. */
int stv_fig_hline(stv_axes *ax, double y, const stv_line_desc *d);
int stv_fig_vline(stv_axes *ax, double x, const stv_line_desc *d);

/* ------------------------------------------------ annotations and shapes */

typedef enum stv_coord {
    STV_COORD_DATA = 0, /* the axes' data coordinates (x, left y or y2) */
    STV_COORD_AXES,     /* 0..1 across the plot area, (0,0) bottom-left */
    STV_COORD_PIXEL,    /* figure pixels, (0,0) top-left, y down */
} stv_coord;

typedef enum stv_align {
    STV_ALIGN_DEFAULT = 0, /* left for h, baseline-centre (middle) for v */
    STV_ALIGN_LEFT,
    STV_ALIGN_CENTER,
    STV_ALIGN_RIGHT,
    STV_ALIGN_TOP,
    STV_ALIGN_MIDDLE,
    STV_ALIGN_BOTTOM,
} stv_align;

typedef struct stv_text_desc {
    stv_coord coord;  /* default data */
    stv_color color;  /* default near-black */
    float size;       /* points; default the figure's font size */
    stv_align halign; /* default left */
    stv_align valign; /* default middle */
    float rotation;   /* degrees counter-clockwise; 0 or 90 are exact */
    int box;          /* 1: white rounded box with a thin border behind */
    int raw;          /* 1: no sub/superscript markup */
    int clip;         /* 1: clipped to the plot area (default: not,
                         so annotations may sit in the margin) */
    int y2;
} stv_text_desc;

int stv_fig_text(stv_axes *ax, double x, double y, const char *text, const stv_text_desc *d);

/* Figure-level text (pixel coordinates), e.g. a note in a corner. */
int stv_fig_figtext(stv_figure *f, double x, double y, const char *text, const stv_text_desc *d);

typedef struct stv_shape_desc {
    stv_coord coord; /* default data */
    stv_color color; /* stroke; default near-black */
    stv_color fill;  /* default none (all zero); rect, circle, polygon */
    float width;     /* stroke width in points; default 1.25; a
                        negative value means no stroke */
    stv_dash dash;   /* default solid */
    float head;      /* arrows: head length in points; default 8 */
    int heads;       /* arrows: 1 = at the end (default), 2 = both
                        ends (dimension arrows) */
    int coils;       /* springs: number of zig-zag peaks; default 6 */
    float size;      /* springs/dampers: zig-zag or cylinder width in
                        points; default 14 */
    int clip;        /* 1: clipped to the plot area */
    int y2;
    int z; /* shapes draw after series; by z, then order */
} stv_shape_desc;

/* Straight segment and arrow from (x0,y0) to (x1,y1). */
int stv_fig_segment(stv_axes *ax, double x0, double y0, double x1, double y1,
                    const stv_shape_desc *d);
int stv_fig_arrow(stv_axes *ax, double x0, double y0, double x1, double y1,
                  const stv_shape_desc *d);

/* Curved arrow on a circle arc around (cx, cy) with radius r (x units, or
 * pixels), from angle a0 to a1 in degrees counter-clockwise; the head is at
 * a1. For a rotation such as θ. */
int stv_fig_arc_arrow(stv_axes *ax, double cx, double cy, double r, double a0, double a1,
                      const stv_shape_desc *d);

/* Axis-aligned rectangle with corner (x, y) (the lower-left corner in data
 * or axes coordinates, the top-left in pixels) and size w x h. */
int stv_fig_rect(stv_axes *ax, double x, double y, double w, double h, const stv_shape_desc *d);

/* Circle at (cx, cy) with radius r in x units (data, axes) or pixels; with
 * unequal x/y scales it is still drawn round (r measured along x). */
int stv_fig_circle(stv_axes *ax, double cx, double cy, double r, const stv_shape_desc *d);

/* Closed polygon (fill and/or stroke) through n points. */
int stv_fig_polygon(stv_axes *ax, const double *x, const double *y, size_t n,
                    const stv_shape_desc *d);

/* Zig-zag spring from (x0,y0) to (x1,y1): straight leads at both ends and
 * .coils peaks of width .size between them. */
int stv_fig_spring(stv_axes *ax, double x0, double y0, double x1, double y1,
                   const stv_shape_desc *d);

/* Dashpot (damper) from (x0,y0) to (x1,y1): a cylinder of width .size open
 * towards (x1,y1) and a piston with rod. */
int stv_fig_damper(stv_axes *ax, double x0, double y0, double x1, double y1,
                   const stv_shape_desc *d);

/* Ground: a line from (x0,y) to (x1,y) with hatching below it. */
int stv_fig_ground(stv_axes *ax, double x0, double x1, double y, const stv_shape_desc *d);

/* ---------------------------------------------------------------- ticks */

#define STV_MAX_TICKS 64

/* Tick values for one axis. */
typedef struct stv_ticks {
    size_t n; /* major ticks, ascending */
    double v[STV_MAX_TICKS];
    size_t n_minor; /* minor ticks (log axes: 2..9 x 10^k) */
    double minor[STV_MAX_TICKS * 2];
    double step;  /* linear: spacing of major ticks;
                     log: decades between major ticks */
    int exponent; /* linear: labels are v / 10^exponent
                     and the axis shows "×10^exponent"
                     (0 when not needed) */
} stv_ticks;

/* Nice linear ticks inside [lo, hi] (order of lo/hi does not matter), at
 * most max_ticks (>= 2) of them, step 1, 2, 2.5 or 5 x 10^k. A zero-width
 * or non-finite range returns a sensible set around it. Returns 0, or
 * STV_ERR_INPUT for max_ticks < 2. */
int stv_ticks_linear(double lo, double hi, int max_ticks, stv_ticks *out);

/* Log ticks inside [lo, hi] (both > 0): major ticks at decades (every k-th
 * decade if there are more than max_ticks), minor ticks at 2..9 x 10^k;
 * when fewer than 2 decades fall inside, 2 and 5 multiples become major. */
int stv_ticks_log(double lo, double hi, int max_ticks, stv_ticks *out);

/* The label of tick value v of t as markup ("0.25", "−3", "10^{-3}", "2"),
 * with the true minus sign; returns the length. */
size_t stv_tick_label(const stv_ticks *t, int log_scale, double v, char *buf, size_t size);

/* Nice automatic limits: [lo, hi] widened by margin (fraction of the range)
 * and made non-degenerate. With log_scale the margin is in decades. */
void stv_auto_limits(double *lo, double *hi, double margin, int log_scale);

/* --------------------------------------------------------------- layout */

/* A rectangle in figure pixels, origin top-left, y down. */
typedef struct stv_rect {
    float x, y, w, h;
} stv_rect;

typedef struct stv_tick_layout {
    double value;       /* data value */
    float pos;          /* pixel position along the axis (x for the x
                           axis, y for y axes) */
    stv_rect label_box; /* the label's ink box; w = 0 if unlabeled */
    char label[48];     /* the label text (markup) */
} stv_tick_layout;

typedef struct stv_axis_layout {
    double lo, hi; /* final limits (lo > hi for a reversed axis) */
    int log;       /* 1 for a log scale */
    int present;   /* 0 for a disabled y2 or a frameless panel */
    size_t n_ticks;
    stv_tick_layout ticks[STV_MAX_TICKS];
    size_t n_minor;
    float minor_pos[STV_MAX_TICKS * 2];
    stv_rect label_box;    /* the axis label; w = 0 if none */
    stv_rect exponent_box; /* the "×10^k" note; w = 0 if none */
} stv_axis_layout;

typedef struct stv_axes_layout {
    stv_rect cell;      /* the grid cell(s) this panel occupies */
    stv_rect plot;      /* the plot area (inside the frame) */
    stv_rect title_box; /* w = 0 if none */
    float title_px;     /* its font size: 1.2 × the font, less if it would not fit */
    stv_axis_layout x, y, y2;
    stv_rect legend_box; /* w = 0 if no legend */
} stv_axes_layout;

/* Where an annotation (stv_fig_text, stv_fig_figtext) is drawn: its ink box
 * (with the white box behind, if any), as the renderer places it. */
typedef struct stv_text_layout {
    stv_rect box;
    int axes;    /* panel index, -1 for a figure-level text */
    int clipped; /* 1: clipped to the panel's plot area */
} stv_text_layout;

typedef struct stv_figure_layout {
    int width, height;
    float dpi, px_per_pt;
    stv_rect title_box;  /* w = 0 if none */
    float title_px;      /* its font size: 1.4 × the font, less if it would not fit */
    stv_rect footer_box; /* w = 0 if none */
    size_t n_axes;       /* panels in creation order */
    stv_axes_layout *axes;
    size_t n_texts; /* annotations, panels' in order, then the figure's */
    stv_text_layout *texts;
} stv_figure_layout;

/* Computes where everything goes, with text measured by the font (a
 * fontconfig pattern such as "DejaVu Sans" or a font file path; NULL =
 * "DejaVu Sans"). The renderer draws exactly this layout. Free with
 * stv_figure_layout_free(). */
int stv_figure_layout_compute(const stv_figure *f, const char *font, stv_figure_layout **out,
                              stv_error *err);
void stv_figure_layout_free(stv_figure_layout *l);

/* Pixel <-> data along one axis of a computed layout (x: horizontal, else
 * vertical); handles log and reversed axes. */
double stv_axis_to_px(const stv_axes_layout *a, char which, double v); /* 'x','y','2' */
double stv_axis_from_px(const stv_axes_layout *a, char which, double px);

/* 1 if any two tick labels of any axis (and the axis labels, titles) of the
 * layout overlap; used by tests, cheap. */
int stv_figure_layout_has_overlap(const stv_figure_layout *l);

/* Every layout rule a figure must keep, for any vehicle: no text outside the
 * canvas, no two texts (titles, tick and axis labels, legends, annotations)
 * overlapping, a legend inside its plot area unless placed outside it, and
 * no annotation over a marker of its panel. Returns the number of problems
 * and describes the first in why (may be NULL). */
int stv_figure_layout_check(const stv_figure *f, const stv_figure_layout *l, char *why, size_t n);

#endif
