/* render.c: the renderer object: GL context (through the backend seam),
 * framebuffers, the glyph atlas texture, batching, readback and encoding. */
#define GL_GLEXT_PROTOTYPES 0
#include <GL/gl.h>
#include <GL/glext.h>
#include <errno.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>

#include "plot/plot.h"
#include "stv/render.h"

/* GL entry points, fetched through the backend (not linked). */
typedef struct gl_fns {
    PFNGLGENFRAMEBUFFERSPROC GenFramebuffers;
    PFNGLDELETEFRAMEBUFFERSPROC DeleteFramebuffers;
    PFNGLBINDFRAMEBUFFERPROC BindFramebuffer;
    PFNGLFRAMEBUFFERRENDERBUFFERPROC FramebufferRenderbuffer;
    PFNGLCHECKFRAMEBUFFERSTATUSPROC CheckFramebufferStatus;
    PFNGLGENRENDERBUFFERSPROC GenRenderbuffers;
    PFNGLDELETERENDERBUFFERSPROC DeleteRenderbuffers;
    PFNGLBINDRENDERBUFFERPROC BindRenderbuffer;
    PFNGLRENDERBUFFERSTORAGEMULTISAMPLEPROC RenderbufferStorageMultisample;
    PFNGLBLITFRAMEBUFFERPROC BlitFramebuffer;
    /* GL 1.x, fetched the same way: stv links no GL library, so commands
     * that draw nothing never load it (see gl_context_osmesa.c) */
    __typeof__(glBindTexture) *BindTexture;
    __typeof__(glBlendFunc) *BlendFunc;
    __typeof__(glClear) *Clear;
    __typeof__(glClearColor) *ClearColor;
    __typeof__(glColorMask) *ColorMask;
    __typeof__(glColorPointer) *ColorPointer;
    __typeof__(glDeleteTextures) *DeleteTextures;
    __typeof__(glDisable) *Disable;
    __typeof__(glDrawArrays) *DrawArrays;
    __typeof__(glEnable) *Enable;
    __typeof__(glEnableClientState) *EnableClientState;
    __typeof__(glFinish) *Finish;
    __typeof__(glGenTextures) *GenTextures;
    __typeof__(glGetError) *GetError;
    __typeof__(glGetIntegerv) *GetIntegerv;
    __typeof__(glGetString) *GetString;
    __typeof__(glLoadIdentity) *LoadIdentity;
    __typeof__(glMatrixMode) *MatrixMode;
    __typeof__(glOrtho) *Ortho;
    __typeof__(glPixelStorei) *PixelStorei;
    __typeof__(glReadPixels) *ReadPixels;
    __typeof__(glScissor) *Scissor;
    __typeof__(glTexCoordPointer) *TexCoordPointer;
    __typeof__(glTexEnvi) *TexEnvi;
    __typeof__(glTexParameteri) *TexParameteri;
    __typeof__(glTexImage2D) *TexImage2D;
    __typeof__(glTexSubImage2D) *TexSubImage2D;
    __typeof__(glVertexPointer) *VertexPointer;
    __typeof__(glViewport) *Viewport;
} gl_fns;

#define KEY_TABLE 512 /* distinct drawing colours kept for the palette (a power of 2) */

struct stv_renderer {
    const stv__gl_backend *be;
    void *glctx;
    gl_fns gl;
    stv__font *font;
    int samples, level, max_w, max_h;
    int fb_w, fb_h; /* allocated framebuffer size */
    GLuint fbo_ms, rb_ms, fbo, rb;
    GLuint tex;      /* glyph atlas */
    GLuint ramp_tex; /* stroke coverage (plot.h) */
    int tex_generation;
    GLint filter;       /* the atlas's sampling filter now */
    GLint force_filter; /* tests: one filter for every glyph, 0 = chosen per batch */
    stv__geom geom;
    int clip[4];     /* current scissor, top-left origin */
    int cur_h;       /* height of the figure being drawn */
    uint8_t *pixels; /* readback, bottom-up RGBA (alpha 255) */
    size_t pixels_cap;
    stv__png_enc *enc;
    int dpi;
    uint32_t drawn[KEY_TABLE]; /* RGBA colours of the batch so far (0 = empty) */
    uint32_t keys[KEY_TABLE];  /* their 0xRRGGBB over the background; keys[0] = it */
    int nkeys, ndrawn;
    stv_render_stats stats;
    char gl_name[128];
    int gl_error;
};

