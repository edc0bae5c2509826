/* plot.h: internals shared by the files of src/plot (figure data, text,
 * geometry, GL backend seams). Not a public header. */
#ifndef STV_PLOT_INTERNAL_H
#define STV_PLOT_INTERNAL_H

#include <stddef.h>
#include <stdint.h>

#include "stv/buf.h"
#include "stv/error.h"
#include "stv/figure.h"

/* ------------------------------------------------------- figure data */

enum stv__series_kind {
    STV__LINE,
    STV__SCATTER,
    STV__STEM,
    STV__BARS,
    STV__FILL,
    STV__HLINE,
    STV__VLINE
};

typedef struct stv__series {
    int kind;        /* STV__* */
    char *label;     /* owned; NULL = not in legend */
    stv_color color; /* resolved (never the zero default) */
    float width;     /* points */
    stv_dash dash;
    stv_marker marker;
    float marker_size; /* points */
    float edge_width;  /* points (scatter) */
    int hollow;
    int mark_every;
    int y2;
    int z;
    double baseline;    /* stems */
    double group_width; /* bars */
    int bar_index;      /* bars: index of this series among the bars */
    size_t n;
    double *x, *y, *y_lo; /* owned copies; y_lo only for fills (NULL = 0);
                             bars have x = 0..n-1 */
} stv__series;

enum stv__shape_kind {
    STV__TEXT,
    STV__SEGMENT,
    STV__ARROW,
    STV__ARC,
    STV__RECT,
    STV__CIRCLE,
    STV__POLYGON,
    STV__SPRING,
    STV__DAMPER,
    STV__GROUND
};

typedef struct stv__shape {
    int kind;         /* STV__TEXT.. */
    stv_shape_desc d; /* resolved defaults */
    stv_text_desc t;  /* texts */
    char *text;       /* owned */
    double p[6];      /* coordinates, meaning per kind */
    size_t n;         /* polygon */
    double *x, *y;    /* owned */
} stv__shape;

typedef struct stv__axis {
    char *label;
    stv_scale scale;
    int fixed_lo, fixed_hi;
    double lo, hi;
    int include_zero;
    double margin; /* < 0: default */
    int no_grid;
    char **tick_labels; /* owned */
    size_t n_tick_labels;
    int enabled;
} stv__axis;

struct stv_axes {
    stv_figure *fig;
    int index; /* creation order */
    int row, col, rowspan, colspan;
    char *title;
    stv__axis x, y, y2;
    stv_legend_pos legend;
    char *legend_title;
    int legend_columns;
    int frameless, equal_aspect;
    stv__series *series;
    size_t n_series, cap_series;
    stv__shape *shapes;
    size_t n_shapes, cap_shapes;
    int cycle;  /* next default colour */
    int n_bars; /* bar series so far */
};

struct stv_figure {
    int width, height;
    float dpi, font_size;
    char *title, *footer, *source;
    int rows, cols;
    stv_color background;
    stv_axes **axes; /* creation order */
    size_t n_axes, cap_axes;
    stv__shape *texts; /* figure-level texts, pixel coordinates */
    size_t n_texts, cap_texts;
    stv_error err; /* the first error of a builder call, kept until stv_figure_status */
};

