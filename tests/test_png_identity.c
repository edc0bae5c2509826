/* test_png_identity.c: every PNG stv writes decodes to the pixels it
 * decoded to before the encoder was made faster. For every figure of the
 * thesis report and of every vehicle in tests/data/vehicles and
 * templates/vehicles, the render is encoded, its IDAT stream is inflated
 * by libdeflate and the whole file decoded by libpng (zlib), and both must
 * give, pixel for pixel, what the plain palette of png_reference.h gives
 * for the same render (or the render itself, for an RGB PNG). The thesis
 * figures are then encoded at each lower level of vector instructions the
 * CPU has (png_simd.c) and must be the same bytes. */
#include <dirent.h>
#include <libdeflate.h>
#include <png.h>

#include "check.h"
#include "plot/plot.h"
#include "png_reference.h"
#include "stv/config.h"
#include "stv/figures.h"
#include "stv/render.h"
#include "stv/study.h"

static stv_renderer *R;
static ref_colours REF;

/* the thesis PNGs at the default level, for the other levels to match */
#define MAX_FIGS 128
static stv_buf THESIS[MAX_FIGS];
static int NTHESIS;

typedef struct totals {
    int figures, indexed, lossy;
    size_t bytes;
} totals;

static uint32_t be32(const uint8_t *p)
{
    return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3];
}

/* The PNG's pixels through libdeflate: its IDAT chunks inflated, each row
 * of filter 0 (the encoder writes no other), indices looked up in PLTE.
 * Top-down RGB, or NULL when the file is not what the encoder writes. */
static uint8_t *inflate_idat(const stv_buf *png, int W, int H)
{
    const uint8_t *p = (const uint8_t *)png->data, *end = p + png->len, *plte = NULL;
    uint8_t *z = malloc(png->len), *raw = NULL, *rgb = NULL;
    size_t zlen = 0, nplte = 0;
    int type = -1;
    for (p += 8; p + 12 <= end; p += 12 + be32(p)) {
        uint32_t n = be32(p);
        if (n > (size_t)(end - p) - 12) break;
        if (!memcmp(p + 4, "IHDR", 4)) type = p[8 + 9];
        if (!memcmp(p + 4, "PLTE", 4)) plte = p + 8, nplte = n / 3;
        if (!memcmp(p + 4, "IDAT", 4)) memcpy(z + zlen, p + 8, n), zlen += n;
    }
    int bpp = type == 3 ? 1 : 3;
    size_t stride = (size_t)W * bpp + 1, len = stride * (size_t)H, got = 0;
    raw = malloc(len);
    struct libdeflate_decompressor *d = libdeflate_alloc_decompressor();
    if ((type == 3 && plte) || type == 2) {
        if (libdeflate_zlib_decompress(d, z, zlen, raw, len, &got) == LIBDEFLATE_SUCCESS &&
            got == len) {
            rgb = malloc((size_t)W * H * 3);
            for (int y = 0; y < H && rgb; y++) {
                const uint8_t *r = raw + (size_t)y * stride;
                uint8_t *o = rgb + (size_t)y * W * 3;
                if (r[0] != 0) { /* a filter the encoder does not use */
                    free(rgb);
                    rgb = NULL;
                    break;
                }
                for (int x = 0; x < W; x++) {
                    if (bpp == 3) {
                        memcpy(o + 3 * x, r + 1 + 3 * x, 3);
                    } else if (r[1 + x] < nplte) {
                        memcpy(o + 3 * x, plte + 3 * r[1 + x], 3);
                    } else {
                        free(rgb);
                        rgb = NULL;
                        break;
                    }
                }
            }
        }
    }
    libdeflate_free_decompressor(d);
    free(z);
    free(raw);
    return rgb;
}

/* The PNG's pixels through libpng (zlib), top-down RGB. */
static uint8_t *decode_libpng(const stv_buf *png, int *W, int *H, int *indexed)
{
    png_image im;
    memset(&im, 0, sizeof im);
    im.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_memory(&im, png->data, png->len)) return NULL;
    *indexed = (im.format & PNG_FORMAT_FLAG_COLORMAP) != 0;
    im.format = PNG_FORMAT_RGB;
    uint8_t *px = malloc(PNG_IMAGE_SIZE(im));
    if (px && !png_image_finish_read(&im, NULL, px, 0, NULL)) {
        free(px);
        px = NULL;
    }
    *W = (int)im.width;
    *H = (int)im.height;
    png_image_free(&im);
    return px;
}