static int load_fns(stv_renderer *r, stv_error *err)
{
#define LOAD(name)                                                                                 \
    do {                                                                                           \
        *(void **)&r->gl.name = r->be->get_proc("gl" #name);                                       \
        if (!r->gl.name) return stv_error_set(err, STV_ERR_GL, "gl: missing gl" #name);            \
    } while (0)
    LOAD(GenFramebuffers);
    LOAD(DeleteFramebuffers);
    LOAD(BindFramebuffer);
    LOAD(FramebufferRenderbuffer);
    LOAD(CheckFramebufferStatus);
    LOAD(GenRenderbuffers);
    LOAD(DeleteRenderbuffers);
    LOAD(BindRenderbuffer);
    LOAD(RenderbufferStorageMultisample);
    LOAD(BlitFramebuffer);
    LOAD(BindTexture);
    LOAD(BlendFunc);
    LOAD(Clear);
    LOAD(ClearColor);
    LOAD(ColorMask);
    LOAD(ColorPointer);
    LOAD(DeleteTextures);
    LOAD(Disable);
    LOAD(DrawArrays);
    LOAD(Enable);
    LOAD(EnableClientState);
    LOAD(Finish);
    LOAD(GenTextures);
    LOAD(GetError);
    LOAD(GetIntegerv);
    LOAD(GetString);
    LOAD(LoadIdentity);
    LOAD(MatrixMode);
    LOAD(Ortho);
    LOAD(PixelStorei);
    LOAD(ReadPixels);
    LOAD(Scissor);
    LOAD(TexCoordPointer);
    LOAD(TexEnvi);
    LOAD(TexParameteri);
    LOAD(TexImage2D);
    LOAD(TexSubImage2D);
    LOAD(VertexPointer);
    LOAD(Viewport);
#undef LOAD
    return 0;
}

static void free_fbos(stv_renderer *r)
{
    if (r->fbo_ms) r->gl.DeleteFramebuffers(1, &r->fbo_ms);
    if (r->fbo) r->gl.DeleteFramebuffers(1, &r->fbo);
    if (r->rb_ms) r->gl.DeleteRenderbuffers(1, &r->rb_ms);
    if (r->rb) r->gl.DeleteRenderbuffers(1, &r->rb);
    r->fbo_ms = r->fbo = r->rb_ms = r->rb = 0;
    r->fb_w = r->fb_h = 0;
}

/* Framebuffers are kept at the largest size seen; a smaller figure uses
 * the lower-left corner (viewport), so 41 same-size figures allocate once. */
static int ensure_fbos(stv_renderer *r, int w, int h, stv_error *err)
{
    if (w <= r->fb_w && h <= r->fb_h) return 0;
    int nw = w > r->fb_w ? w : r->fb_w, nh = h > r->fb_h ? h : r->fb_h;
    free_fbos(r);
    r->gl.GenRenderbuffers(1, &r->rb);
    r->gl.BindRenderbuffer(GL_RENDERBUFFER, r->rb);
    r->gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, 0, GL_RGBA8, nw, nh);
    r->gl.GenFramebuffers(1, &r->fbo);
    r->gl.BindFramebuffer(GL_FRAMEBUFFER, r->fbo);
    r->gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, r->rb);
    if (r->gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
        free_fbos(r);
        return stv_error_set(err, STV_ERR_GL, "gl: cannot create a %dx%d framebuffer", nw, nh);
    }
    if (r->samples > 1) {
        r->gl.GenRenderbuffers(1, &r->rb_ms);
        r->gl.BindRenderbuffer(GL_RENDERBUFFER, r->rb_ms);
        r->gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, r->samples, GL_RGBA8, nw, nh);
        r->gl.GenFramebuffers(1, &r->fbo_ms);
        r->gl.BindFramebuffer(GL_FRAMEBUFFER, r->fbo_ms);
        r->gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                                      r->rb_ms);
        if (r->gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
            free_fbos(r);
            return stv_error_set(err, STV_ERR_GL,
                                 "gl: cannot create a %dx%d multisample framebuffer", nw, nh);
        }
    }
    r->fb_w = nw;
    r->fb_h = nh;
    return 0;
}

