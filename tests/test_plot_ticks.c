/* test_plot_ticks.c: tick selection and labels, no rendering. */
#include <math.h>

#include "check.h"
#include "stv/figure.h"

static int nice_mantissa(double step)
{
    double m = step / pow(10, floor(log10(step) + 1e-9));
    return fabs(m - 1) < 1e-6 || fabs(m - 2) < 1e-6 || fabs(m - 2.5) < 1e-6 || fabs(m - 5) < 1e-6 ||
           fabs(m - 10) < 1e-6;
}

/* Invariants every linear tick set must hold. */
static void check_linear(double lo, double hi, int max)
{
    stv_ticks t;
    CHECK(stv_ticks_linear(lo, hi, max, &t) == 0);
    double a = fmin(lo, hi), b = fmax(lo, hi);
    CHECK_MSG(t.n >= 2 && t.n <= (size_t)max, "[%g, %g]: %zu ticks (max %d)", lo, hi, t.n, max);
    CHECK_MSG(nice_mantissa(t.step), "[%g, %g]: step %g is not 1/2/2.5/5 x 10^k", lo, hi, t.step);
    for (size_t i = 0; i < t.n; i++) {
        double tol = (b - a) * 1e-9;
        CHECK_MSG(t.v[i] >= a - tol && t.v[i] <= b + tol, "[%g, %g]: tick %g outside", lo, hi,
                  t.v[i]);
        if (i) CHECK_REL(t.v[i] - t.v[i - 1], t.step, 1e-6);
    }
    /* labels distinct */
    char l0[64], l1[64];
    for (size_t i = 1; i < t.n; i++) {
        stv_tick_label(&t, 0, t.v[i - 1], l0, sizeof l0);
        stv_tick_label(&t, 0, t.v[i], l1, sizeof l1);
        CHECK_MSG(strcmp(l0, l1) != 0, "[%g, %g]: labels %s and %s repeat", lo, hi, l0, l1);
    }
}

static void linear_ticks_should_be_nice_from_1e_minus12_to_1e12(void)
{
    for (int e = -12; e <= 12; e++) {
        double s = pow(10, e);
        check_linear(1.3 * s, 7.9 * s, 10);
        check_linear(0, 3 * s, 6);
        check_linear(-s, s, 5);
        check_linear(s, s * 1.0001, 8); /* narrow range at a large offset */
    }
}

static void linear_ticks_should_handle_negative_and_reversed_ranges(void)
{
    check_linear(-7.3, -0.2, 10);
    stv_ticks a, b;
    stv_ticks_linear(0, 10, 6, &a);
    stv_ticks_linear(10, 0, 6, &b);
    CHECK(a.n == b.n);
    for (size_t i = 0; i < a.n && i < b.n; i++) CHECK(a.v[i] == b.v[i]);
    CHECK(a.v[0] == 0 && a.v[a.n - 1] == 10);
}

static void linear_ticks_should_open_up_a_zero_width_range(void)
{
    stv_ticks t;
    CHECK(stv_ticks_linear(5, 5, 6, &t) == 0);
    CHECK(t.n >= 2);
    CHECK(t.v[0] < 5 && t.v[t.n - 1] > 5);
    CHECK(stv_ticks_linear(0, 0, 6, &t) == 0);
    CHECK(t.n >= 2 && t.v[0] < 0 && t.v[t.n - 1] > 0);
    CHECK(stv_ticks_linear(NAN, INFINITY, 6, &t) == 0);
    CHECK(t.n >= 2);
    CHECK(stv_ticks_linear(0, 1, 1, &t) == STV_ERR_INPUT);
}

