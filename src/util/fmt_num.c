/* fmt_num.c: numbers as figures and tables print them (see stv/fmt_num.h). */
#include "stv/fmt_num.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MINUS "\xe2\x88\x92" /* U+2212 */

/* Exponent e as Unicode superscripts (table) or markup (figure). */
static void exponent(char *buf, size_t n, int e, int style)
{
    static const char *const digit[10] = {"⁰", "¹", "²", "³", "⁴", "⁵", "⁶", "⁷", "⁸", "⁹"};
    char dec[16];
    snprintf(dec, sizeof dec, "%d", e);
    if (style == STV_FMT_FIGURE) {
        snprintf(buf, n, "×10^{%s%s}", e < 0 ? MINUS : "", dec + (e < 0));
        return;
    }
    snprintf(buf, n, "×10");
    for (const char *p = dec; *p; p++) {
        size_t len = strlen(buf);
        snprintf(buf + len, n - len, "%s", *p == '-' ? "⁻" : digit[*p - '0']);
    }
}

/* Drops the trailing zeros of a fixed-notation mantissa (and a bare point). */
static void trim(char *s)
{
    char *dot = strchr(s, '.');
    if (!dot) return;
    char *end = s + strlen(s);
    while (end > dot + 1 && end[-1] == '0') *--end = '\0';
    if (end == dot + 1) *dot = '\0';
}

char *stv_fmt_num(char *buf, size_t n, double x, int sig, int style)
{
    const int fig = style == STV_FMT_FIGURE;
    if (!n) return buf;
    if (isnan(x)) {
        snprintf(buf, n, "%s", fig ? "n/a" : "—");
        return buf;
    }
    if (isinf(x)) {
        snprintf(buf, n, "%s∞", x > 0 ? "" : fig ? MINUS : "-");
        return buf;
    }
    if (x == 0) { /* also −0: no "−0" */
        snprintf(buf, n, "0");
        return buf;
    }
    sig = sig < 1 ? 1 : sig > 15 ? 15 : sig;
    /* Round first, then read the exponent: 9.9996 to 4 digits is 10.00. */
    char e[48], m[64];
    snprintf(e, sizeof e, "%.*e", sig - 1, fabs(x));
    char *mark = strchr(e, 'e');
    int ex = mark ? atoi(mark + 1) : 0;
    const char *sign = x > 0 ? "" : fig ? MINUS : "-";
    if (ex >= -4 && ex < 6) {
        int dec = sig - 1 - ex;
        snprintf(m, sizeof m, "%.*f", dec < 0 ? 0 : dec, fabs(x));
        if (fig) trim(m);
        snprintf(buf, n, "%s%s", sign, m);
        return buf;
    }
    if (mark) *mark = '\0';
    if (fig) trim(e);
    char sup[48];
    exponent(sup, sizeof sup, ex, style);
    snprintf(buf, n, "%s%s%s", sign, e, sup);
    return buf;
}
