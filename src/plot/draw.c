/* draw.c: CPU tessellation of strokes, fills and markers into triangles.
 *
 * Antialiasing is geometric (as nanovg): every convex fill and translucent
 * stroke gets a 1 px fringe whose outer vertices have alpha 0, and an
 * opaque stroke's segment is one quad whose coverage falls to 0 over its
 * outer 1 px on either side (the ramp texture, plot.h), so edges get
 * exact-ish coverage without relying on multisampling or glLineWidth. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "plot/plot.h"

#define PI_F 3.14159265358979f

stv__rgba8 stv__rgba(stv_color c, float alpha)
{
    stv__rgba8 r;
    float a = c.a * alpha;
    float v[4] = {c.r, c.g, c.b, a};
    for (int i = 0; i < 4; i++) {
        float x = v[i] < 0 ? 0 : v[i] > 1 ? 1 : v[i];
        r.c[i] = (uint8_t)lroundf(x * 255.0f);
    }
    return r;
}

static stv__rgba8 with_alpha(stv__rgba8 c, float a)
{
    c.c[3] = (uint8_t)lroundf((float)c.c[3] * a);
    return c;
}

/* The array p of *cap items of `size` bytes with room for `need` (doubling
 * from `first`): p itself, or where realloc moved it; NULL when out of
 * memory, which fails the batch (g->failed) and leaves p as it was. */
static void *grow(stv__geom *g, void *p, size_t *cap, size_t need, size_t size, size_t first)
{
    if (need <= *cap) return p;
    size_t n = *cap ? *cap : first;
    while (n < need) n *= 2;
    void *q = realloc(p, n * size);
    if (!q) {
        g->failed = 1;
        return NULL;
    }
    *cap = n;
    return q;
}

static stv__vtx *reserve(stv__geom *g, size_t n)
{
    if (g->failed) return NULL;
    stv__vtx *grown = grow(g, g->v, &g->cap, g->n + n, sizeof *g->v, 4096);
    if (!grown) return NULL;
    g->v = grown;
    stv__vtx *v = g->v + g->n;
    g->n += n;
    g->triangles += n / 3;
    return v;
}

static void put(stv__vtx *v, const stv__geom *g, float x, float y, stv__rgba8 c)
{
    v->x = x;
    v->y = y;
    v->u = g->white_u;
    v->v = g->white_v;
    memcpy(v->c, c.c, 4);
}

void stv__tri(stv__geom *g, float x0, float y0, float x1, float y1, float x2, float y2,
              stv__rgba8 c)
{
    stv__vtx *v = reserve(g, 3);
    if (!v) return;
    put(v, g, x0, y0, c);
    put(v + 1, g, x1, y1, c);
    put(v + 2, g, x2, y2, c);
}

/* Quad a-b-c-d (in order around) with per-corner colours. */
static void quad4(stv__geom *g, const float *a, const float *b, const float *c, const float *d,
                  stv__rgba8 ca, stv__rgba8 cb, stv__rgba8 cc, stv__rgba8 cd)
{
    stv__vtx *v = reserve(g, 6);
    if (!v) return;
    put(v, g, a[0], a[1], ca);
    put(v + 1, g, b[0], b[1], cb);
    put(v + 2, g, c[0], c[1], cc);
    put(v + 3, g, a[0], a[1], ca);
    put(v + 4, g, c[0], c[1], cc);
    put(v + 5, g, d[0], d[1], cd);
}

void stv__rect(stv__geom *g, float x, float y, float w, float h, stv__rgba8 c)
{
    float a[2] = {x, y}, b[2] = {x + w, y}, cc[2] = {x + w, y + h}, d[2] = {x, y + h};
    quad4(g, a, b, cc, d, c, c, c, c);
}

/* Textured quads are glyphs: their pixel boxes are kept so the PNG encoder
 * can hold text to a tighter bound than the rest. */
