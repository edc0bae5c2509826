/* paint_pdf.c: the PDF painter: paint.c's primitives on cairo's PDF
 * surface. Text is shown as glyphs of the layout's font file at the
 * layout's positions, with its characters (cairo_show_text_glyphs), so
 * cairo embeds a subset of the font and the text can be selected and
 * searched. The file is the same bytes on every run: cairo 1.16 writes
 * the clock into /CreationDate (it does not read SOURCE_DATE_EPOCH) unless
 * the date is set, and an empty date leaves it out. */
#include <fontconfig/fontconfig.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "plot/cairo_lazy.h"
#include "plot/plot.h"

typedef struct pdf_painter {
    stv__painter base;
    cairo_t *cr;
    cairo_font_face_t *face;
    int W, H;
    int clip[4];
    stv__rgba8 tile; /* colour of the tiles (fills with aa = 0) in cairo's current path */
    int tiles;
} pdf_painter;

static pdf_painter *pp(stv__painter *p)
{
    return (pdf_painter *)p;
}

static void source(cairo_t *cr, stv__rgba8 c)
{
    cairo_set_source_rgba(cr, c.c[0] / 255.0, c.c[1] / 255.0, c.c[2] / 255.0, c.c[3] / 255.0);
}

static void path(cairo_t *cr, const float *xy, size_t n, int closed)
{
    cairo_move_to(cr, xy[0], xy[1]);
    for (size_t i = 1; i < n; i++) cairo_line_to(cr, xy[2 * i], xy[2 * i + 1]);
    if (closed) cairo_close_path(cr);
}

/* Tiles of one area are one path, filled once, so no seams show between them. */
static void end_tiles(pdf_painter *s)
{
    if (!s->tiles) return;
    source(s->cr, s->tile);
    cairo_fill(s->cr);
    s->tiles = 0;
}

static void pdf_rect(stv__painter *p, float x, float y, float w, float h, stv__rgba8 c)
{
    pdf_painter *s = pp(p);
    end_tiles(s);
    if (!c.c[3] || w <= 0 || h <= 0) return;
    cairo_rectangle(s->cr, x, y, w, h);
    source(s->cr, c);
    cairo_fill(s->cr);
}

static void pdf_stroke(stv__painter *p, const float *xy, size_t n, const stv__pen *pen,
                       stv__rgba8 c)
{
    pdf_painter *s = pp(p);
    end_tiles(s);
    if (n < 2 || !(pen->width > 0) || !c.c[3]) return;
    double dash[4];
    int nd = pen->dash && pen->nd > 0 && pen->nd <= 4 ? pen->nd : 0;
    for (int i = 0; i < nd; i++) dash[i] = pen->dash[i];
    cairo_set_dash(s->cr, dash, nd, 0);
    cairo_set_line_width(s->cr, pen->width);
    path(s->cr, xy, n, pen->closed);
    source(s->cr, c);
    cairo_stroke(s->cr);
}

static void pdf_fill(stv__painter *p, const float *xy, size_t n, stv__rgba8 c, int aa)
{
    pdf_painter *s = pp(p);
    if (n < 3 || !c.c[3]) return;
    if (s->tiles && (!aa ? memcmp(s->tile.c, c.c, 4) != 0 : 1)) end_tiles(s);
    path(s->cr, xy, n, 1);
    if (!aa) {
        s->tile = c;
        s->tiles = 1;
        return;
    }
    source(s->cr, c);
    cairo_fill(s->cr);
}

static void pdf_marker(stv__painter *p, stv_marker m, float x, float y, float size, stv__rgba8 fill,
                       stv__rgba8 edge, float ew)
{
    pdf_painter *s = pp(p);
    end_tiles(s);
    float xy[8];
    size_t n;
    const int kind = stv__vec_marker_outline(p, m, x, y, size, fill, edge, ew, xy, &n);
    if (!kind) return;
    if (kind == 'o') {
        cairo_new_sub_path(s->cr);
        cairo_arc(s->cr, xy[0], xy[1], xy[2], 0, 2 * M_PI);
        cairo_close_path(s->cr);
    } else
        path(s->cr, xy, n, 1);
    if (fill.c[3]) {
        source(s->cr, fill);
        cairo_fill_preserve(s->cr);
    }
    if (ew > 0 && edge.c[3]) {
        cairo_set_dash(s->cr, NULL, 0, 0);
        cairo_set_line_width(s->cr, ew);
        source(s->cr, edge);
        cairo_stroke_preserve(s->cr);
    }
    cairo_new_path(s->cr);
}

/* One stretch of one size and baseline: glyphs with their characters. */
static void show(void *ctx, const stv__vglyph *g, size_t n)
{
    pdf_painter *s = ctx;
    cairo_glyph_t *gl = malloc(n * sizeof *gl);
    cairo_text_cluster_t *cl = malloc(n * sizeof *cl);
    char *utf8 = malloc(n * 4 + 1);
    if (!gl || !cl || !utf8) {
        s->base.failed = 1;
    } else {
        size_t len = 0;
        for (size_t i = 0; i < n; i++) {
            gl[i] = (cairo_glyph_t){g[i].gi, g[i].x, g[i].dy};
            cl[i].num_glyphs = 1;
            cl[i].num_bytes = (int)stv__utf8_put(g[i].cp, utf8 + len);
            len += (size_t)cl[i].num_bytes;
        }
        utf8[len] = 0;
        cairo_set_font_size(s->cr, g[0].px);
        cairo_show_text_glyphs(s->cr, utf8, (int)len, gl, (int)n, cl, (int)n, 0);
    }
    free(gl);
    free(cl);
    free(utf8);
}

