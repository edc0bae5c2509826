/* paint_gl.c: the tessellating painter: paint.c's primitives as triangles
 * (draw.c) and glyph quads from the font's atlas, for the GL renderer. */
#include <math.h>

#include "plot/plot.h"

static stv__gl_painter *gl(stv__painter *p)
{
    return (stv__gl_painter *)p;
}

/* The geometry batch records an allocation failure; paint.c reads p->failed. */
static void note(stv__painter *p)
{
    if (gl(p)->geom->failed) p->failed = 1;
}

static void gl_rect(stv__painter *p, float x, float y, float w, float h, stv__rgba8 c)
{
    stv__rect(gl(p)->geom, x, y, w, h, c);
    note(p);
}

static void gl_stroke(stv__painter *p, const float *xy, size_t n, const stv__pen *pen, stv__rgba8 c)
{
    stv__stroke(gl(p)->geom, xy, n, pen->width, c, pen->nd ? pen->dash : NULL, pen->nd,
                pen->closed);
    note(p);
}

static void gl_fill(stv__painter *p, const float *xy, size_t n, stv__rgba8 c, int aa)
{
    stv__geom *g = gl(p)->geom;
    if (aa)
        stv__fill_convex(g, xy, n, c);
    else
        for (size_t i = 1; i + 1 < n; i++)
            stv__tri(g, xy[0], xy[1], xy[2 * i], xy[2 * i + 1], xy[2 * i + 2], xy[2 * i + 3], c);
    note(p);
}

static void gl_marker(stv__painter *p, stv_marker m, float x, float y, float size, stv__rgba8 fill,
                      stv__rgba8 edge, float edge_w)
{
    stv__marker(gl(p)->geom, m, x, y, size, fill, edge, edge_w);
    note(p);
}

typedef struct glyph_sink {
    stv__gl_painter *gp;
    float ox, oy; /* origin (baseline start), integer pixels */
    float cs, sn; /* rotation */
    stv__rgba8 col;
} glyph_sink;

static void put_glyph(void *p, const stv__glyph *gl, float pen_x, float pen_y)
{
    glyph_sink *s = p;
    stv__atlas *a = stv__font_atlas(s->gp->base.font);
    float x0 = pen_x + (float)gl->left, y0 = pen_y - (float)gl->top;
    float x1 = x0 + (float)gl->w, y1 = y0 + (float)gl->h;
    float loc[8] = {x0, y0, x1, y0, x1, y1, x0, y1}, q[8];
    for (int i = 0; i < 4; i++) {
        float lx = loc[2 * i], ly = loc[2 * i + 1];
        /* rotation counter-clockwise on screen (y down) */
        q[2 * i] = s->ox + lx * s->cs + ly * s->sn;
        q[2 * i + 1] = s->oy - lx * s->sn + ly * s->cs;
    }
    float iw = 1.0f / (float)a->w, ih = 1.0f / (float)a->h;
    /* Upright or quarter-turned at a whole pixel, the quad maps texels onto
     * pixels one to one: the renderer samples the atlas at the nearest texel,
     * the same pixels as a linear filter for less. Anything else needs the
     * linear filter. */
    int on_grid = (s->cs == 0 || s->sn == 0) && fabsf(s->cs) + fabsf(s->sn) == 1 &&
                  s->ox == floorf(s->ox) && s->oy == floorf(s->oy);
    if (!on_grid) s->gp->geom->smooth_glyphs = 1;
    stv__quad_uv(s->gp->geom, q, (float)gl->ax * iw, (float)gl->ay * ih,
                 (float)(gl->ax + gl->w) * iw, (float)(gl->ay + gl->h) * ih, s->col);
}

static void gl_text(stv__painter *p, const char *s, float px, int raw, float x, float y, float cs,
                    float sn, stv__rgba8 c)
{
    glyph_sink gs = {gl(p), x, y, cs, sn, c};
    stv__text_glyphs(p->font, s, px, raw, put_glyph, &gs);
    note(p);
}

static void gl_clip(stv__painter *p, int x, int y, int w, int h)
{
    gl(p)->clip(gl(p)->ctx, x, y, w, h);
}

static const stv__painter_ops gl_ops = {gl_rect, gl_stroke, gl_fill, gl_marker, gl_text, gl_clip};

void stv__gl_painter_init(stv__gl_painter *gp, stv__geom *g, stv__font *font,
                          void (*clip)(void *ctx, int x, int y, int w, int h), void *ctx)
{
    *gp = (stv__gl_painter){{&gl_ops, font, 0, 0}, g, clip, ctx};
}