static void keep_box(stv__geom *g, const float p[8])
{
    int *boxes = grow(g, g->boxes, &g->cap_boxes, g->n_boxes + 1, 4 * sizeof *g->boxes, 1024);
    if (!boxes) return;
    g->boxes = boxes;
    float x0 = p[0], x1 = p[0], y0 = p[1], y1 = p[1];
    for (int i = 1; i < 4; i++) {
        x0 = fminf(x0, p[2 * i]);
        x1 = fmaxf(x1, p[2 * i]);
        y0 = fminf(y0, p[2 * i + 1]);
        y1 = fmaxf(y1, p[2 * i + 1]);
    }
    if (!(x0 > -1e6f && x1 < 1e6f && y0 > -1e6f && y1 < 1e6f)) return; /* off any figure */
    int *b = g->boxes + 4 * g->n_boxes++;
    b[0] = (int)floorf(x0);
    b[1] = (int)floorf(y0);
    b[2] = (int)ceilf(x1);
    b[3] = (int)ceilf(y1);
}

/* The two triangles of textured quad corners p[0..3] (in order around),
 * one colour. */
static void put_quad_uv(stv__vtx *v, const float *const p[4], const float uv[4][2], stv__rgba8 c)
{
    static const int idx[6] = {0, 1, 2, 0, 2, 3};
    for (int i = 0; i < 6; i++) {
        v[i].x = p[idx[i]][0];
        v[i].y = p[idx[i]][1];
        v[i].u = uv[idx[i]][0];
        v[i].v = uv[idx[i]][1];
        memcpy(v[i].c, c.c, 4);
    }
}

void stv__quad_uv(stv__geom *g, const float p[8], float u0, float v0, float u1, float v1,
                  stv__rgba8 c)
{
    stv__vtx *v = reserve(g, 6);
    if (!v) return;
    keep_box(g, p);
    const float *const corners[4] = {p, p + 2, p + 4, p + 6};
    const float uv[4][2] = {{u0, v0}, {u1, v0}, {u1, v1}, {u0, v1}};
    put_quad_uv(v, corners, uv, c);
}

/* Stroke quad a-b-c-d whose a-b edge lies on one outer rail and c-d on the
 * other, 2 hw apart: its coverage comes from the ramp texture (plot.h).
 * Two triangles a segment where a core and two fringes took six (and
 * llvmpipe shaded each 4x4 block a thin line crosses three times): a
 * figure's draw 4.2 -> 3.6 ms (bench_figures). */
static void ramp_quad(stv__geom *g, const float *a, const float *b, const float *c, const float *d,
                      float hw, stv__rgba8 col)
{
    const size_t first = g->n;
    stv__vtx *v = reserve(g, 6);
    if (!v) return;
    if (g->n_ramp_runs && g->ramp_runs[2 * g->n_ramp_runs - 1] == first) {
        g->ramp_runs[2 * g->n_ramp_runs - 1] = g->n; /* the run goes on */
    } else {
        size_t *runs = grow(g, g->ramp_runs, &g->cap_ramp_runs, g->n_ramp_runs + 1,
                            2 * sizeof *g->ramp_runs, 64);
        if (!runs) return;
        g->ramp_runs = runs;
        g->ramp_runs[2 * g->n_ramp_runs] = first;
        g->ramp_runs[2 * g->n_ramp_runs + 1] = g->n;
        g->n_ramp_runs++;
    }
    /* texel centres: t(0) is texel 0's, t(2 hw) far past texel K's */
    const float side = STV__RAMP_K + 1, t0 = 0.5f / side, t1 = (2 * hw * STV__RAMP_K + 0.5f) / side;
    const float *const corners[4] = {a, b, c, d};
    const float uv[4][2] = {{t1, t0}, {t1, t0}, {t0, t1}, {t0, t1}};
    put_quad_uv(v, corners, uv, col);
}

