/* fmt_num.h: the one number formatter of figures and tables: significant
 * digits, fixed notation for 10⁻⁴ <= |x| < 10⁶, else m×10ⁿ (never "e+03"),
 * and a spelling for NaN and ±∞. */
#ifndef STV_FMT_NUM_H
#define STV_FMT_NUM_H

#include <stddef.h>

enum {
    /* Figure text: exponent as markup "×10^{−4}", typographic minus, NaN
     * "n/a", trailing zeros dropped (as %g). */
    STV_FMT_FIGURE = 0,
    /* Report tables: exponent in Unicode superscripts "×10⁻⁴" (plain,
     * escapable text), ASCII minus (pastes into a spreadsheet), NaN "—",
     * trailing zeros kept (columns of one precision line up). */
    STV_FMT_TABLE = 1,
};

/* x to sig significant digits (1..15) into buf; returns buf. */
char *stv_fmt_num(char *buf, size_t n, double x, int sig, int style);

#endif
