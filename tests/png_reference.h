/* png_reference.h: what an indexed PNG of stv decodes to, computed the
 * plain way, as the oracle of tests/test_png_identity.c. It is the palette
 * of src/plot/png_palette.c as it was before the encoder was made faster
 * (commit 493ddfa), written without its speed: one hash of colours, one
 * scalar loop per colour and per ramp. The encoder may find its runs,
 * colours and matches however it likes; what a PNG decodes to must stay
 * what this computes, pixel for pixel. Change both together, on purpose. */
#ifndef STV_TEST_PNG_REFERENCE_H
#define STV_TEST_PNG_REFERENCE_H

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define REF_TABLE      (1u << 16)
#define REF_MAX_UNIQUE (REF_TABLE / 2)
#define REF_RAMPS      191
#define REF_MIN_PSNR   45.0
#define REF_MAX_TEXT   8

typedef struct ref_colours {
    uint32_t key[REF_TABLE]; /* colour + 1, 0 = empty */
    int slot[REF_TABLE];
    int n;
    uint32_t rgb[REF_MAX_UNIQUE];
    uint32_t count[REF_MAX_UNIQUE];
    uint8_t out[REF_MAX_UNIQUE][3]; /* the colour it decodes to */
    int err[REF_MAX_UNIQUE], e2[REF_MAX_UNIQUE];
} ref_colours;

static int ref_find(ref_colours *t, uint32_t c)
{
    uint32_t h = (c * 2654435761u) >> 16;
    while (t->key[h] && t->key[h] != c + 1) h = (h + 1) & (REF_TABLE - 1);
    if (t->key[h]) return t->slot[h];
    if (t->n >= (int)REF_MAX_UNIQUE) return -1;
    t->key[h] = c + 1;
    t->slot[h] = t->n;
    t->rgb[t->n] = c;
    t->count[t->n] = 0;
    return t->n++;
}

static int ref_err2(const uint8_t e[3], uint32_t c, int *maxerr)
{
    int d[3] = {(int)(c >> 16) - e[0], (int)(c >> 8 & 255) - e[1], (int)(c & 255) - e[2]}, m = 0;
    for (int k = 0; k < 3; k++)
        if (abs(d[k]) > m) m = abs(d[k]);
    *maxerr = m;
    return d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
}

typedef struct ref_miss {
    uint32_t count, rgb;
    int id;
} ref_miss;

static int ref_by_count(const void *a, const void *b)
{
    const ref_miss *x = a, *y = b;
    if (x->count != y->count) return x->count > y->count ? -1 : 1;
    return x->rgb < y->rgb ? -1 : x->rgb > y->rgb;
}

/* The palette for t's colours (the background, a ramp of levels per
 * drawing colour at one step length, then the most frequent misses), each
 * colour's entry in t->out, t->err, t->e2. */
static void ref_build(ref_colours *t, const uint32_t *keys, int nkeys)
{
    if (t->n <= 256) {
        for (int i = 0; i < t->n; i++) {
            for (int k = 0; k < 3; k++) t->out[i][k] = (uint8_t)(t->rgb[i] >> (16 - 8 * k));
            t->err[i] = t->e2[i] = 0;
        }
        return;
    }
    uint8_t pal[256][3];
    int bg[3] = {(int)(keys[0] >> 16), (int)(keys[0] >> 8 & 255), (int)(keys[0] & 255)};
    for (int k = 0; k < 3; k++) pal[0][k] = (uint8_t)bg[k];
    int rgb[REF_RAMPS][3], nl[REF_RAMPS], first[REF_RAMPS], nr = 0;
    double len[REF_RAMPS], total = 0;
    for (int k = 1; k < nkeys && nr < REF_RAMPS; k++) {
        int c[3] = {(int)(keys[k] >> 16), (int)(keys[k] >> 8 & 255), (int)(keys[k] & 255)};
        double l = sqrt((double)((c[0] - bg[0]) * (c[0] - bg[0]) + (c[1] - bg[1]) * (c[1] - bg[1]) +
                                 (c[2] - bg[2]) * (c[2] - bg[2])));
        if (l < 1) continue;
        memcpy(rgb[nr], c, sizeof c);
        len[nr] = l;
        total += l;
        nr++;
    }
    int n = 1;
    if (nr) {
        double step = total / (REF_RAMPS - nr);
        for (;; step *= 1.05) {
            int used = 0;
            for (int r = 0; r < nr; r++) used += (int)ceil(len[r] / step);
            if (used <= REF_RAMPS) break;
        }
        for (int r = 0; r < nr; r++) {
            nl[r] = (int)ceil(len[r] / step);
            first[r] = n;
            for (int lv = 1; lv <= nl[r]; lv++, n++)
                for (int k = 0; k < 3; k++)
                    pal[n][k] =
                        (uint8_t)(bg[k] + (int)lround((double)(rgb[r][k] - bg[k]) * lv / nl[r]));
        }
    }
    ref_miss *miss = malloc((size_t)t->n * sizeof *miss);
    int nmiss = 0;
    for (int i = 0; i < t->n; i++) {
        uint32_t c = t->rgb[i];
        int w[3] = {(int)(c >> 16) - bg[0], (int)(c >> 8 & 255) - bg[1], (int)(c & 255) - bg[2]};
        int bi = 0, m, bm, be = ref_err2(pal[0], c, &bm);
        for (int r = 0; r < nr && be; r++) {
            int d[3], dd = 0, dw = 0;
            for (int k = 0; k < 3; k++) {
                d[k] = rgb[r][k] - bg[k];
                dd += d[k] * d[k];
                dw += d[k] * w[k];
            }
            if (dw <= 0 || !dd) continue;
            double x = (double)dw / dd * nl[r];
            int lv = x - (int)x >= 0.5 ? (int)x + 1 : (int)x;
            lv = lv < 1 ? 1 : lv > nl[r] ? nl[r] : lv;
            int e = ref_err2(pal[first[r] + lv - 1], c, &m);
            if (e < be) be = e, bm = m, bi = first[r] + lv - 1;
        }
        memcpy(t->out[i], pal[bi], 3);
        t->err[i] = bm;
        t->e2[i] = be;
        if (bm > 2) miss[nmiss++] = (ref_miss){t->count[i], c, i};
    }
    qsort(miss, (size_t)nmiss, sizeof *miss, ref_by_count);
    int first_extra = n;
    for (int i = 0; i < nmiss && n < 256; i++, n++)
        for (int k = 0; k < 3; k++) pal[n][k] = (uint8_t)(miss[i].rgb >> (16 - 8 * k));
    for (int i = 0; i < nmiss; i++) { /* the nearest extra entry if nearer, the first of equals */
        int s = miss[i].id, m, best = -1, be = t->e2[s];
        for (int j = first_extra; j < n; j++) {
            int e = ref_err2(pal[j], miss[i].rgb, &m);
            if (e < be) be = e, best = j;
        }
        if (best < 0) continue;
        t->e2[s] = ref_err2(pal[best], miss[i].rgb, &m);
        t->err[s] = m;
        memcpy(t->out[s], pal[best], 3);
    }
    free(miss);
}