static size_t pixels_off(const uint8_t *a, const uint8_t *b, size_t n)
{
    size_t off = 0;
    for (size_t i = 0; i < n; i++) off += memcmp(a + 3 * i, b + 3 * i, 3) != 0;
    return off;
}

static void check_figure(stv_figure *f, const char *name, totals *t, stv_buf *keep)
{
    uint8_t *rgb = NULL, *want = NULL, *zl = NULL, *ld = NULL;
    int W = 0, H = 0, dw = 0, dh = 0, indexed = 0;
    stv_error err = {0};
    stv_buf png = {0};
    CHECK_MSG(stv_render_rgb(R, f, &rgb, &W, &H, &err) == 0, "%s: %s", name, err.msg);
    CHECK_MSG(stv_render_png_buf(R, f, &png, &err) == 0, "%s: %s", name, err.msg);
    if (!rgb || !png.len) goto done;
    size_t nb;
    int nk;
    const int *boxes = stv__renderer_glyph_boxes(R, &nb);
    const uint32_t *keys = stv__renderer_keys(R, &nk);
    want = malloc((size_t)W * H * 3);
    int ref_indexed = ref_decoded(&REF, rgb, W, H, keys, nk, boxes, nb, want);
    if (!ref_indexed) memcpy(want, rgb, (size_t)W * H * 3);
    zl = decode_libpng(&png, &dw, &dh, &indexed);
    CHECK_MSG(zl && dw == W && dh == H, "%s: libpng does not decode it to %dx%d", name, W, H);
    CHECK_MSG(indexed == ref_indexed, "%s: indexed %d, the reference %d", name, indexed,
              ref_indexed);
    if (!zl || dw != W || dh != H) goto done;
    size_t off = pixels_off(zl, want, (size_t)W * H);
    CHECK_MSG(off == 0, "%s: %zu pixels decode (libpng) otherwise than before", name, off);
    ld = inflate_idat(&png, W, H);
    CHECK_MSG(ld && !memcmp(ld, zl, (size_t)W * H * 3),
              "%s: libdeflate inflates the IDAT otherwise than zlib", name);
    t->figures++;
    t->indexed += indexed;
    t->lossy += ref_indexed && memcmp(want, rgb, (size_t)W * H * 3) != 0;
    t->bytes += png.len;
    if (keep) stv_buf_add(keep, png.data, png.len);
done:
    free(rgb);
    free(want);
    free(zl);
    free(ld);
    stv_buf_free(&png);
}

static totals check_study(const stv_config *cfg, const char *what, int keep)
{
    totals t = {0};
    stv_study s;
    stv_error err = {0};
    if (stv_study_run(cfg, &s, &err)) {
        CHECK_MSG(0, "%s: study: %s", what, err.msg);
        return t;
    }
    for (int i = 0; i < stv_figures_count(); i++) {
        if (!stv_figures_applies(&s, i)) continue;
        stv_figure_style st = {.width = 1600, .height = 1000, .source = "test"};
        stv_figure *f = NULL;
        stv_buf csv = {0};
        char name[128], base[64];
        stv_figures_basename(stv_figures_entry(i), base, sizeof base);
        snprintf(name, sizeof name, "%s %s", what, base);
        if (stv_figures_build(&s, i, &st, &f, &csv, &err) == 0)
            check_figure(f, name, &t, keep && NTHESIS < MAX_FIGS ? &THESIS[NTHESIS++] : NULL);
        else
            CHECK_MSG(0, "%s: %s", name, err.msg);
        stv_figure_free(f);
        stv_buf_free(&csv);
    }
    stv_study_free(&s);
    printf("%s: %d figures, %d indexed (%d lossy), mean %.1f KB\n", what, t.figures, t.indexed,
           t.lossy, t.figures ? t.bytes / 1e3 / t.figures : 0.0);
    return t;
}