void stv_renderer_close(stv_renderer *r)
{
    if (!r) return;
    if (r->glctx && r->be->make_current(r->glctx, NULL) == 0) {
        if (r->fbo || r->fbo_ms) free_fbos(r);
        if (r->tex && r->gl.DeleteTextures) r->gl.DeleteTextures(1, &r->tex);
        if (r->ramp_tex && r->gl.DeleteTextures) r->gl.DeleteTextures(1, &r->ramp_tex);
    }
    if (r->glctx) r->be->destroy(r->glctx);
    stv__font_close(r->font);
    stv__png_enc_close(r->enc);
    free(r->geom.v);
    free(r->geom.boxes);
    free(r->geom.ramp_runs);
    free(r->pixels);
    free(r);
}

static int render(stv_renderer *r, const stv_figure *f, stv_error *err);

/* One small figure at the size to come: every framebuffer, buffer and
 * shader that the figures need is made (and its pages touched) now, so a
 * driver that runs out of memory fails while the renderer opens. */
static int warm_up(stv_renderer *r, int W, int H, stv_error *err)
{
    if (W > r->max_w || H > r->max_h) return 0; /* render() refuses these later */
    stv_figure *f = NULL;
    int rc =
        stv_figure_create(&f, &(stv_figure_desc){.width = W, .height = H, .title = "warm-up"}, err);
    if (rc) return rc;
    stv_axes *ax = stv_fig_axes(f, 0, 0, &(stv_axes_desc){.x = {.label = "x"}});
    const double x[3] = {0, 1, 2}, y[3] = {0, 1, 0};
    stv_fig_line(ax, x, y, 3, &(stv_line_desc){.label = "line", .dash = STV_DASH_DASHED});
    if (!(rc = render(r, f, err))) rc = stv__png_enc_reserve(r->enc, W, H, err);
    stv_figure_free(f);
    memset(&r->stats, 0, sizeof r->stats);
    return rc;
}

/* What a renderer allocates per pixel besides its GL context: the
 * framebuffer (4 bytes a sample), readback (4), the encoder's image and
 * its deflate stream (3 + 3), and slack. */
#define RENDERER_BYTES_PER_PIXEL 16.0

/* Under an address-space limit (ulimit -v) renderers open one at a time,
 * warm-up included: the GL backend checks the room left for a context, which
 * only means something once the renderers before it hold their buffers.
 * Without a limit they open at once: a context's warm-up is ~0.1 s, most of
 * it first touches of fresh memory. */
static pthread_mutex_t open_lock = PTHREAD_MUTEX_INITIALIZER;

static int address_space_limited(void)
{
    struct rlimit as;
    return !getrlimit(RLIMIT_AS, &as) && as.rlim_cur != RLIM_INFINITY;
}

static int open_gl(stv_renderer *r, const stv_render_options *opt, stv_error *err);

int stv_renderer_library_loaded(void)
{
    return !stv__gl_backend_default.loaded || stv__gl_backend_default.loaded();
}