/* What stv's PNG of this render decodes to: fills out (top-down RGB, as
 * rgb) and returns 1 when the PNG is indexed; returns 0 when it is RGB
 * (and then decodes to rgb itself). rgb is top-down; boxes are glyph boxes
 * x0, y0, x1, y1 (top-left origin, exclusive). */
static int ref_decoded(ref_colours *t, const uint8_t *rgb, int W, int H, const uint32_t *keys,
                       int nkeys, const int *boxes, size_t nboxes, uint8_t *out)
{
    memset(t->key, 0, sizeof t->key);
    t->n = 0;
    /* the encoder scans GL rows (bottom-up) into runs, a row equal to the
     * one before it sharing its runs, and gives up past W*H/4 + W runs */
    size_t runs = 0, max_runs = (size_t)W * H / 4 + (size_t)W;
    for (int m = 0; m < H; m++) {
        const uint8_t *row = rgb + (size_t)(H - 1 - m) * W * 3;
        if (runs + (size_t)W > max_runs) return 0;
        int same = m > 0 && !memcmp(row, row + (size_t)W * 3, (size_t)W * 3);
        for (int x = 0; x < W; x++) {
            const uint8_t *p = row + 3 * x;
            if (!same && (x == 0 || memcmp(p, p - 3, 3))) runs++;
            int s = ref_find(t, (uint32_t)p[0] << 16 | (uint32_t)p[1] << 8 | p[2]);
            if (s < 0) return 0;
            t->count[s]++;
        }
    }
    ref_build(t, keys, nkeys);
    double sse = 0;
    int worst = 0;
    for (int i = 0; i < t->n; i++) {
        sse += (double)t->count[i] * t->e2[i];
        if (t->err[i] > worst) worst = t->err[i];
    }
    if (sse > 0 && 10 * log10(255.0 * 255.0 * 3.0 * W * H / sse) < REF_MIN_PSNR) return 0;
    if (worst > REF_MAX_TEXT) {
        for (size_t b = 0; b < nboxes; b++) {
            const int *q = boxes + 4 * b;
            for (int y = q[1] < 0 ? 0 : q[1]; y < q[3] && y < H; y++)
                for (int x = q[0] < 0 ? 0 : q[0]; x < q[2] && x < W; x++) {
                    const uint8_t *p = rgb + ((size_t)y * W + x) * 3;
                    int s = ref_find(t, (uint32_t)p[0] << 16 | (uint32_t)p[1] << 8 | p[2]);
                    if (t->err[s] > REF_MAX_TEXT) return 0;
                }
        }
    }
    for (size_t i = 0; i < (size_t)W * H; i++) {
        const uint8_t *p = rgb + 3 * i;
        memcpy(out + 3 * i, t->out[ref_find(t, (uint32_t)p[0] << 16 | (uint32_t)p[1] << 8 | p[2])],
               3);
    }
    return 1;
}

#endif
