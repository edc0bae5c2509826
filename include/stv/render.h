/* render.h: the off-screen renderer that turns a stv_figure into PNG bytes.
 *
 * One renderer owns one OpenGL context (OSMesa or surfaceless EGL, chosen
 * at build time with -DSTV_GL_BACKEND=OSMESA|EGL), a FreeType face and a
 * glyph atlas. Create it once per thread and reuse it for many figures:
 *
 *     stv_renderer *r;
 *     if (stv_renderer_open(&r, NULL, &err)) return err.code;
 *     for (...) stv_render_png_file(r, fig[i], path[i], &err);
 *     stv_renderer_close(r);
 *
 * A renderer must not be used by two threads at the same time; each call
 * makes its context current on the calling thread. Different renderers in
 * different threads run in parallel. Nothing here aborts or exits: every
 * failure (no GL context, no font, unwritable file, failed figure) returns a
 * non-zero STV_ERR_* code with a message in err.
 *
 * Output is deterministic: the same figure gives the same bytes (no time
 * chunk). PNG text chunks: Title (figure title), Software ("stv <version>"),
 * Source (the figure's .source, e.g. the config digest); pHYs gives the dpi.
 * The PNG is indexed when a palette built from the figure's drawing colours
 * reproduces the render within 45 dB PSNR and 8/255 on every text pixel,
 * and RGB otherwise.
 */
#ifndef STV_RENDER_H
#define STV_RENDER_H

#include <stddef.h>

#include "stv/buf.h"
#include "stv/error.h"
#include "stv/figure.h"

typedef struct stv_renderer stv_renderer;

typedef struct stv_render_options {
    const char *font;          /* fontconfig pattern or .ttf path; default
                                  "DejaVu Sans" */
    int samples;               /* multisample count 1..GL_MAX_SAMPLES; default 1:
                                  strokes, markers and bars are antialiased
                                  geometrically (1 px alpha fringe), so MSAA
                                  only smooths the edges of filled areas and
                                  costs ~30 ms per 1600x1000 figure on llvmpipe */
    int png_level;             /* deflate level 1..12 (libdeflate) of RGB
                                  PNGs; default 6. Indexed PNGs, nearly all
                                  figures, have their own deflate (see
                                  docs/output-formats.md) */
    int dpi;                   /* resolution written into the PNG (pHYs), so
                                  documents size figures right; default 200 */
    int max_width, max_height; /* largest figure accepted; default 8192 */
    int width, height;         /* size of the figures to come (0: not known).
                                  With it, the framebuffers, readback and
                                  encoder buffers are made at that size and
                                  one figure is drawn when the renderer opens,
                                  so a GL driver that cannot get the memory
                                  fails there, before any output exists */
} stv_render_options;

/* Opens a renderer (GL context, font). opt NULL = all defaults. On failure
 * *out is NULL and err says why (STV_ERR_GL for context or font, or too
 * little address space left under `ulimit -v` for llvmpipe, which crashes
 * rather than fails when it runs out). Renderers open one at a time. */
int stv_renderer_open(stv_renderer **out, const stv_render_options *opt, stv_error *err);

/* Whether the GL library has been loaded (or failed to load) in this
 * process. Loading it is ~50 ms on one core, the first time a renderer
 * opens: a caller waiting for its renderers can use the other core until
 * then. */
int stv_renderer_library_loaded(void);

/* Frees everything; NULL is a harmless no-op. */
void stv_renderer_close(stv_renderer *r);

/* Renders f and writes a PNG file at path (not atomically: the caller
 * writes into a temporary folder). */
int stv_render_png_file(stv_renderer *r, const stv_figure *f, const char *path, stv_error *err);

/* Renders f and appends the PNG bytes to out (for data: URIs). */
int stv_render_png_buf(stv_renderer *r, const stv_figure *f, stv_buf *out, stv_error *err);

/* Renders f into a new top-down RGB buffer of width*height*3 bytes that the
 * caller frees with free(); for tests and custom encoders. */
int stv_render_rgb(stv_renderer *r, const stv_figure *f, unsigned char **rgb, int *width,
                   int *height, stv_error *err);

/* Vector versions of f from the same figure spec, layout and font as its
 * PNG, a page as large as the PNG prints at the renderer's dpi: SVG (text
 * as <text> elements in the font's family, every glyph's x given) and PDF
 * (the font's used glyphs embedded, text selectable). Appended to out; the
 * same bytes on every run. No GL is used. */
int stv_render_svg_buf(stv_renderer *r, const stv_figure *f, stv_buf *out, stv_error *err);
int stv_render_pdf_buf(stv_renderer *r, const stv_figure *f, stv_buf *out, stv_error *err);

/* The layout the renderer used (or would use) for f, measured with its font.
 * Free with stv_figure_layout_free(). */
int stv_renderer_layout(stv_renderer *r, const stv_figure *f, stv_figure_layout **out,
                        stv_error *err);

/* Where the time of the last render went, in milliseconds. */
typedef struct stv_render_stats {
    double layout_ms;   /* ticks, text measuring, legend placement */
    double draw_ms;     /* geometry building and GL drawing (to finish) */
    double text_ms;     /* glyph layout, rasterizing, atlas upload (part
                           of draw_ms) */
    double readback_ms; /* multisample resolve + glReadPixels */
    double encode_ms;   /* PNG encoding (and writing) */
    double palette_ms;  /* of which: the palette, its fidelity check and the
                           indexed image */
    double deflate_ms;  /* of which: deflate of the image data */
    size_t png_bytes;   /* size of the last PNG */
    int png_indexed;    /* 1: palette PNG (within 45 dB PSNR of the render and
                           8/255 on text), 0: RGB */
    double png_psnr;    /* of the palette image against the render, dB
                           (infinite when exact) */
    int png_text_err;   /* largest channel error in glyph boxes, of 255 */
    int png_colours;    /* distinct colours of the render (-1: very many) */
    size_t triangles;   /* triangles drawn */
} stv_render_stats;

stv_render_stats stv_renderer_stats(const stv_renderer *r);

/* The GL renderer string of the context ("llvmpipe (LLVM 15...)"). */
const char *stv_renderer_gl_name(const stv_renderer *r);

#endif