static void thesis_figures_should_decode_as_before(void)
{
    stv_config cfg;
    stv_config_default(&cfg);
    totals t = check_study(&cfg, "thesis", 1);
    CHECK(t.figures >= 41);
    /* the reference is more than the render: most figures are lossy, so
     * comparing with the render alone would not see a changed palette */
    CHECK_MSG(t.lossy >= t.figures / 2, "%d of %d lossy", t.lossy, t.figures);
}

static int vehicles_in(const char *dir)
{
    DIR *d = opendir(dir);
    CHECK_MSG(d != NULL, "%s: cannot list", dir);
    if (!d) return 0;
    int n = 0;
    char *names[64];
    for (struct dirent *e; (e = readdir(d)) && n < 64;) {
        size_t l = strlen(e->d_name);
        if (l > 4 && !strcmp(e->d_name + l - 4, ".ini")) names[n++] = strdup(e->d_name);
    }
    closedir(d);
    for (int i = 0; i < n; i++) { /* in name order, so the output reads the same each run */
        for (int j = i + 1; j < n; j++)
            if (strcmp(names[j], names[i]) < 0) {
                char *tmp = names[i];
                names[i] = names[j];
                names[j] = tmp;
            }
        char path[1024];
        snprintf(path, sizeof path, "%s/%s", dir, names[i]);
        stv_config cfg;
        stv_error err = {0};
        if (stv_config_load(&cfg, path, &err))
            CHECK_MSG(0, "%s: %s", path, err.msg);
        else
            CHECK(check_study(&cfg, names[i], 0).figures >= 41);
        free(names[i]);
    }
    return n;
}

static void every_vehicle_should_decode_as_before(void)
{
    const char *src = getenv("STV_SOURCE_DIR");
    char dir[1024];
    snprintf(dir, sizeof dir, "%s/tests/data/vehicles", src ? src : ".");
    CHECK(vehicles_in(dir) >= 2);
    snprintf(dir, sizeof dir, "%s/templates/vehicles", src ? src : ".");
    CHECK(vehicles_in(dir) >= 1);
}

static void every_simd_level_should_give_the_same_bytes(void)
{
    int best = stv__png_simd(-1), levels = 0;
    stv_config cfg;
    stv_config_default(&cfg);
    stv_study s;
    stv_error err = {0};
    CHECK(NTHESIS >= 41);
    if (stv_study_run(&cfg, &s, &err)) {
        CHECK_MSG(0, "study: %s", err.msg);
        return;
    }
    for (int level = STV__SIMD_C; level < best; level++) {
        CHECK(stv__png_simd(level) == level);
        levels++;
        for (int i = 0, k = 0; i < stv_figures_count() && k < NTHESIS; i++) {
            if (!stv_figures_applies(&s, i)) continue;
            stv_figure_style st = {.width = 1600, .height = 1000, .source = "test"};
            stv_figure *f = NULL;
            stv_buf csv = {0}, png = {0};
            if (stv_figures_build(&s, i, &st, &f, &csv, &err) == 0 &&
                stv_render_png_buf(R, f, &png, &err) == 0) {
                CHECK_MSG(png.len == THESIS[k].len && !memcmp(png.data, THESIS[k].data, png.len),
                          "figure %d: other bytes at SIMD level %d than at %d", i, level, best);
            } else {
                CHECK_MSG(0, "figure %d: %s", i, err.msg);
            }
            k++;
            stv_figure_free(f);
            stv_buf_free(&csv);
            stv_buf_free(&png);
        }
    }
    stv__png_simd(best);
    printf("SIMD levels below %d checked: %d\n", best, levels);
    stv_study_free(&s);
}

int main(void)
{
    stv_error err = {0};
    if (stv_renderer_open(&R, NULL, &err)) {
        fprintf(stderr, "renderer: %s\n", err.msg);
        return 1;
    }
    RUN(thesis_figures_should_decode_as_before);
    RUN(every_vehicle_should_decode_as_before);
    RUN(every_simd_level_should_give_the_same_bytes);
    for (int i = 0; i < NTHESIS; i++) stv_buf_free(&THESIS[i]);
    stv_renderer_close(R);
    return check_finish();
}