int stv__fig_fail(stv_figure *f, int code, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* ----------------------------------------------------- style constants */

/* Proportions in points or in units of the font size, after matplotlib's
 * defaults so our figures read like well-made matplotlib ones. */
#define STV__TICK_LEN_PT      3.5f
#define STV__TICK_PAD_PT      3.5f
#define STV__LABEL_PAD_PT     4.0f
#define STV__TITLE_PAD_PT     6.0f
#define STV__SPINE_PT         0.8f
#define STV__GRID_PT          0.6f
#define STV__INK              STV_RGB(0x262626)
#define STV__GRID_COLOR       STV_RGB(0xdcdcdc)
#define STV__MINOR_GRID_COLOR STV_RGB(0xefefef)

/* ------------------------------------------------------------- text */

typedef struct stv__font stv__font;

typedef struct stv__text_ext {
    float w;       /* advance width, px */
    float ascent;  /* ink above the baseline, px (>= 0) */
    float descent; /* ink below the baseline, px (>= 0) */
} stv__text_ext;

/* A rasterized glyph in the CPU atlas. */
typedef struct stv__glyph {
    int ax, ay, w, h; /* atlas rectangle */
    int left, top;    /* bitmap offset from the pen (top: up) */
} stv__glyph;

int stv__font_open(stv__font **out, const char *pattern, stv_error *err);
void stv__font_close(stv__font *f);

/* Measures markup (raw = 1: literal) at size px. Line metrics (ascent/
 * descent) are the font's, so labels of one axis line up. */
void stv__text_measure(stv__font *f, const char *s, float px, int raw, stv__text_ext *e);

/* Calls fn for every glyph with the pen position (x right, y baseline,
 * both relative to the text origin, y down). Rasterizes into the atlas. */
typedef void (*stv__glyph_fn)(void *ctx, const stv__glyph *g, float pen_x, float pen_y);
int stv__text_glyphs(stv__font *f, const char *s, float px, int raw, stv__glyph_fn fn, void *ctx);

/* The glyphs of a text run without rasterizing, for vector output: glyph
 * index gi of code point cp at size px, pen x from the origin (the exact
 * advance sum) and the baseline y offset dy (y down, whole pixels as the
 * rasterized glyphs). */
typedef void (*stv__run_fn)(void *ctx, uint32_t cp, uint32_t gi, float px, float x, float dy);
void stv__text_run(stv__font *f, const char *s, float px, int raw, stv__run_fn fn, void *ctx);
/* The font file fontconfig found (vector output embeds or names it). */
const char *stv__font_file(const stv__font *f);
/* Its family name ("DejaVu Sans"). */
const char *stv__font_family(const stv__font *f);

/* The CPU atlas (8-bit coverage) and its dirty rows [dirty_y0, dirty_y1). */
typedef struct stv__atlas {
    uint8_t *pixels;
    int w, h;
    int dirty_y0, dirty_y1;
    int shelf_x, shelf_y, shelf_h;
    int generation; /* bumped when the atlas is cleared */
} stv__atlas;
stv__atlas *stv__font_atlas(stv__font *f);
/* Called before the atlas is cleared (full), so pending draws are flushed. */
void stv__font_on_full(stv__font *f, void (*fn)(void *), void *ctx);

/* -------------------------------------------------------- geometry */

typedef struct stv__vtx {
    float x, y, u, v;
    uint8_t c[4];
} stv__vtx;

typedef struct stv__geom {
    stv__vtx *v;
    size_t n, cap;
    int failed;
    float white_u, white_v; /* atlas texel that is fully opaque */
    int smooth_glyphs;      /* a glyph quad in the batch is rotated or off the pixel grid */
    size_t *ramp_runs;      /* vertex ranges [start, end) drawn with the ramp, in pairs */
    size_t n_ramp_runs, cap_ramp_runs;
    size_t triangles; /* statistics */
    int *boxes;       /* glyph quads' pixel boxes x0, y0, x1, y1 (for the PNG encoder) */
    size_t n_boxes, cap_boxes;
} stv__geom;

/* The stroke ramp: a (STV__RAMP_K + 1)^2 alpha texture, clamped to its
 * edge and sampled at the nearest texel, whose texel (i, j) holds
 * 255 (i/K) (j/K). A stroke quad whose coordinates put a = the distance to
 * one rail and b = the distance to the other at texel (aK, bK) gets
 * 255 min(a, 1) min(b, 1): opaque from 1 px inside either rail, fading to 0
 * on it, what a core and two fringes did with three quads, to within
 * 1/(2K) of the coverage (draw.c): within what the vertex colours' 8 bits
 * gave. At K = 32 the thesis fig 6 went RGB (a text pixel 9/255 off its
 * palette colour, against 8); from K = 64 on every figure is indexed. */
#define STV__RAMP_K 255

typedef struct stv__rgba8 {
    uint8_t c[4];
} stv__rgba8;

stv__rgba8 stv__rgba(stv_color c, float alpha);

void stv__tri(stv__geom *g, float x0, float y0, float x1, float y1, float x2, float y2,
              stv__rgba8 c);
/* Axis-aligned rectangle, hard edges (pixel-snapped boxes, spines, ticks). */
void stv__rect(stv__geom *g, float x, float y, float w, float h, stv__rgba8 c);
/* Antialiased stroke of a polyline (xy pairs, px) of width px, with a dash
 * pattern (lengths px, NULL = solid, nd entries) and optional closing. */
void stv__stroke(stv__geom *g, const float *xy, size_t n, float width, stv__rgba8 c,
                 const float *dash, int nd, int closed);
/* The points of the open polyline p[0..n) (xy pairs, px) that stroking
 * keeps, written to out (room for n): every dropped point lies within
 * STV__THIN_TOL_PX of the chord that replaces it, and both ends are kept.
 * Returns how many. */
#define STV__THIN_TOL_PX 0.1f
size_t stv__polyline_thin(const float *p, size_t n, float *out);
/* Antialiased fill of a convex polygon (xy pairs). */
void stv__fill_convex(stv__geom *g, const float *xy, size_t n, stv__rgba8 c);
/* Filled and/or stroked marker centred at (x, y), size px (diameter). */
void stv__marker(stv__geom *g, stv_marker m, float x, float y, float size, stv__rgba8 fill,
                 stv__rgba8 edge, float edge_w);
/* The outline of a marker: a circle (returns 'o', centre and radius in
 * xy[0..2]), a polygon ('p', n points in xy, at most 4) or two strokes
 * ('+': segments xy[0..3] and xy[4..7], width *w), or 0 for none. */
int stv__marker_shape(stv_marker m, float x, float y, float size, float ew, float xy[8], size_t *n,
                      float *w);
/* Textured quad (glyph) with corners p0..p3 and atlas uv rect. */
void stv__quad_uv(stv__geom *g, const float p[8], float u0, float v0, float u1, float v1,
                  stv__rgba8 c);

/* Dash pattern of a style for a line width (px): fills out[], returns count. */
int stv__dash_pattern(stv_dash d, float width_px, float out[4]);

/* ------------------------------------------------------- layout glue */

/* Legend geometry shared by layout (size, placement) and renderer (entries). */
typedef struct stv__legend_metrics {
    float font_px, row_h, handle_w, handle_pad, pad, col_gap, title_h;
    int rows, cols;
    float col_w[16];
    float w, h;
} stv__legend_metrics;
int stv__legend_measure(stv__font *font, const stv_axes *ax, float ppt, float font_pt, int columns,
                        stv__legend_metrics *m);

int stv__layout(const stv_figure *f, stv__font *font, stv_figure_layout **out, stv_error *err);

/* ---------------------------------------------------------- painter */

/* paint.c computes every position (layout, ticks, clipping of data to the
 * plot) and draws through these primitives, all in figure pixels (y down).
 * Three painters consume the same calls: the tessellating one for GL
 * (paint_gl.c: triangles, PNG), cairo's PDF surface (paint_pdf.c) and an
 * SVG writer (paint_svg.c). Strokes have butt ends and mitred joins (a
 * turn sharper than 120 degrees is rounded), as the tessellator draws them. */
typedef struct stv__pen {
    float width;       /* px */
    const float *dash; /* on/off lengths, px; NULL = solid */
    int nd;            /* entries of dash */
    int closed;        /* join the last point to the first */
} stv__pen;

typedef struct stv__painter stv__painter;
typedef struct stv__painter_ops {
    /* Axis-aligned rectangle with hard edges (pixel-snapped grid, spines, ticks). */
    void (*rect)(stv__painter *p, float x, float y, float w, float h, stv__rgba8 c);
    /* Polyline (xy pairs) with the pen. */
    void (*stroke)(stv__painter *p, const float *xy, size_t n, const stv__pen *pen, stv__rgba8 c);
    /* Convex polygon; aa = 0: pieces that tile one area (no edge fringe, so
     * no seams between them). */
    void (*fill)(stv__painter *p, const float *xy, size_t n, stv__rgba8 c, int aa);
    /* Marker centred at (x, y), size px (diameter); see stv__marker_shape. */
    void (*marker)(stv__painter *p, stv_marker m, float x, float y, float size, stv__rgba8 fill,
                   stv__rgba8 edge, float edge_w);
    /* A text run (markup unless raw) at size px, its baseline origin at the
     * whole pixel (x, y), rotated by (cs, sn) counter-clockwise on screen. */
    void (*text)(stv__painter *p, const char *s, float px, int raw, float x, float y, float cs,
                 float sn, stv__rgba8 c);
    /* Drawing is clipped to this rectangle (pixels, top-left origin) until the next call. */
    void (*clip)(stv__painter *p, int x, int y, int w, int h);
} stv__painter_ops;

struct stv__painter {
    const stv__painter_ops *ops;
    stv__font *font; /* measures text (the layout's font) */
    int failed;      /* out of memory: set by paint.c or the painter */
    double text_ms;  /* time spent in text (statistics) */
};

int stv__paint(stv__painter *p, const stv_figure *f, const stv_figure_layout *L, stv_error *err);

/* The tessellating painter: triangles into geom (glyphs from the font's
 * atlas); clip(ctx, ...) sets the scissor (the renderer flushes there). */
typedef struct stv__gl_painter {
    stv__painter base;
    stv__geom *geom;
    void (*clip)(void *ctx, int x, int y, int w, int h);
    void *ctx;
} stv__gl_painter;
void stv__gl_painter_init(stv__gl_painter *gp, stv__geom *g, stv__font *font,
                          void (*clip)(void *ctx, int x, int y, int w, int h), void *ctx);

/* Vector output of one figure, laid out and measured with font: a page of
 * width x height px at dpi (so it prints as large as the PNG), text as
 * text in the font's family at the layout's positions. */
typedef struct stv__vector_desc {
    int dpi;
    const char *title, *software, *source; /* as the PNG's text chunks */
} stv__vector_desc;
int stv__paint_svg(const stv_figure *f, stv__font *font, const stv__vector_desc *d, stv_buf *out,
                   stv_error *err);
int stv__paint_pdf(const stv_figure *f, stv__font *font, const stv__vector_desc *d, stv_buf *out,
                   stv_error *err);

/* For the vector painters (paint_vec.c): lays f out and paints it on p. */
int stv__paint_figure(stv__painter *p, const stv_figure *f, stv_error *err);
/* A marker's outline for a vector painter: a circle ('o': centre and radius
 * in xy[0..2]) or a polygon ('p', *n points in xy) for the painter to fill
 * and edge; 0 when there is nothing more to draw (no marker, or a '+',
 * drawn here as two of the painter's strokes in the edge colour, the
 * fill's when the edge is transparent). */
int stv__vec_marker_outline(stv__painter *p, stv_marker m, float x, float y, float size,
                            stv__rgba8 fill, stv__rgba8 edge, float ew, float xy[8], size_t *n);
/* A glyph of a text run (stv__text_run), its code point made safe for XML. */
typedef struct stv__vglyph {
    uint32_t cp, gi;
    float px, x, dy;
} stv__vglyph;
/* Calls fn for each stretch of a run's glyphs with one size and baseline. */
typedef void (*stv__group_fn)(void *ctx, const stv__vglyph *g, size_t n);
int stv__text_groups(stv__font *f, const char *s, float px, int raw, stv__group_fn fn, void *ctx);
/* Writes cp as UTF-8 into out; returns the byte count (1..4). */
size_t stv__utf8_put(uint32_t cp, char out[4]);

/* --------------------------------------------------------- GL backend */

/* The only seam that knows OSMesa or EGL: make a context current on this
 * thread (rendering goes into FBOs, so no window surface is needed).
 * create is told the bytes the renderer will allocate besides the context
 * (framebuffers, buffers), so a backend whose driver crashes when memory
 * runs out (llvmpipe) can refuse when the address space has no room. */
typedef struct stv__gl_backend {
    const char *name;
    int (*loaded)(void); /* the GL library is loaded (NULL: linked, always) */
    int (*create)(void **ctx, double need, stv_error *err);
    int (*make_current)(void *ctx, stv_error *err);
    void *(*get_proc)(const char *name);
    void (*destroy)(void *ctx);
} stv__gl_backend;

extern const stv__gl_backend stv__gl_backend_default;

/* ------------------------------------------------------------- PNG */

/* Fidelity bound of an indexed PNG against the RGB render: the PSNR over
 * all channels of all pixels, and the largest channel error (of 255) of a
 * pixel inside a glyph box. Below it the PNG is written RGB. */
#define STV__PNG_MIN_PSNR     45.0
#define STV__PNG_MAX_TEXT_ERR 8

/* The distinct colours of an image (open addressing on 0xRRGGBB + 1), kept
 * per renderer so the 1 MB of tables is allocated once. */
typedef struct stv__colour_count {
    uint32_t count, rgb, id;
} stv__colour_count;
typedef struct stv__colours {
    /* the hash table: colour + 1 (0 = empty) and the colour's number */
    uint32_t *key;
    uint16_t *id;
    /* per colour, by number (first-seen order): its table slot, 0xRRGGBB,
     * pixel count, palette entry, largest channel error, squared error */
    uint32_t *order, *rgb, *count;
    uint8_t *index, *err;
    int *e2;
    stv__colour_count *miss;
    int n;
    /* the image as runs of one colour: number and length per run, and per
     * row its first run and count (a row equal to the one before shares
     * its runs), so pixels are looked up once, when counted */
    uint16_t (*runs)[2];
    size_t nruns, cap_runs;
    uint32_t (*rows)[2];
    size_t cap_rows;
} stv__colours;
int stv__colours_open(stv__colours *t);
void stv__colours_close(stv__colours *t);

typedef struct stv__palette {
    uint8_t rgb[256][3];
    int n;
} stv__palette;

typedef struct stv__palette_in {
    const uint8_t *rgba; /* bottom-up rows (GL order), 4 bytes per pixel, alpha 255 */
    int width, height;
    const uint32_t *keys; /* 0xRRGGBB drawing colours over the background; */
    int nkeys;            /* keys[0] is the background */
    const int *boxes;     /* glyph boxes x0, y0, x1, y1 (top-left, exclusive) */
    size_t nboxes;
} stv__palette_in;

typedef struct stv__palette_info {
    int indexed;                   /* 1: the palette passed the bound */
    int unique;                    /* distinct colours (-1: too many to count) */
    double psnr;                   /* dB; INFINITY when lossless */
    int text_err;                  /* largest channel error in glyph boxes (when no colour of
                                      the image is off by more than the bound: the largest of
                                      any pixel, and the boxes are not walked) */
    double palette_ms, deflate_ms; /* where the encode time went (statistics) */
} stv__palette_info;

/* Builds the palette and, when it is within the bound, writes the filtered
 * indexed image (height rows of filter byte + width indices) into img and
 * returns 1; returns 0 (img untouched) when the PNG should be RGB. */
int stv__palette_try(stv__colours *t, const stv__palette_in *in, stv__palette *pal, uint8_t *img,
                     stv__palette_info *info);

/* The zlib stream of an image of rows (stride bytes each) that is mostly
 * runs and repeated rows (png_deflate.c); its work memory is per encoder.
 * Returns the stream's length, 0 when it does not fit in cap. */
typedef struct stv__zrows stv__zrows;
stv__zrows *stv__zrows_new(void);
void stv__zrows_free(stv__zrows *z);
size_t stv__zrows_compress(stv__zrows *z, const uint8_t *in, size_t len, size_t stride,
                           uint8_t *out, size_t cap);

/* The vector instructions the encoder's inner loops use (png_simd.c):
 * every level gives the same bytes. stv__png_simd(-1) says which is in
 * use (the widest this CPU has, unless set); stv__png_simd(level) sets it
 * (to at most what the CPU has: tests run each) and returns it. Set it
 * before encoders run on other threads. */
#if (defined(__x86_64__) || defined(__i386__)) && defined(__SSE2__) &&                             \
    (defined(__GNUC__) || defined(__clang__))
#define STV__PNG_X86 1
#else
#define STV__PNG_X86 0
#endif
enum { STV__SIMD_C, STV__SIMD_SSE2, STV__SIMD_AVX2 };
int stv__png_simd(int want);

/* The PNG encoder of one renderer: its deflate compressor and buffers. */
typedef struct stv__png_enc stv__png_enc;
int stv__png_enc_open(stv__png_enc **out, int level, stv_error *err);
/* Makes (and touches) the buffers for a width x height image, RGB included. */
int stv__png_enc_reserve(stv__png_enc *e, int width, int height, stv_error *err);
void stv__png_enc_close(stv__png_enc *e);

typedef struct stv__png_desc {
    stv__palette_in im; /* pixels, drawing colours, glyph boxes */
    int dpi;            /* written as pHYs */
    const char *title, *software, *source;
} stv__png_desc;

/* Encodes to a FILE* (fp) or appends to buf (when fp is NULL); indexed when
 * faithful, else RGB; info (may be NULL) says which and how close. */
int stv__png_write(stv__png_enc *e, const stv__png_desc *d, void *fp, stv_buf *buf,
                   stv__palette_info *info, stv_error *err);

/* The glyph boxes of the renderer's last figure (4 ints each, as
 * stv__palette_in.boxes): which pixels are text, for tests of the bound. */
struct stv_renderer;
const int *stv__renderer_glyph_boxes(const struct stv_renderer *r, size_t *n);
/* Its drawing colours over the background (keys[0] = the background). */
const uint32_t *stv__renderer_keys(const struct stv_renderer *r, int *n);

/* Tests: sample the glyph atlas linearly (1), at the nearest texel (0), or
 * as the renderer chooses per batch (-1, the default). */
void stv__renderer_force_atlas_filter(struct stv_renderer *r, int linear);

/* The renderer's font and pHYs dpi, which its vector output uses too. */
stv__font *stv__renderer_font(const struct stv_renderer *r);
int stv__renderer_dpi(const struct stv_renderer *r);

/* Monotonic time in ms. */
double stv__now_ms(void);

#endif
