/* test_util_fmt_num.c: the number formatter of figures and tables: ×10ⁿ, never "e+03";
 * NaN and ±∞ spelled out; rounding before the exponent is read. */
#include "check.h"
#include "stv/fmt_num.h"

static void expect(double x, int sig, int style, const char *want)
{
    char b[64];
    stv_fmt_num(b, sizeof b, x, sig, style);
    CHECK_MSG(!strcmp(b, want), "%.17g to %d digits (style %d): got \"%s\", want \"%s\"", x, sig,
              style, b, want);
}

static void figures_should_use_markup_exponents_and_the_true_minus(void)
{
    expect(3650.4, 3, STV_FMT_FIGURE, "3650");
    expect(0.0998, 3, STV_FMT_FIGURE, "0.0998");
    expect(0.25, 4, STV_FMT_FIGURE, "0.25");
    expect(9.2e-05, 2, STV_FMT_FIGURE, "9.2×10^{−5}");
    expect(-1.234e7, 3, STV_FMT_FIGURE, "−1.23×10^{7}");
    expect(2e6, 3, STV_FMT_FIGURE, "2×10^{6}");
    expect(-0.0, 3, STV_FMT_FIGURE, "0");
    expect(NAN, 3, STV_FMT_FIGURE, "n/a");
    expect(-INFINITY, 3, STV_FMT_FIGURE, "−∞");
    expect(INFINITY, 3, STV_FMT_FIGURE, "∞");
    expect(9.9996, 4, STV_FMT_FIGURE, "10");
}

static void tables_should_use_superscripts_and_keep_their_digits(void)
{
    expect(9.9996, 4, STV_FMT_TABLE, "10.00");
    expect(9.2e-05, 2, STV_FMT_TABLE, "9.2×10⁻⁵");
    expect(-3.65e8, 3, STV_FMT_TABLE, "-3.65×10⁸");
    expect(123456, 3, STV_FMT_TABLE, "123456");
    expect(NAN, 3, STV_FMT_TABLE, "—");
    expect(-INFINITY, 3, STV_FMT_TABLE, "-∞");
}

int main(void)
{
    RUN(figures_should_use_markup_exponents_and_the_true_minus);
    RUN(tables_should_use_superscripts_and_keep_their_digits);
    return check_finish();
}