static void zero_tick_should_read_0_and_negative_labels_use_the_minus_sign(void)
{
    stv_ticks t;
    stv_ticks_linear(-1, 1, 5, &t);
    char buf[64];
    int saw_zero = 0;
    for (size_t i = 0; i < t.n; i++) {
        stv_tick_label(&t, 0, t.v[i], buf, sizeof buf);
        if (t.v[i] == 0) {
            CHECK(strcmp(buf, "0.0") == 0 || strcmp(buf, "0") == 0 || strcmp(buf, "0.00") == 0);
            saw_zero = 1;
        }
        if (t.v[i] < 0) CHECK(strstr(buf, "\xe2\x88\x92") != NULL);
    }
    CHECK(saw_zero);
    stv_ticks_linear(0, 1, 5, &t); /* step 0.25 needs two decimals */
    stv_tick_label(&t, 0, 0.25, buf, sizeof buf);
    CHECK(strcmp(buf, "0.25") == 0);
    stv_ticks_linear(0, 5e-6, 6, &t);
    CHECK(t.exponent == -6);
    stv_tick_label(&t, 0, 2e-6, buf, sizeof buf);
    CHECK(strcmp(buf, "2") == 0);
}

static void log_ticks_should_sit_on_decades(void)
{
    stv_ticks t;
    CHECK(stv_ticks_log(1e-3, 1e4, 10, &t) == 0);
    CHECK(t.n == 8);
    for (size_t i = 0; i < t.n; i++) CHECK_NEAR(log10(t.v[i]), round(log10(t.v[i])), 1e-12);
    CHECK(t.n_minor > 0);
    char buf[64];
    stv_tick_label(&t, 1, 1e-3, buf, sizeof buf);
    CHECK(strcmp(buf, "0.001") == 0);
    stv_tick_label(&t, 1, 100, buf, sizeof buf);
    CHECK(strcmp(buf, "100") == 0);
    /* 24 decades with at most 7 ticks: every 4th decade */
    CHECK(stv_ticks_log(1e-12, 1e12, 7, &t) == 0);
    CHECK(t.n >= 2 && t.n <= 7);
    for (size_t i = 0; i < t.n; i++) CHECK_NEAR(log10(t.v[i]), round(log10(t.v[i])), 1e-9);
    stv_tick_label(&t, 1, 1e-12, buf, sizeof buf);
    CHECK(strcmp(buf, "10^{\xe2\x88\x92"
                      "12}") == 0);
}

static void short_log_range_should_get_1_2_5_ticks(void)
{
    stv_ticks t;
    CHECK(stv_ticks_log(0.3, 8, 10, &t) == 0);
    CHECK(t.n >= 3);
    int has1 = 0, has2 = 0, has5 = 0;
    for (size_t i = 0; i < t.n; i++) {
        has1 |= fabs(t.v[i] - 1) < 1e-12;
        has2 |= fabs(t.v[i] - 2) < 1e-12;
        has5 |= fabs(t.v[i] - 5) < 1e-12;
    }
    CHECK(has1 && has2 && has5);
    /* a range inside one decade without 1, 2, 5 still gets >= 2 ticks */
    CHECK(stv_ticks_log(5.5, 9.5, 10, &t) == 0);
    CHECK(t.n >= 2);
    for (size_t i = 0; i < t.n; i++) CHECK(t.v[i] >= 5.5 - 1e-9 && t.v[i] <= 9.5 + 1e-9);
}

static void auto_limits_should_add_the_margin_and_avoid_zero_width(void)
{
    double lo = 0, hi = 10;
    stv_auto_limits(&lo, &hi, 0.05, 0);
    CHECK_NEAR(lo, -0.5, 1e-12);
    CHECK_NEAR(hi, 10.5, 1e-12);
    lo = hi = 3;
    stv_auto_limits(&lo, &hi, 0, 0);
    CHECK(lo < 3 && hi > 3);
    lo = 1;
    hi = 1000;
    stv_auto_limits(&lo, &hi, 0, 1);
    CHECK_REL(lo, 1, 1e-12);
    CHECK_REL(hi, 1000, 1e-12);
}

int main(void)
{
    RUN(linear_ticks_should_be_nice_from_1e_minus12_to_1e12);
    RUN(linear_ticks_should_handle_negative_and_reversed_ranges);
    RUN(linear_ticks_should_open_up_a_zero_width_range);
    RUN(zero_tick_should_read_0_and_negative_labels_use_the_minus_sign);
    RUN(log_ticks_should_sit_on_decades);
    RUN(short_log_range_should_get_1_2_5_ticks);
    RUN(auto_limits_should_add_the_margin_and_avoid_zero_width);
    return check_finish();
}