void stv__fill_convex(stv__geom *g, const float *xy, size_t n, stv__rgba8 c)
{
    if (n < 3) return;
    /* orientation, so normals point outward */
    float area = 0;
    for (size_t i = 0; i < n; i++) {
        size_t j = (i + 1) % n;
        area += xy[2 * i] * xy[2 * j + 1] - xy[2 * j] * xy[2 * i + 1];
    }
    if (fabsf(area) < 1e-6f) return;
    float sgn = area > 0 ? 1.0f : -1.0f;
    float *in = malloc(n * 4 * sizeof *in);
    if (!in) {
        g->failed = 1;
        return;
    }
    float *out = in + 2 * n;
    for (size_t i = 0; i < n; i++) {
        size_t p = (i + n - 1) % n, q = (i + 1) % n;
        float dx0 = xy[2 * i] - xy[2 * p], dy0 = xy[2 * i + 1] - xy[2 * p + 1];
        float dx1 = xy[2 * q] - xy[2 * i], dy1 = xy[2 * q + 1] - xy[2 * i + 1];
        float l0 = hypotf(dx0, dy0), l1 = hypotf(dx1, dy1);
        if (l0 < 1e-6f) l0 = 1e-6f;
        if (l1 < 1e-6f) l1 = 1e-6f;
        /* outward normal of each edge (y down, so for area > 0 it is (dy, -dx)) */
        float n0x = sgn * dy0 / l0, n0y = -sgn * dx0 / l0, n1x = sgn * dy1 / l1,
              n1y = -sgn * dx1 / l1;
        float mx = n0x + n1x, my = n0y + n1y, ml = mx * n0x + my * n0y;
        if (ml < 0.2f) ml = 0.2f; /* cap the miter at very sharp corners */
        mx /= ml;
        my /= ml;
        in[2 * i] = xy[2 * i] - mx * 0.5f;
        in[2 * i + 1] = xy[2 * i + 1] - my * 0.5f;
        out[2 * i] = xy[2 * i] + mx * 0.5f;
        out[2 * i + 1] = xy[2 * i + 1] + my * 0.5f;
    }
    for (size_t i = 1; i + 1 < n; i++)
        stv__tri(g, in[0], in[1], in[2 * i], in[2 * i + 1], in[2 * i + 2], in[2 * i + 3], c);
    stv__rgba8 c0 = with_alpha(c, 0);
    for (size_t i = 0; i < n; i++) {
        size_t j = (i + 1) % n;
        quad4(g, &in[2 * i], &out[2 * i], &out[2 * j], &in[2 * j], c, c0, c0, c);
    }
    free(in);
}

static void disc(stv__geom *g, float cx, float cy, float r, stv__rgba8 c)
{
    if (!(r > 0) || !(r < 1e6f)) return; /* NaN, inf or empty: nothing to draw */
    int n = (int)(r * 2.5f) + 8;
    if (n > 64) n = 64;
    float xy[128];
    for (int i = 0; i < n; i++) {
        float a = 2 * PI_F * (float)i / (float)n;
        xy[2 * i] = cx + r * cosf(a);
        xy[2 * i + 1] = cy + r * sinf(a);
    }
    stv__fill_convex(g, xy, (size_t)n, c);
}