int stv_renderer_open(stv_renderer **out, const stv_render_options *opt, stv_error *err)
{
    *out = NULL;
    stv_render_options z = {0};
    if (!opt) opt = &z;
    stv_renderer *r = calloc(1, sizeof *r);
    if (!r) return stv_error_set(err, STV_ERR_NOMEM, "render: out of memory");
    r->be = &stv__gl_backend_default;
    r->samples = opt->samples > 0 ? opt->samples : 1;
    r->level = opt->png_level >= 1 && opt->png_level <= 12 ? opt->png_level : 6;
    r->max_w = opt->max_width > 0 ? opt->max_width : 8192;
    r->max_h = opt->max_height > 0 ? opt->max_height : 8192;
    r->dpi = opt->dpi > 0 ? opt->dpi : 200;
    int rc = stv__font_open(&r->font, opt->font, err);
    if (!rc) rc = stv__png_enc_open(&r->enc, r->level, err);
    if (!rc) {
        const int serial = address_space_limited();
        if (serial) pthread_mutex_lock(&open_lock);
        rc = open_gl(r, opt, err);
        if (serial) pthread_mutex_unlock(&open_lock);
    }
    if (rc) {
        stv_renderer_close(r);
        return rc;
    }
    *out = r;
    return 0;
}

static int open_gl(stv_renderer *r, const stv_render_options *opt, stv_error *err)
{
    int W = opt->width > 0 ? opt->width : 0, H = opt->height > 0 ? opt->height : 0;
    double need = (double)W * H * (RENDERER_BYTES_PER_PIXEL + 4.0 * (r->samples - 1));
    int rc = r->be->create(&r->glctx, need, err);
    if (rc) return rc;
    if ((rc = r->be->make_current(r->glctx, err))) return rc;
    if ((rc = load_fns(r, err))) return rc;
    const char *name = (const char *)r->gl.GetString(GL_RENDERER);
    snprintf(r->gl_name, sizeof r->gl_name, "%s (%s)", name ? name : "?", r->be->name);
    GLint maxs = 1;
    r->gl.GetIntegerv(GL_MAX_SAMPLES, &maxs);
    if (r->samples > maxs) r->samples = maxs;
    if (r->samples < 1) r->samples = 1;
    GLint maxrb = 0;
    r->gl.GetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &maxrb);
    if (maxrb > 0 && r->max_w > maxrb) r->max_w = maxrb;
    if (maxrb > 0 && r->max_h > maxrb) r->max_h = maxrb;
    /* the stroke ramp (plot.h) */
    enum { SIDE = STV__RAMP_K + 1 };
    uint8_t *ramp = malloc(SIDE * SIDE);
    if (!ramp) return stv_error_set(err, STV_ERR_NOMEM, "render: out of memory");
    for (int j = 0; j < SIDE; j++)
        for (int i = 0; i < SIDE; i++)
            ramp[j * SIDE + i] = (uint8_t)((255 * i * j + STV__RAMP_K * STV__RAMP_K / 2) /
                                           (STV__RAMP_K * STV__RAMP_K));
    r->gl.GenTextures(1, &r->ramp_tex);
    r->gl.BindTexture(GL_TEXTURE_2D, r->ramp_tex);
    r->gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    r->gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    r->gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    r->gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    r->gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
    r->gl.TexImage2D(GL_TEXTURE_2D, 0, GL_ALPHA8, SIDE, SIDE, 0, GL_ALPHA, GL_UNSIGNED_BYTE, ramp);
    free(ramp);
    stv__atlas *a = stv__font_atlas(r->font);
    r->gl.GenTextures(1, &r->tex);
    r->gl.BindTexture(GL_TEXTURE_2D, r->tex);
    r->gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    r->gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    r->filter = GL_LINEAR;
    r->gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    r->gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    r->gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
    r->gl.TexImage2D(GL_TEXTURE_2D, 0, GL_ALPHA8, a->w, a->h, 0, GL_ALPHA, GL_UNSIGNED_BYTE,
                     a->pixels);
    a->dirty_y0 = a->h;
    a->dirty_y1 = 0;
    r->tex_generation = a->generation;
    r->geom.white_u = 2.0f / (float)a->w;
    r->geom.white_v = 2.0f / (float)a->h;
    if (r->gl.GetError() != GL_NO_ERROR)
        return stv_error_set(err, STV_ERR_GL, "gl: setting up the glyph texture failed");
    return W && H ? warm_up(r, W, H, err) : 0;
}

