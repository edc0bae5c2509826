/* test_png_deflate.c: the encoder's own fast paths against independent
 * decoders. The zlib stream of png_deflate.c is inflated by libdeflate and
 * by zlib and must give back every byte (and be the same stream at every
 * level of vector instructions); the run scan of the palette must give
 * back every pixel, for runs of every length 1..40 starting at every
 * alignment of a word, in rows from 1 px wide up, rows shifted by a pixel
 * or two, repeated rows and noise. */
#include <libdeflate.h>
#include <zlib.h>

#include "check.h"
#include "plot/plot.h"

static uint32_t rng = 12345;
static uint32_t next_random(void)
{
    rng = rng * 1664525u + 1013904223u;
    return rng >> 8;
}

/* W x H indexed rows (filter byte 0 + W bytes): kind 0 runs of lengths
 * 1..40 in turn, 1 the row above shifted right by y % 3, 2 the row above
 * again, 3 noise, 4 one colour, 5 a piece of a row a few rows up (a glyph
 * drawn again); the kind changes every few rows. */
static uint8_t *make_rows(int W, int H, int ncol)
{
    size_t S = (size_t)W + 1;
    uint8_t *img = malloc(S * (size_t)H);
    int len = 1, c = 0;
    for (int y = 0; y < H; y++) {
        uint8_t *o = img + (size_t)y * S;
        int kind = y == 0 ? 0 : (y / 3) % 6;
        o[0] = 0;
        for (int x = 0; x < W; x++) {
            int v;
            if (kind == 1) {
                int sx = x - y % 3;
                v = sx >= 0 ? o[1 + sx - (long)S] : 0;
            } else if (kind == 2) {
                v = o[1 + x - (long)S];
            } else if (kind == 3) {
                v = (int)(next_random() % (unsigned)ncol);
            } else if (kind == 4) {
                v = y % ncol;
            } else if (kind == 5 && y >= 5 && x >= 17) {
                v = o[1 + x - 17 - 5 * (long)S];
            } else {
                v = c;
                if (--len == 0) {
                    c = (c + 1) % ncol;
                    len = 1 + (c * 7 + y) % 40;
                }
            }
            o[1 + x] = (uint8_t)v;
        }
    }
    return img;
}

static void check_roundtrip(stv__zrows *z, const uint8_t *img, int W, int H, const char *what)
{
    size_t S = (size_t)W + 1, len = S * (size_t)H, cap = 2 * len + 64;
    uint8_t *zb = malloc(cap), *back = malloc(len + 1);
    size_t zlen = stv__zrows_compress(z, img, len, S, zb, cap);
    CHECK_MSG(zlen > 0, "%s %dx%d: no stream", what, W, H);
    if (zlen) {
        struct libdeflate_decompressor *d = libdeflate_alloc_decompressor();
        size_t got = 0;
        enum libdeflate_result r = libdeflate_zlib_decompress(d, zb, zlen, back, len, &got);
        CHECK_MSG(r == LIBDEFLATE_SUCCESS && got == len && !memcmp(back, img, len),
                  "%s %dx%d: libdeflate gives %d, %zu of %zu bytes", what, W, H, (int)r, got, len);
        libdeflate_free_decompressor(d);
        uLongf zl = (uLongf)len;
        memset(back, 0xaa, len);
        int zr = uncompress(back, &zl, zb, (uLong)zlen);
        CHECK_MSG(zr == Z_OK && zl == len && !memcmp(back, img, len), "%s %dx%d: zlib gives %d",
                  what, W, H, zr);
        /* every lower level of vector instructions the CPU has (png_simd.c):
         * the same stream */
        int best = stv__png_simd(-1);
        uint8_t *again = malloc(cap);
        for (int level = STV__SIMD_C; level < best; level++) {
            CHECK(stv__png_simd(level) == level);
            size_t n = stv__zrows_compress(z, img, len, S, again, cap);
            CHECK_MSG(n == zlen && !memcmp(again, zb, zlen), "%s %dx%d: another stream at level %d",
                      what, W, H, level);
        }
        stv__png_simd(best);
        free(again);
        /* a buffer too small for the stream is refused, never overrun */
        size_t small = zlen - 1;
        uint8_t *tight = malloc(small + 16);
        memset(tight + small, 0x5c, 16);
        CHECK_MSG(stv__zrows_compress(z, img, len, S, tight, small) == 0,
                  "%s: a stream of %zu bytes fit in %zu", what, zlen, small);
        int intact = 1;
        for (int k = 0; k < 16; k++) intact &= tight[small + k] == 0x5c;
        CHECK_MSG(intact, "%s: wrote past the end of the buffer", what);
        free(tight);
    }
    free(zb);
    free(back);
}