/* Solid stroke of one polyline run. */
static void stroke_solid(stv__geom *g, const float *p, size_t n, float width, stv__rgba8 c,
                         int closed)
{
    if (n < 2) return;
    float alpha = 1;
    if (width < 1) {
        alpha = width;
        width = 1;
    } /* thin lines: fade, not thin */
    stv__rgba8 ci = with_alpha(c, alpha), c0 = with_alpha(c, 0);
    /* the outer rails half a pixel past the line's edge, the inner ones half
     * a pixel inside it: the coverage fades between them, so it sums to the
     * width */
    const float hw_in = width * 0.5f - 0.5f, hw_out = width * 0.5f + 0.5f;
    /* An opaque line is one quad a segment, its fade from the ramp. A
     * translucent one keeps a core and two fringes: where a short segment
     * turns sharply its quad folds over itself, and a translucent line
     * drawn twice there showed a dark dot (bottoms of V's of faded lines,
     * 87 pixels at 200 x 200); an opaque one drawn twice looks the same. */
    const int one_quad = ci.c[3] == 255;
    size_t m = closed ? n + 1 : n;
    /* the previous vertex's rails: outer-left, inner-left, inner-right,
     * outer-right */
    float prev[4][2] = {{0}};
    int have_prev = 0;
    for (size_t k = 0; k < m; k++) {
        size_t i = k % n;
        const float *cur = &p[2 * i];
        /* directions of the segments into and out of this vertex (closed
         * polylines wrap around, so the first and last joins match) */
        float dinx = 0, diny = 0, doutx = 0, douty = 0;
        int has_in = closed || k > 0, has_out = closed || k + 1 < n;
        if (has_in) {
            size_t j = (i + n - 1) % n;
            dinx = cur[0] - p[2 * j];
            diny = cur[1] - p[2 * j + 1];
            float l = hypotf(dinx, diny);
            if (l > 0) {
                dinx /= l;
                diny /= l;
            } else
                has_in = 0;
        }
        if (has_out) {
            size_t j = (i + 1) % n;
            doutx = p[2 * j] - cur[0];
            douty = p[2 * j + 1] - cur[1];
            float l = hypotf(doutx, douty);
            if (l > 0) {
                doutx /= l;
                douty /= l;
            } else
                has_out = 0;
        }
        if (!has_in && !has_out) continue;
        float nx, ny, scale = 1;
        int round_join = 0;
        if (has_in && has_out) {
            float n0x = -diny, n0y = dinx, n1x = -douty, n1y = doutx;
            float mx = n0x + n1x, my = n0y + n1y, ml = hypotf(mx, my);
            float cosang = dinx * doutx + diny * douty;
            if (cosang < -0.5f || ml < 1e-3f) {
                round_join = 1; /* sharper than 120 degrees: break and round */
                nx = n0x;
                ny = n0y;
            } else {
                nx = mx / ml;
                ny = my / ml;
                scale = 1.0f / (nx * n0x + ny * n0y);
            }
        } else if (has_in) {
            nx = -diny;
            ny = dinx;
        } else {
            nx = -douty;
            ny = doutx;
        }
        float rails[4][2] = {
            {cur[0] + nx * hw_out * scale, cur[1] + ny * hw_out * scale},
            {cur[0] + nx * hw_in * scale, cur[1] + ny * hw_in * scale},
            {cur[0] - nx * hw_in * scale, cur[1] - ny * hw_in * scale},
            {cur[0] - nx * hw_out * scale, cur[1] - ny * hw_out * scale},
        };
        if (have_prev && one_quad) {
            ramp_quad(g, prev[0], rails[0], rails[3], prev[3], hw_out, ci);
        } else if (have_prev) {
            quad4(g, prev[0], rails[0], rails[1], prev[1], c0, c0, ci, ci);
            if (hw_in > 0) quad4(g, prev[1], rails[1], rails[2], prev[2], ci, ci, ci, ci);
            quad4(g, prev[2], rails[2], rails[3], prev[3], ci, ci, c0, c0);
        }
        if (round_join) {
            /* end the run with the incoming normal, disc, restart outgoing */
            disc(g, cur[0], cur[1], width * 0.5f, ci);
            float n1x = -douty, n1y = doutx;
            float r2[4][2] = {
                {cur[0] + n1x * hw_out, cur[1] + n1y * hw_out},
                {cur[0] + n1x * hw_in, cur[1] + n1y * hw_in},
                {cur[0] - n1x * hw_in, cur[1] - n1y * hw_in},
                {cur[0] - n1x * hw_out, cur[1] - n1y * hw_out},
            };
            memcpy(prev, r2, sizeof prev);
        } else {
            memcpy(prev, rails, sizeof prev);
        }
        have_prev = 1;
    }
}

int stv__dash_pattern(stv_dash d, float w, float out[4])
{
    /* matplotlib's patterns, scaled with the line width (min 1 px) */
    if (w < 1) w = 1;
    switch (d) {
    case STV_DASH_DASHED:
        out[0] = 3.7f * w;
        out[1] = 1.6f * w;
        return 2;
    case STV_DASH_DOTTED:
        out[0] = 1.0f * w;
        out[1] = 1.65f * w;
        return 2;
    case STV_DASH_DASHDOT:
        out[0] = 6.4f * w;
        out[1] = 1.6f * w;
        out[2] = 1.0f * w;
        out[3] = 1.6f * w;
        return 4;
    default:
        return 0;
    }
}