/* Adds the batch's vertex colours to the figure's drawing colours (each
 * over the background), which the PNG palette is built from. */
static void keep_colours(stv_renderer *r)
{
    const stv__vtx *v = r->geom.v, *end = v + r->geom.n;
    uint32_t last = 0;
    const uint32_t bg = r->keys[0];
    for (; v < end; v++) {
        uint32_t c =
            (uint32_t)v->c[0] << 24 | (uint32_t)v->c[1] << 16 | (uint32_t)v->c[2] << 8 | v->c[3];
        if (c == last || !v->c[3]) continue;
        last = c;
        uint32_t h = (c * 2654435761u) >> 23 & (KEY_TABLE - 1);
        while (r->drawn[h] && r->drawn[h] != c) h = (h + 1) & (KEY_TABLE - 1);
        if (r->drawn[h] || r->ndrawn >= KEY_TABLE / 2) continue;
        r->drawn[h] = c;
        r->ndrawn++;
        uint32_t o = 0;
        for (int k = 0; k < 3; k++) {
            unsigned a = v->c[3], f = v->c[k], b = bg >> (16 - 8 * k) & 255;
            o = o << 8 | (f * a + b * (255 - a) + 127) / 255;
        }
        int seen = 0;
        for (int i = 0; i < r->nkeys && !seen; i++) seen = r->keys[i] == o;
        if (!seen) r->keys[r->nkeys++] = o;
    }
}

/* Uploads changed atlas rows, then draws and empties the batch. */
static void flush(void *p)
{
    stv_renderer *r = p;
    stv__atlas *a = stv__font_atlas(r->font);
    if (a->dirty_y1 > a->dirty_y0) {
        r->gl.TexSubImage2D(GL_TEXTURE_2D, 0, 0, a->dirty_y0, a->w, a->dirty_y1 - a->dirty_y0,
                            GL_ALPHA, GL_UNSIGNED_BYTE,
                            a->pixels + (size_t)a->dirty_y0 * (size_t)a->w);
        a->dirty_y0 = a->h;
        a->dirty_y1 = 0;
    }
    if (!r->geom.n) return;
    keep_colours(r);
    stv__vtx *v = r->geom.v;
    r->gl.VertexPointer(2, GL_FLOAT, sizeof *v, &v->x);
    r->gl.TexCoordPointer(2, GL_FLOAT, sizeof *v, &v->u);
    r->gl.ColorPointer(4, GL_UNSIGNED_BYTE, sizeof *v, v->c);
    /* One draw per run of glyph (textured) or plain triangles, in order:
     * plain ones, nearly every pixel drawn, skip llvmpipe's texture
     * sampling (it sampled the atlas's white texel: colour x 1, the same
     * pixels). */
    const float wu = r->geom.white_u, wv = r->geom.white_v;
    /* glyphs on the pixel grid sample the atlas at the nearest texel (the
     * same pixels as linear, measured on every figure of three vehicles,
     * and 6 % of a figure's draw time less) */
    const GLint filter = r->force_filter         ? r->force_filter
                         : r->geom.smooth_glyphs ? GL_LINEAR
                                                 : GL_NEAREST;
    if (filter != r->filter) {
        r->gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, filter);
        r->gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, filter);
        r->filter = filter;
    }
    /* runs of plain triangles, glyphs (the atlas) and strokes (the ramp) */
    enum { PLAIN, GLYPH, STROKE };
    const size_t *runs = r->geom.ramp_runs, nruns = r->geom.n_ramp_runs;
    size_t next_run = 0, first = 0;
    int bound = GLYPH; /* the atlas is bound between batches */
    int kind = -1;
    for (size_t i = 0; i <= r->geom.n; i += 3) {
        int k = -1;
        if (i < r->geom.n) {
            while (next_run < nruns && runs[2 * next_run + 1] <= i) next_run++;
            k = next_run < nruns && runs[2 * next_run] <= i ? STROKE
                : v[i].u != wu || v[i].v != wv              ? GLYPH
                                                            : PLAIN;
        }
        if (k == kind) continue;
        if (kind >= 0) {
            if (kind == PLAIN) {
                r->gl.Disable(GL_TEXTURE_2D);
            } else {
                r->gl.Enable(GL_TEXTURE_2D);
                if (bound != kind)
                    r->gl.BindTexture(GL_TEXTURE_2D, kind == STROKE ? r->ramp_tex : r->tex);
                bound = kind;
            }
            r->gl.DrawArrays(GL_TRIANGLES, (GLint)first, (GLsizei)(i - first));
        }
        first = i;
        kind = k;
    }
    if (bound != GLYPH) r->gl.BindTexture(GL_TEXTURE_2D, r->tex);
    r->geom.n_ramp_runs = 0;
    r->geom.n = 0;
    r->geom.smooth_glyphs = 0;
}

