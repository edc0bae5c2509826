/* ticks.c: nice tick values and their labels for linear and log axes. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plot/plot.h"

/* Makes [lo, hi] ascending, finite and of non-zero width. */
static void sane_range(double *lo, double *hi)
{
    if (!isfinite(*lo) && !isfinite(*hi)) {
        *lo = 0;
        *hi = 1;
    } else if (!isfinite(*lo))
        *lo = *hi - 1;
    else if (!isfinite(*hi))
        *hi = *lo + 1;
    if (*lo > *hi) {
        double t = *lo;
        *lo = *hi;
        *hi = t;
    }
    if (*hi - *lo <= fmax(fabs(*lo), fabs(*hi)) * 4 * DBL_EPSILON) {
        /* zero width: open up around the value, by 10% of it or by 1 */
        double d = *lo == 0 ? 1 : fabs(*lo) * 0.1;
        *lo -= d;
        *hi += d;
    }
}

void stv_auto_limits(double *lo, double *hi, double margin, int log_scale)
{
    if (log_scale) {
        double a = *lo > 0 && isfinite(*lo) ? log10(*lo) : NAN,
               b = *hi > 0 && isfinite(*hi) ? log10(*hi) : NAN;
        if (isnan(a) && isnan(b)) {
            a = 0;
            b = 1;
        } else if (isnan(a))
            a = b - 1;
        else if (isnan(b))
            b = a + 1;
        if (a > b) {
            double t = a;
            a = b;
            b = t;
        }
        if (b - a < 1e-9) {
            a -= 0.5;
            b += 0.5;
        }
        double m = (b - a) * margin;
        *lo = pow(10, a - m);
        *hi = pow(10, b + m);
        return;
    }
    sane_range(lo, hi);
    double m = (*hi - *lo) * margin;
    *lo -= m;
    *hi += m;
}

static int count_in(double lo, double hi, double step)
{
    double a = ceil(lo / step - 1e-9), b = floor(hi / step + 1e-9);
    double n = b - a + 1;
    return n > 1e6 ? 1000000 : (int)n;
}

int stv_ticks_linear(double lo, double hi, int max_ticks, stv_ticks *t)
{
    memset(t, 0, sizeof *t);
    if (max_ticks < 2) return STV_ERR_INPUT;
    if (max_ticks > STV_MAX_TICKS) max_ticks = STV_MAX_TICKS;
    sane_range(&lo, &hi);
    static const double mant[] = {1, 2, 2.5, 5};
    double range = hi - lo;
    int e = (int)floor(log10(range / max_ticks)) - 1;
    double step = 0;
    /* the smallest nice step that gives at most max_ticks ticks */
    for (int k = 0; k < 40 && step == 0; k++, e++) {
        for (int m = 0; m < 4; m++) {
            double s = mant[m] * pow(10, e);
            if (count_in(lo, hi, s) <= max_ticks) {
                step = s;
                break;
            }
        }
    }
    if (step == 0) step = range;
    int limit = max_ticks;
    if (count_in(lo, hi, step) < 2) {
        /* a short axis (max 2 or 3) would get a single tick: take the next
         * smaller nice step, which gives at least two */
        for (double s = step; s > range * 1e-6;) {
            double m = s / pow(10, floor(log10(s) + 1e-9));
            s = fabs(m - 5) < 1e-6     ? s / 2
                : fabs(m - 2.5) < 1e-6 ? s / 1.25
                : fabs(m - 2) < 1e-6   ? s / 2
                                       : s / 2;
            if (count_in(lo, hi, s) >= 2) {
                step = s;
                break;
            }
        }
        limit = STV_MAX_TICKS;
    }
    double a = ceil(lo / step - 1e-9);
    for (int i = 0; i < limit; i++) {
        double v = (a + i) * step;
        if (v > hi + step * 1e-9) break;
        if (fabs(v) < step * 1e-9) v = 0; /* no -0 or 1e-17 at zero */
        t->v[t->n++] = v;
    }
    t->step = step;
    double mx = fmax(fabs(lo), fabs(hi));
    /* Scientific factor outside 1e-3 .. 1e5, as matplotlib's ScalarFormatter. */
    if (mx >= 1e5 || mx < 1e-3) t->exponent = (int)floor(log10(mx));
    /* minor ticks: 5 per major interval for 1/5 mantissas, 4 for 2/2.5 */
    double mm = step / pow(10, floor(log10(step) + 1e-9));
    int div = (fabs(mm - 2) < 1e-6) ? 4 : (fabs(mm - 2.5) < 1e-6) ? 5 : 5;
    double ms = step / div;
    double b = ceil(lo / ms - 1e-9);
    for (int i = 0; t->n_minor < STV_MAX_TICKS * 2; i++) {
        double v = (b + i) * ms;
        if (v > hi + ms * 1e-9) break;
        t->minor[t->n_minor++] = v;
    }
    return 0;
}