/* Open polylines are thinned before they are stroked: a point is dropped
 * when every point it stands for lies within STV__THIN_TOL_PX (plot.h) of the chord
 * that replaces them, so no peak wider than that is lost (a 2000-point
 * response across 1400 px is mostly sub-pixel segments, and each segment
 * costs llvmpipe a quad). A chord stands for at most DECIMATE_SPAN
 * points, which bounds the work at n x DECIMATE_SPAN. */
#define DECIMATE_SPAN 64

static int near_chord(const float *p, size_t a, size_t b)
{
    const float ax = p[2 * a], ay = p[2 * a + 1];
    const float dx = p[2 * b] - ax, dy = p[2 * b + 1] - ay, l2 = dx * dx + dy * dy;
    for (size_t j = a + 1; j < b; j++) {
        const float ex = p[2 * j] - ax, ey = p[2 * j + 1] - ay;
        const float t = l2 > 0 ? (ex * dx + ey * dy) / l2 : 0;
        if (!(t >= 0 && t <= 1)) return 0; /* a point behind either end: a turn */
        const float cx = ex - t * dx, cy = ey - t * dy;
        if (cx * cx + cy * cy > STV__THIN_TOL_PX * STV__THIN_TOL_PX) return 0;
    }
    return 1;
}

size_t stv__polyline_thin(const float *p, size_t n, float *out)
{
    if (n < 3) {
        memcpy(out, p, n * 2 * sizeof *p);
        return n;
    }
    size_t a = 0, m = 1;
    out[0] = p[0];
    out[1] = p[1];
    for (size_t i = 1; i + 1 < n; i++)
        if (i + 1 - a > DECIMATE_SPAN || !near_chord(p, a, i + 1)) {
            out[2 * m] = p[2 * i];
            out[2 * m + 1] = p[2 * i + 1];
            m++;
            a = i;
        }
    out[2 * m] = p[2 * (n - 1)];
    out[2 * m + 1] = p[2 * (n - 1) + 1];
    return m + 1;
}

/* A solid run, thinned first when it is open and long (dashes are cut from
 * the full polyline before, so they fall where they did). */
static void stroke_thin(stv__geom *g, const float *p, size_t n, float width, stv__rgba8 c,
                        int closed)
{
    if (closed || n <= 8) {
        stroke_solid(g, p, n, width, c, closed);
        return;
    }
    float *thin = malloc(n * 2 * sizeof *thin);
    if (!thin) {
        g->failed = 1;
        return;
    }
    stroke_solid(g, thin, stv__polyline_thin(p, n, thin), width, c, 0);
    free(thin);
}

void stv__stroke(stv__geom *g, const float *xy, size_t n, float width, stv__rgba8 c,
                 const float *dash, int nd, int closed)
{
    if (n < 2 || width <= 0) return;
    if (!dash || nd <= 0) {
        stroke_thin(g, xy, n, width, c, closed);
        return;
    }
    /* Walk the arc length, emitting "on" pieces as separate solid runs. */
    size_t m = closed ? n + 1 : n;
    float *run = malloc((m * 2 + 4) * 2 * sizeof *run);
    if (!run) {
        g->failed = 1;
        return;
    }
    size_t rn = 0;
    int di = 0;
    float left = dash[0];
    int on = 1;
    run[rn * 2] = xy[0];
    run[rn * 2 + 1] = xy[1];
    rn = 1;
    for (size_t k = 1; k < m; k++) {
        const float *a = &xy[2 * ((k - 1) % n)], *b = &xy[2 * (k % n)];
        float dx = b[0] - a[0], dy = b[1] - a[1], len = hypotf(dx, dy), pos = 0;
        while (len - pos > left) {
            pos += left;
            float px = a[0] + dx * pos / len, py = a[1] + dy * pos / len;
            if (on) {
                run[rn * 2] = px;
                run[rn * 2 + 1] = py;
                rn++;
                stroke_thin(g, run, rn, width, c, 0);
            }
            rn = 0;
            on = !on;
            di = (di + 1) % nd;
            left = dash[di];
            if (on) {
                run[0] = px;
                run[1] = py;
                rn = 1;
            }
            /* runs are split at dash ends, so they never exceed m + 2 points */
        }
        left -= len - pos;
        if (on) {
            run[rn * 2] = b[0];
            run[rn * 2 + 1] = b[1];
            rn++;
        }
    }
    if (on && rn >= 2) stroke_thin(g, run, rn, width, c, 0);
    free(run);
}