static void set_clip(void *p, int x, int y, int w, int h)
{
    stv_renderer *r = p;
    if (r->clip[0] == x && r->clip[1] == y && r->clip[2] == w && r->clip[3] == h) return;
    flush(r);
    r->clip[0] = x;
    r->clip[1] = y;
    r->clip[2] = w;
    r->clip[3] = h;
    r->gl.Scissor(x, r->cur_h - (y + h), w < 0 ? 0 : w, h < 0 ? 0 : h);
}

/* Draws f into the framebuffer and reads it back into r->pixels. */
static int render(stv_renderer *r, const stv_figure *f, stv_error *err)
{
    if (!f) return stv_error_set(err, STV_ERR_INPUT, "render: NULL figure");
    int rc = stv_figure_status(f, err);
    if (rc) {
        stv_error_wrap(err, "render: figure \"%s\"", f->title ? f->title : "(untitled)");
        return rc;
    }
    int W = f->width, H = f->height;
    if (W > r->max_w || H > r->max_h)
        return stv_error_set(err, STV_ERR_INPUT, "render: %dx%d is larger than the %dx%d limit", W,
                             H, r->max_w, r->max_h);
    memset(&r->stats, 0, sizeof r->stats);
    double t0 = stv__now_ms();
    stv_figure_layout *L;
    if ((rc = stv__layout(f, r->font, &L, err))) return rc;
    double t1 = stv__now_ms();
    r->stats.layout_ms = t1 - t0;
    if ((rc = r->be->make_current(r->glctx, err)) || (rc = ensure_fbos(r, W, H, err))) {
        stv_figure_layout_free(L);
        return rc;
    }
    while (r->gl.GetError() != GL_NO_ERROR) {
    }
    r->gl.BindFramebuffer(GL_FRAMEBUFFER, r->samples > 1 ? r->fbo_ms : r->fbo);
    r->gl.Viewport(0, 0, W, H);
    r->gl.MatrixMode(GL_PROJECTION);
    r->gl.LoadIdentity();
    r->gl.Ortho(0, W, H, 0, -1, 1); /* pixel coordinates, y down */
    r->gl.MatrixMode(GL_MODELVIEW);
    r->gl.LoadIdentity();
    r->gl.Disable(GL_DEPTH_TEST);
    r->gl.Disable(GL_CULL_FACE);
    r->gl.Enable(GL_BLEND);
    r->gl.BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    r->gl.Enable(GL_TEXTURE_2D);
    r->gl.BindTexture(GL_TEXTURE_2D, r->tex);
    r->gl.TexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);
    r->gl.EnableClientState(GL_VERTEX_ARRAY);
    r->gl.EnableClientState(GL_TEXTURE_COORD_ARRAY);
    r->gl.EnableClientState(GL_COLOR_ARRAY);
    if (r->samples > 1) r->gl.Enable(GL_MULTISAMPLE);
    r->gl.Disable(GL_SCISSOR_TEST);
    r->gl.ColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    r->gl.ClearColor(f->background.r, f->background.g, f->background.b, 1);
    r->gl.Clear(GL_COLOR_BUFFER_BIT);
    /* alpha stays 1 where it was cleared, so a pixel's 4 bytes compare as
     * its colour (the encoder reads whole words) */
    r->gl.ColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_FALSE);
    r->gl.Enable(GL_SCISSOR_TEST);
    r->cur_h = H;
    r->clip[0] = r->clip[1] = 0;
    r->clip[2] = W;
    r->clip[3] = H;
    r->gl.Scissor(0, 0, W, H);
    stv__atlas *a = stv__font_atlas(r->font);
    if (a->generation != r->tex_generation) r->tex_generation = a->generation;
    stv__font_on_full(r->font, flush, r);
    r->geom.n = 0;
    r->geom.n_ramp_runs = 0;
    r->geom.smooth_glyphs = 0;
    r->geom.failed = 0;
    r->geom.triangles = 0;
    r->geom.n_boxes = 0;
    memset(r->drawn, 0, sizeof r->drawn);
    r->ndrawn = 0;
    r->keys[0] = (uint32_t)stv__rgba(f->background, 1).c[0] << 16 |
                 (uint32_t)stv__rgba(f->background, 1).c[1] << 8 | stv__rgba(f->background, 1).c[2];
    r->nkeys = 1;
    stv__gl_painter p;
    stv__gl_painter_init(&p, &r->geom, r->font, set_clip, r);
    rc = stv__paint(&p.base, f, L, err);
    stv_figure_layout_free(L);
    flush(r);
    stv__font_on_full(r->font, NULL, NULL);
    r->gl.Finish();
    double t2 = stv__now_ms();
    r->stats.draw_ms = t2 - t1;
    r->stats.text_ms = p.base.text_ms;
    r->stats.triangles = r->geom.triangles;
    if (rc) return rc;
    if (r->samples > 1) {
        r->gl.Disable(GL_SCISSOR_TEST);
        r->gl.BindFramebuffer(GL_READ_FRAMEBUFFER, r->fbo_ms);
        r->gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, r->fbo);
        r->gl.BlitFramebuffer(0, 0, W, H, 0, 0, W, H, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    }
    r->gl.BindFramebuffer(GL_READ_FRAMEBUFFER, r->fbo);
    size_t need = (size_t)W * (size_t)H * 4;
    if (need > r->pixels_cap) {
        uint8_t *np = realloc(r->pixels, need);
        if (!np)
            return stv_error_set(err, STV_ERR_NOMEM, "render: out of memory for %dx%d pixels", W,
                                 H);
        r->pixels = np;
        r->pixels_cap = need;
    }
    /* RGBA as the framebuffer holds it: a copy, where GL_RGB was a
     * per-pixel conversion (18 M instructions a 1600x1000 figure) */
    r->gl.PixelStorei(GL_PACK_ALIGNMENT, 4);
    r->gl.ReadPixels(0, 0, W, H, GL_RGBA, GL_UNSIGNED_BYTE, r->pixels);
    GLenum e = r->gl.GetError();
    r->stats.readback_ms = stv__now_ms() - t2;
    if (e != GL_NO_ERROR)
        return stv_error_set(err, STV_ERR_GL, "gl: error 0x%x while rendering", (unsigned)e);
    return 0;
}