int stv_ticks_log(double lo, double hi, int max_ticks, stv_ticks *t)
{
    memset(t, 0, sizeof *t);
    if (max_ticks < 2) return STV_ERR_INPUT;
    if (max_ticks > STV_MAX_TICKS) max_ticks = STV_MAX_TICKS;
    if (!(lo > 0) || !(hi > 0) || !isfinite(lo) || !isfinite(hi)) {
        lo = 1;
        hi = 10;
    }
    if (lo > hi) {
        double s = lo;
        lo = hi;
        hi = s;
    }
    if (hi / lo < 1 + 1e-9) {
        lo /= 2;
        hi *= 2;
    }
    double a = log10(lo), b = log10(hi);
    int d0 = (int)ceil(a - 1e-9), d1 = (int)floor(b + 1e-9);
    int ndec = d1 - d0 + 1;
    if (ndec >= 2) {
        int k = 1;
        while ((ndec + k - 1) / k > max_ticks) k++;
        /* start at a multiple of k so ticks read 10^0, 10^2, ... */
        int start = d0;
        if (k > 1) start = (int)(ceil((double)d0 / k) * k);
        for (int d = start; d <= d1 && t->n < STV_MAX_TICKS; d += k) t->v[t->n++] = pow(10, d);
        t->step = k;
        if (k == 1 || k == 2) {
            for (int d = d0 - 1; d <= d1; d++)
                for (int m = 2; m <= 9; m++) {
                    double v = m * pow(10, d);
                    if (v >= lo * (1 - 1e-9) && v <= hi * (1 + 1e-9) &&
                        t->n_minor < STV_MAX_TICKS * 2)
                        t->minor[t->n_minor++] = v;
                }
            if (k == 1 && ndec == 2) {
                /* only two labelled decades: label 2 and 5 too (if they
                 * fit), so the scale can be read: 0.02 0.05 0.1 0.2 0.5 1 */
                size_t extra = 0;
                for (size_t i = 0; i < t->n_minor; i++) {
                    double m = t->minor[i] / pow(10, floor(log10(t->minor[i]) + 1e-9));
                    extra += fabs(m - 2) < 1e-6 || fabs(m - 5) < 1e-6;
                }
                if (t->n + extra <= (size_t)max_ticks) {
                    size_t nm = 0;
                    for (size_t i = 0; i < t->n_minor; i++) {
                        double m = t->minor[i] / pow(10, floor(log10(t->minor[i]) + 1e-9));
                        if (fabs(m - 2) < 1e-6 || fabs(m - 5) < 1e-6)
                            t->v[t->n++] = t->minor[i];
                        else
                            t->minor[nm++] = t->minor[i];
                    }
                    t->n_minor = nm;
                    for (size_t i = 1; i < t->n; i++) /* ascending */
                        for (size_t j = i; j > 0 && t->v[j] < t->v[j - 1]; j--) {
                            double x = t->v[j];
                            t->v[j] = t->v[j - 1];
                            t->v[j - 1] = x;
                        }
                }
            }
            if (k == 2) /* the skipped decades become minor ticks too */
                for (int d = start - 1; d <= d1; d += 2)
                    if (d >= d0 && t->n_minor < STV_MAX_TICKS * 2)
                        t->minor[t->n_minor++] = pow(10, d);
        }
        return 0;
    }
    /* Less than two decades: 1, 2, 5 multiples are major, the rest minor. */
    t->step = 0;
    for (int d = (int)floor(a) - 1; d <= (int)ceil(b); d++)
        for (int m = 1; m <= 9; m++) {
            double v = m * pow(10, d);
            if (v < lo * (1 - 1e-9) || v > hi * (1 + 1e-9)) continue;
            if ((m == 1 || m == 2 || m == 5) && t->n < STV_MAX_TICKS)
                t->v[t->n++] = v;
            else if (t->n_minor < STV_MAX_TICKS * 2)
                t->minor[t->n_minor++] = v;
        }
    if (t->n > (size_t)max_ticks || t->n < 2) {
        /* too many (impossible in practice) or too few: linear nice ticks */
        stv_ticks lin;
        stv_ticks_linear(lo, hi, max_ticks < 6 ? max_ticks : 6, &lin);
        size_t n_minor = t->n_minor;
        double minor[STV_MAX_TICKS * 2];
        memcpy(minor, t->minor, sizeof minor);
        *t = lin;
        t->exponent = 0;
        t->step = -lin.step; /* negative: linear values on a log axis */
        /* keep the log minor ticks (2..9) so the scale still reads as log */
        t->n_minor = n_minor;
        memcpy(t->minor, minor, sizeof minor);
    }
    return 0;
}