static void streams_should_inflate_to_the_same_bytes(void)
{
    stv__zrows *z = stv__zrows_new();
    const int sizes[][2] = {{1, 1},   {2, 3},    {7, 5},      {8, 40},   {41, 17},
                            {257, 9}, {300, 64}, {1600, 120}, {4095, 12}};
    for (size_t k = 0; k < sizeof sizes / sizeof *sizes; k++)
        for (int ncol = 2; ncol <= 256; ncol *= 4) {
            uint8_t *img = make_rows(sizes[k][0], sizes[k][1], ncol);
            check_roundtrip(z, img, sizes[k][0], sizes[k][1], "mixed rows");
            free(img);
        }
    /* one colour: matches of 258 over and over, and an image wider than
     * the window (only runs can match there) */
    for (int W = 1000; W <= 40000; W *= 40) {
        size_t S = (size_t)W + 1;
        uint8_t *img = calloc(S, 50);
        check_roundtrip(z, img, W, 50, "blank");
        free(img);
    }
    stv__zrows_free(z);
}

/* every pixel's palette entry has its colour (below 257 colours the
 * palette is exact) */
static void run_scan_should_keep_every_pixel_at(int level)
{
    stv__colours t;
    CHECK(stv__colours_open(&t) == 0);
    /* below 17 px a row's end is scanned pixel by pixel, above it 16 at a
     * time with any remainder (2..7 px rows of these runs have more than a
     * run per 4 pixels: RGB material, not this test's) */
    const int widths[] = {1, 8, 15, 16, 17, 18, 31, 33, 425, 817, 1209, 1600, 1601};
    for (size_t wi = 0; wi < sizeof widths / sizeof *widths; wi++) {
        int W = widths[wi], H = 48;
        uint8_t *rgba = malloc((size_t)W * H * 4), *img = malloc((size_t)(W + 1) * H);
        /* runs of every length 1..40, from every alignment, of 200 colours */
        int len = 1, c = 0, total = 0;
        for (int y = 0; y < H; y++)
            for (int x = 0; x < W; x++) {
                uint8_t *p = rgba + ((size_t)y * W + x) * 4;
                if (y % 7 == 3 && y > 0) { /* the row below again */
                    memcpy(p, p - (size_t)W * 4, 4);
                    continue;
                }
                p[0] = (uint8_t)(c * 37);
                p[1] = (uint8_t)(c * 11 + 5);
                p[2] = (uint8_t)c;
                p[3] = 255;
                if (--len == 0) {
                    c = (c + 1) % 200;
                    len = 1 + total++ % 40;
                }
            }
        uint32_t keys[1] = {0xffffff};
        stv__palette_in in = {rgba, W, H, keys, 1, NULL, 0};
        stv__palette pal;
        stv__palette_info info;
        CHECK_MSG(stv__palette_try(&t, &in, &pal, img, &info) == 1, "W %d level %d: not indexed", W,
                  level);
        CHECK_MSG(info.unique > 0 && info.unique <= 200 && isinf(info.psnr),
                  "W %d level %d: %d colours, %.1f dB", W, level, info.unique, info.psnr);
        int bad = 0;
        for (int y = 0; y < H && info.indexed; y++) {
            const uint8_t *o = img + (size_t)y * (W + 1);
            bad += o[0] != 0;
            for (int x = 0; x < W; x++) {
                const uint8_t *p = rgba + ((size_t)(H - 1 - y) * W + x) * 4; /* GL rows */
                bad += memcmp(pal.rgb[o[1 + x]], p, 3) != 0;
            }
        }
        CHECK_MSG(bad == 0, "W %d level %d: %d pixels wrong", W, level, bad);
        free(rgba);
        free(img);
    }
    stv__colours_close(&t);
}

/* at every level of vector instructions this CPU has (png_simd.c) */
static void run_scan_should_keep_every_pixel(void)
{
    int best = stv__png_simd(-1);
    for (int level = STV__SIMD_C; level <= best; level++) {
        CHECK(stv__png_simd(level) == level);
        run_scan_should_keep_every_pixel_at(level);
    }
    stv__png_simd(best);
}

int main(void)
{
    RUN(streams_should_inflate_to_the_same_bytes);
    RUN(run_scan_should_keep_every_pixel);
    return check_finish();
}