static int encode(stv_renderer *r, const stv_figure *f, FILE *fp, stv_buf *buf, stv_error *err)
{
    double t0 = stv__now_ms();
    size_t before = buf ? buf->len : 0;
    stv__png_desc d = {
        {r->pixels, f->width, f->height, r->keys, r->nkeys, r->geom.boxes, r->geom.n_boxes},
        r->dpi,
        f->title,
        "stv " STV_VERSION,
        f->source};
    stv__palette_info info;
    int rc = stv__png_write(r->enc, &d, fp, buf, &info, err);
    r->stats.encode_ms = stv__now_ms() - t0;
    r->stats.png_indexed = info.indexed;
    r->stats.png_psnr = info.psnr;
    r->stats.png_text_err = info.text_err;
    r->stats.png_colours = info.unique;
    r->stats.palette_ms = info.palette_ms;
    r->stats.deflate_ms = info.deflate_ms;
    if (buf) r->stats.png_bytes = buf->len - before;
    return rc;
}

int stv_render_png_buf(stv_renderer *r, const stv_figure *f, stv_buf *out, stv_error *err)
{
    if (!r || !out) return stv_error_set(err, STV_ERR_INPUT, "render: NULL renderer or buffer");
    int rc = render(r, f, err);
    return rc ? rc : encode(r, f, NULL, out, err);
}