/* Replaces ASCII '-' by U+2212 (the typographic minus, as matplotlib). */
static size_t put_minus(const char *s, char *buf, size_t size)
{
    size_t o = 0;
    for (; *s; s++) {
        if (*s == '-') {
            if (o + 3 < size) {
                memcpy(buf + o, "\xe2\x88\x92", 3);
                o += 3;
            }
        } else if (o + 1 < size)
            buf[o++] = *s;
    }
    if (size) buf[o < size ? o : size - 1] = '\0';
    return o;
}

/* Shortest fixed-point form that reads back within 1e-9 relative (tick
 * values are short decimals; %g would print 1e+01). */
static void short_g(double v, char *tmp, size_t n)
{
    for (int p = 0; p <= 15; p++) {
        snprintf(tmp, n, "%.*f", p, v);
        if (fabs(strtod(tmp, NULL) - v) <= fabs(v) * 1e-9) return;
    }
}

size_t stv_tick_label(const stv_ticks *t, int log_scale, double v, char *buf, size_t size)
{
    char tmp[64];
    if (log_scale && t->step >= 0) {
        double lg = log10(v);
        int d = (int)lround(lg);
        int decade = fabs(lg - d) < 1e-9;
        if (decade && (d < -3 || d > 4)) {
            snprintf(tmp, sizeof tmp, "10^{%d}", d);
        } else if (!decade && (v < 1e-3 || v >= 1e5)) {
            int e = (int)floor(lg + 1e-12);
            char m[32];
            short_g(v / pow(10, e), m, sizeof m);
            snprintf(tmp, sizeof tmp, "%s×10^{%d}", m, e);
        } else {
            short_g(v, tmp, sizeof tmp);
        }
        return put_minus(tmp, buf, size);
    }
    double step = fabs(t->step);
    int e = log_scale ? 0 : t->exponent;
    double sv = v / pow(10, e), ss = step / pow(10, e);
    if (fabs(sv) < ss * 1e-6) sv = 0;
    int dec = 0;
    if (ss > 0) {
        double lg = log10(ss);
        dec = (int)(-floor(lg + 1e-9));
        double mant = ss / pow(10, floor(lg + 1e-9));
        if (fabs(mant - 2.5) < 1e-6) dec++;
        if (dec < 0) dec = 0;
        if (dec > 15) dec = 15;
    }
    snprintf(tmp, sizeof tmp, "%.*f", dec, sv);
    if (strcmp(tmp, "-0") == 0 || (tmp[0] == '-' && strspn(tmp + 1, "0.") == strlen(tmp + 1)))
        memmove(tmp, tmp + 1, strlen(tmp));
    return put_minus(tmp, buf, size);
}
