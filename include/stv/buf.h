/* buf.h: a growable byte buffer, the builder for HTML, CSV and PNG-in-memory. */
#ifndef STV_BUF_H
#define STV_BUF_H

#include <stdarg.h>
#include <stddef.h>

/* Zero-initialise (`stv_buf b = {0};`) to get an empty buffer. Once an
 * allocation fails the buffer is marked failed, further appends are no-ops
 * and stv_buf_failed() says so: check once at the end, not after each add. */
typedef struct stv_buf {
    char *data; /* always NUL-terminated when len > 0 or after any add */
    size_t len; /* bytes used, excluding the terminating NUL */
    size_t cap; /* bytes allocated */
    int failed; /* an allocation failed: contents are incomplete */
} stv_buf;

void stv_buf_add(stv_buf *b, const void *bytes, size_t n);
void stv_buf_adds(stv_buf *b, const char *s);
void stv_buf_addc(stv_buf *b, char c);
void stv_buf_printf(stv_buf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
void stv_buf_vprintf(stv_buf *b, const char *fmt, va_list ap);
/* Appends s with & < > " ' escaped for HTML text and attribute values. */
void stv_buf_add_html(stv_buf *b, const char *s);
/* Appends s as one CSV field (RFC 4180: quoted when it holds , " CR or LF). */
void stv_buf_add_csv(stv_buf *b, const char *s);
/* Appends a double as stv_format_double spells it. */
void stv_buf_add_double(stv_buf *b, double x);
/* Spells x as "%.15g" when that reads back as x, else as "%.17g" (so it
 * always round-trips); "nan", "inf", "-inf" spelled out. Computed exactly
 * with integers (no printf or strtod). Writes at most 25 bytes and a NUL
 * into out; returns the length. */
size_t stv_format_double(double x, char out[32]);

/* x as cJSON 1.7 prints a non-integral number: "%1.15g" when those digits
 * read back within DBL_EPSILON of x relative, "%1.17g" otherwise (no
 * printf or strtod but for zero, subnormals, inf, NaN, powers of two and
 * binade tops). results.json's writer; byte-identical to cJSON_Print. */
size_t stv_format_double_cjson(double x, char out[32]);
int stv_buf_failed(const stv_buf *b);
void stv_buf_reset(stv_buf *b); /* len = 0, keeps memory */
void stv_buf_free(stv_buf *b);  /* frees; NULL or zeroed buffer is a no-op */

#endif