int stv_render_png_file(stv_renderer *r, const stv_figure *f, const char *path, stv_error *err)
{
    if (!r || !path) return stv_error_set(err, STV_ERR_INPUT, "render: NULL renderer or path");
    int rc = render(r, f, err);
    if (rc) return rc;
    FILE *fp = fopen(path, "wb");
    if (!fp) return stv_error_set(err, STV_ERR_IO, "%s: %s", path, strerror(errno));
    rc = encode(r, f, fp, NULL, err);
    long size = ftell(fp);
    if (fclose(fp) != 0 && !rc)
        rc = stv_error_set(err, STV_ERR_IO, "%s: %s", path, strerror(errno));
    if (rc) {
        remove(path);
        return rc;
    }
    r->stats.png_bytes = size > 0 ? (size_t)size : 0;
    return 0;
}

int stv_render_rgb(stv_renderer *r, const stv_figure *f, unsigned char **rgb, int *width,
                   int *height, stv_error *err)
{
    *rgb = NULL;
    if (!r) return stv_error_set(err, STV_ERR_INPUT, "render: NULL renderer");
    int rc = render(r, f, err);
    if (rc) return rc;
    int W = f->width, H = f->height;
    unsigned char *o = malloc((size_t)W * (size_t)H * 3);
    if (!o) return stv_error_set(err, STV_ERR_NOMEM, "render: out of memory");
    for (int y = 0; y < H; y++) {
        const uint8_t *p = r->pixels + (size_t)(H - 1 - y) * (size_t)W * 4;
        unsigned char *q = o + (size_t)y * (size_t)W * 3;
        for (int x = 0; x < W; x++, p += 4, q += 3) memcpy(q, p, 3);
    }
    *rgb = o;
    *width = W;
    *height = H;
    return 0;
}

int stv_renderer_layout(stv_renderer *r, const stv_figure *f, stv_figure_layout **out,
                        stv_error *err)
{
    if (!r) return stv_error_set(err, STV_ERR_INPUT, "render: NULL renderer");
    return stv__layout(f, r->font, out, err);
}

stv_render_stats stv_renderer_stats(const stv_renderer *r)
{
    stv_render_stats z = {0};
    return r ? r->stats : z;
}

const int *stv__renderer_glyph_boxes(const stv_renderer *r, size_t *n)
{
    *n = r ? r->geom.n_boxes : 0;
    return r ? r->geom.boxes : NULL;
}

const uint32_t *stv__renderer_keys(const stv_renderer *r, int *n)
{
    *n = r ? r->nkeys : 0;
    return r ? r->keys : NULL;
}

void stv__renderer_force_atlas_filter(stv_renderer *r, int linear)
{
    r->force_filter = linear < 0 ? 0 : linear ? GL_LINEAR : GL_NEAREST;
}

stv__font *stv__renderer_font(const stv_renderer *r)
{
    return r->font;
}

int stv__renderer_dpi(const stv_renderer *r)
{
    return r->dpi;
}

const char *stv_renderer_gl_name(const stv_renderer *r)
{
    return r ? r->gl_name : "";
}
