/* png_write.c: PNG encoding with text chunks and no timestamp; the only
 * place that uses libpng's setjmp error handling. */
#include <png.h>
#include <zlib.h>
#include <setjmp.h>
#include <stdio.h>
#include <string.h>

#include "plot/plot.h"

typedef struct sink {
    FILE *fp;
    stv_buf *buf;
    int failed;
} sink;

static void sink_write(png_structp png, png_bytep data, png_size_t n)
{
    sink *s = png_get_io_ptr(png);
    if (s->fp) {
        if (fwrite(data, 1, n, s->fp) != n) s->failed = 1;
    } else {
        stv_buf_add(s->buf, data, n);
        if (stv_buf_failed(s->buf)) s->failed = 1;
    }
}

static void sink_flush(png_structp png)
{
    (void)png;
}

static void on_error(png_structp png, png_const_charp msg)
{
    char *dst = png_get_error_ptr(png);
    snprintf(dst, 128, "%s", msg);
    png_longjmp(png, 1);
}

static void on_warning(png_structp png, png_const_charp msg)
{
    (void)png;
    (void)msg;
}

int stv__png_write(const stv__png_desc *d, void *fp, stv_buf *buf, stv_error *err)
{
    char msg[128] = "unknown libpng error";
    sink s = {fp, buf, 0};
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, msg, on_error, on_warning);
    if (!png) return stv_error_set(err, STV_ERR_NOMEM, "png: out of memory");
    png_infop info = png_create_info_struct(png);
    /* rows are built before setjmp so nothing allocated inside leaks */
    png_bytep *rows = info ? png_malloc_warn(png, sizeof(png_bytep) * (size_t)d->height) : NULL;
    if (!info || !rows) {
        png_destroy_write_struct(&png, info ? &info : NULL);
        return stv_error_set(err, STV_ERR_NOMEM, "png: out of memory");
    }
    for (int y = 0; y < d->height; y++) /* GL rows are bottom-up */
        rows[y] = (png_bytep)d->rgba + (size_t)(d->height - 1 - y) * (size_t)d->width * 4;
    if (setjmp(png_jmpbuf(png))) {
        png_free(png, rows);
        png_destroy_write_struct(&png, &info);
        return stv_error_set(err, STV_ERR_IO, "png: %s", msg);
    }
    png_set_write_fn(png, &s, sink_write, sink_flush);
    png_set_IHDR(png, info, (png_uint_32)d->width, (png_uint_32)d->height, 8, PNG_COLOR_TYPE_RGB,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    /* Measured on a 1600x1000 figure (bench_render, one core): zlib's RLE
     * strategy with the UP filter takes ~9 ms for 152 kB, against ~45 ms
     * for 147 kB with libpng's defaults (all filters, level 6) and 20-30 ms
     * for levels 1-3 with other filters. Figures are long runs of flat
     * colour, which is exactly what RLE plus UP catches. */
    png_set_compression_level(png, d->level);
    png_set_compression_strategy(png, Z_RLE);
    png_set_filter(png, 0, PNG_FILTER_UP);
    png_text text[3];
    int nt = 0;
    const char *keys[3] = {"Title", "Software", "Source"};
    const char *vals[3] = {d->title, d->software, d->source};
    for (int i = 0; i < 3; i++) {
        if (!vals[i]) continue;
        memset(&text[nt], 0, sizeof text[nt]);
        /* iTXt keeps UTF-8 titles intact (tEXt is Latin-1) */
        int ascii = 1;
        for (const char *p = vals[i]; *p; p++)
            if ((unsigned char)*p >= 0x80) ascii = 0;
        text[nt].compression = ascii ? PNG_TEXT_COMPRESSION_NONE : PNG_ITXT_COMPRESSION_NONE;
        text[nt].key = (png_charp)keys[i];
        text[nt].text = (png_charp)vals[i];
        nt++;
    }
    if (nt) png_set_text(png, info, text, nt);
    png_write_info(png, info);
    png_set_filler(png, 0, PNG_FILLER_AFTER); /* drop the alpha byte */
    png_write_image(png, rows);
    png_write_end(png, info);
    png_free(png, rows);
    png_destroy_write_struct(&png, &info);
    if (s.failed)
        return stv_error_set(err, fp ? STV_ERR_IO : STV_ERR_NOMEM, "png: %s",
                             fp ? "write failed" : "out of memory");
    return 0;
}