static void pdf_text(stv__painter *p, const char *t, float px, int raw, float x, float y, float cs,
                     float sn, stv__rgba8 c)
{
    pdf_painter *s = pp(p);
    end_tiles(s);
    cairo_save(s->cr);
    /* glyph positions are relative to the origin: put it at (x, y) and turn
     * counter-clockwise on screen (y down) */
    cairo_matrix_t m;
    cairo_matrix_init(&m, cs, -sn, sn, cs, x, y);
    cairo_transform(s->cr, &m);
    source(s->cr, c);
    if (stv__text_groups(p->font, t, px, raw, show, s)) p->failed = 1;
    cairo_restore(s->cr);
}

static void pdf_clip(stv__painter *p, int x, int y, int w, int h)
{
    pdf_painter *s = pp(p);
    int r[4] = {x, y, w, h};
    if (!memcmp(r, s->clip, sizeof r)) return;
    end_tiles(s);
    memcpy(s->clip, r, sizeof r);
    cairo_reset_clip(s->cr);
    if (x <= 0 && y <= 0 && x + w >= s->W && y + h >= s->H) return;
    cairo_rectangle(s->cr, x, y, w < 0 ? 0 : w, h < 0 ? 0 : h);
    cairo_clip(s->cr);
}

static const stv__painter_ops pdf_ops = {pdf_rect,   pdf_stroke, pdf_fill,
                                         pdf_marker, pdf_text,   pdf_clip};

static cairo_status_t to_buf(void *closure, const unsigned char *data, unsigned int length)
{
    stv_buf *b = closure;
    stv_buf_add(b, data, length);
    return stv_buf_failed(b) ? CAIRO_STATUS_NO_MEMORY : CAIRO_STATUS_SUCCESS;
}

/* The layout's font file, unhinted (outlines as designed; positions are ours).
 * From a pattern with the file, cairo opens and owns the FreeType face. */
static cairo_font_face_t *font_face(stv__font *font)
{
    FcPattern *pat = FcPatternCreate();
    if (!pat) return NULL;
    FcPatternAddString(pat, FC_FILE, (const FcChar8 *)stv__font_file(font));
    FcPatternAddInteger(pat, FC_INDEX, 0);
    FcPatternAddBool(pat, FC_HINTING, FcFalse);
    cairo_font_face_t *ff = cairo_ft_font_face_create_for_pattern(pat);
    FcPatternDestroy(pat);
    return ff;
}

int stv__paint_pdf(const stv_figure *f, stv__font *font, const stv__vector_desc *d, stv_buf *out,
                   stv_error *err)
{
    if (!f) return stv_error_set(err, STV_ERR_INPUT, "render: NULL figure");
    int rc = stv__cairo_load(err);
    if (rc) return rc;
    double k = 72.0 / (d->dpi > 0 ? d->dpi : 200); /* points per pixel */
    size_t before = out->len;
    cairo_surface_t *surf =
        cairo_pdf_surface_create_for_stream(to_buf, out, f->width * k, f->height * k);
    cairo_pdf_surface_set_metadata(surf, CAIRO_PDF_METADATA_CREATE_DATE, "");
    if (d->title) cairo_pdf_surface_set_metadata(surf, CAIRO_PDF_METADATA_TITLE, d->title);
    if (d->software) cairo_pdf_surface_set_metadata(surf, CAIRO_PDF_METADATA_CREATOR, d->software);
    if (d->source) cairo_pdf_surface_set_metadata(surf, CAIRO_PDF_METADATA_SUBJECT, d->source);
    cairo_t *cr = cairo_create(surf);
    pdf_painter s = {.base = {&pdf_ops, font, 0, 0},
                     .cr = cr,
                     .face = font_face(font),
                     .W = f->width,
                     .H = f->height,
                     .clip = {0, 0, f->width, f->height}};
    cairo_scale(cr, k, k);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
    /* the tessellator rounds turns sharper than 120 degrees: miter ratio 2 */
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_MITER);
    cairo_set_miter_limit(cr, 2);
    cairo_font_options_t *fo = cairo_font_options_create();
    cairo_font_options_set_hint_style(fo, CAIRO_HINT_STYLE_NONE);
    cairo_font_options_set_hint_metrics(fo, CAIRO_HINT_METRICS_OFF);
    cairo_set_font_options(cr, fo);
    cairo_font_options_destroy(fo);
    if (s.face) cairo_set_font_face(cr, s.face);
    pdf_rect(&s.base, 0, 0, (float)f->width, (float)f->height, stv__rgba(f->background, 1));
    rc = stv__paint_figure(&s.base, f, err);
    end_tiles(&s);
    cairo_status_t st = cairo_status(cr);
    cairo_destroy(cr);
    cairo_surface_finish(surf);
    if (st == CAIRO_STATUS_SUCCESS) st = cairo_surface_status(surf);
    cairo_surface_destroy(surf);
    if (s.face) cairo_font_face_destroy(s.face);
    if (!rc && !s.face) rc = stv_error_set(err, STV_ERR_NOMEM, "render: no font face for the PDF");
    if (!rc && (s.base.failed || stv_buf_failed(out)))
        rc = stv_error_set(err, STV_ERR_NOMEM, "render: out of memory for the PDF");
    if (!rc && st != CAIRO_STATUS_SUCCESS)
        rc = stv_error_set(err, STV_ERR_IO, "render: cairo: %s", cairo_status_to_string(st));
    if (rc) out->len = before;
    return rc;
}