int stv__marker_shape(stv_marker m, float x, float y, float size, float ew, float xy[8], size_t *n,
                      float *w)
{
    float r = size * 0.5f;
    *n = 0;
    if (!(r > 0) || !(r < 1e6f)) return 0; /* a (int) of NaN is undefined */
    switch (m) {
    case STV_MARKER_CIRCLE:
        memcpy(xy, (float[]){x, y, r}, sizeof(float) * 3);
        return 'o';
    case STV_MARKER_SQUARE:
        r *= 0.886f; /* same area as the circle */
        *n = 4;
        memcpy(xy, (float[]){x - r, y - r, x + r, y - r, x + r, y + r, x - r, y + r},
               sizeof(float) * 8);
        return 'p';
    case STV_MARKER_DIAMOND:
        *n = 4;
        memcpy(xy, (float[]){x, y - r * 1.1f, x + r * 0.8f, y, x, y + r * 1.1f, x - r * 0.8f, y},
               sizeof(float) * 8);
        return 'p';
    case STV_MARKER_TRIANGLE:
        *n = 3;
        memcpy(xy, (float[]){x, y - r * 1.15f, x + r, y + r * 0.6f, x - r, y + r * 0.6f},
               sizeof(float) * 6);
        return 'p';
    case STV_MARKER_CROSS: {
        float d = r * 0.7071f;
        *w = ew > 0 ? ew : 1.5f;
        memcpy(xy, (float[]){x - d, y - d, x + d, y + d, x - d, y + d, x + d, y - d},
               sizeof(float) * 8);
        return '+';
    }
    case STV_MARKER_PLUS:
        *w = ew > 0 ? ew : 1.5f;
        memcpy(xy, (float[]){x - r, y, x + r, y, x, y - r, x, y + r}, sizeof(float) * 8);
        return '+';
    default:
        return 0;
    }
}

void stv__marker(stv__geom *g, stv_marker m, float x, float y, float size, stv__rgba8 fill,
                 stv__rgba8 edge, float ew)
{
    float xy[8], w = 0;
    size_t n;
    switch (stv__marker_shape(m, x, y, size, ew, xy, &n, &w)) {
    case 'o': {
        float r = xy[2];
        int k = (int)(r * 2.5f) + 10;
        if (k > 48) k = 48;
        float cxy[96];
        for (int i = 0; i < k; i++) {
            float a = 2 * PI_F * (float)i / (float)k;
            cxy[2 * i] = x + r * cosf(a);
            cxy[2 * i + 1] = y + r * sinf(a);
        }
        if (fill.c[3]) stv__fill_convex(g, cxy, (size_t)k, fill);
        if (ew > 0 && edge.c[3]) stroke_solid(g, cxy, (size_t)k, ew, edge, 1);
        return;
    }
    case 'p':
        if (fill.c[3]) stv__fill_convex(g, xy, n, fill);
        if (ew > 0 && edge.c[3]) stroke_solid(g, xy, n, ew, edge, 1);
        return;
    case '+': {
        stv__rgba8 c = edge.c[3] ? edge : fill;
        stroke_solid(g, xy, 2, w, c, 0);
        stroke_solid(g, xy + 4, 2, w, c, 0);
        return;
    }
    default:
        return;
    }
}
