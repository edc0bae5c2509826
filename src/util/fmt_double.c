/* fmt_double.c: doubles as the CSV and JSON writers print them, from exact
 * integer arithmetic instead of a printf/strtod round trip.
 *
 * The spelling is fixed by the files stv has always written: "%.15g" when
 * those 15 digits read back as the same double, "%.17g" otherwise. Both are
 * computed from one exact scaling: F = floor(x * 10^(16-E)) with its
 * remainder R/Den (E = the decimal exponent of x). F rounded (half to even)
 * is the 17-digit form; F / 100 rounded is the 15-digit one, and that reads
 * back as x exactly when its distance to x is below half the gap to x's
 * neighbouring double (Den, R and that gap are integers at the same scale,
 * so the test is exact). For the common magnitudes (1e-16 <= |x| < 1e17)
 * everything fits unsigned 128-bit integers; other magnitudes use a small
 * fixed-size big integer. */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stv/buf.h"

typedef unsigned __int128 u128;

/* ------------------------------------------------ small big integers */

#define LIMBS 40 /* 1280 bits: 2^53 * 5^342 and 2^1024 both fit */

typedef struct big {
    uint32_t d[LIMBS]; /* little-endian */
    int n;             /* limbs in use (d[n-1] != 0, or n == 0) */
} big;

static void big_set(big *a, uint64_t v)
{
    a->n = 0;
    while (v) {
        a->d[a->n++] = (uint32_t)v;
        v >>= 32;
    }
}

static void big_mul_small(big *a, uint32_t k)
{
    if (!k) a->n = 0;
    uint64_t carry = 0;
    for (int i = 0; i < a->n; i++) {
        uint64_t t = (uint64_t)a->d[i] * k + carry;
        a->d[i] = (uint32_t)t;
        carry = t >> 32;
    }
    if (carry) a->d[a->n++] = (uint32_t)carry;
}

static void big_mul_pow5(big *a, int k)
{
    for (; k >= 13; k -= 13) big_mul_small(a, 1220703125u); /* 5^13 */
    static const uint32_t p5[13] = {1,     5,      25,      125,     625,      3125,     15625,
                                    78125, 390625, 1953125, 9765625, 48828125, 244140625};
    if (k) big_mul_small(a, p5[k]);
}

static void big_shl(big *a, int s)
{
    if (!a->n) return;
    int w = s / 32, b = s % 32;
    if (b) {
        uint32_t carry = 0;
        for (int i = 0; i < a->n; i++) {
            uint32_t v = a->d[i];
            a->d[i] = v << b | carry;
            carry = v >> (32 - b);
        }
        if (carry) a->d[a->n++] = carry;
    }
    if (w) {
        memmove(a->d + w, a->d, (size_t)a->n * sizeof a->d[0]);
        memset(a->d, 0, (size_t)w * sizeof a->d[0]);
        a->n += w;
    }
}

static int big_cmp(const big *a, const big *b)
{
    if (a->n != b->n) return a->n < b->n ? -1 : 1;
    for (int i = a->n - 1; i >= 0; i--)
        if (a->d[i] != b->d[i]) return a->d[i] < b->d[i] ? -1 : 1;
    return 0;
}

static void big_sub(big *a, const big *b) /* a -= b, a >= b */
{
    int64_t borrow = 0;
    for (int i = 0; i < a->n; i++) {
        int64_t t = (int64_t)a->d[i] - (i < b->n ? b->d[i] : 0) - borrow;
        borrow = t < 0;
        a->d[i] = (uint32_t)(t + (borrow ? (int64_t)1 << 32 : 0));
    }
    while (a->n && !a->d[a->n - 1]) a->n--;
}

/* ------------------------------------------------ the exact scaling */

/* x * 10^p = F + R/Den, with the gap to x's upper neighbour at the same
 * scale, H = 2^e * 10^p * Den. Only comparisons of R, Den and H are used. */
typedef struct scaled {
    uint64_t F;
    int wide; /* 0: the u128 fields, 1: the big ones */
    u128 R, Den, H;
    big bR, bDen, bH;
} scaled;

static const uint64_t POW5[28] = {1ull,
                                  5ull,
                                  25ull,
                                  125ull,
                                  625ull,
                                  3125ull,
                                  15625ull,
                                  78125ull,
                                  390625ull,
                                  1953125ull,
                                  9765625ull,
                                  48828125ull,
                                  244140625ull,
                                  1220703125ull,
                                  6103515625ull,
                                  30517578125ull,
                                  152587890625ull,
                                  762939453125ull,
                                  3814697265625ull,
                                  19073486328125ull,
                                  95367431640625ull,
                                  476837158203125ull,
                                  2384185791015625ull,
                                  11920928955078125ull,
                                  59604644775390625ull,
                                  298023223876953125ull,
                                  1490116119384765625ull,
                                  7450580596923828125ull};

static u128 pow5_128(int p) /* p <= 55 */
{
    return p <= 27 ? (u128)POW5[p] : (u128)POW5[27] * POW5[p - 27];
}

/* m * 2^e * 10^p for m < 2^53. */
static void scale(uint64_t m, int e, int p, scaled *s)
{
    int t = e + p; /* the power of two once 10^p = 5^p 2^p */
    if (p >= 0 && p <= 32 && t < 0 && t > -120) {
        u128 num = (u128)m * pow5_128(p); /* < 2^53 * 5^32 < 2^128 */
        int sh = -t;
        s->wide = 0;
        s->F = (uint64_t)(num >> sh);
        s->Den = (u128)1 << sh;
        s->R = num & (s->Den - 1);
        s->H = pow5_128(p);
        return;
    }
    if (p >= 0 && p <= 32 && t >= 0 && t < 20) { /* |x| near 2^53..10^17: an integer */
        s->wide = 0;
        s->F = (uint64_t)(((u128)m * pow5_128(p)) << t);
        s->R = 0;
        s->Den = 1;
        s->H = pow5_128(p) << t;
        return;
    }
    /* The general case, in big integers: Num / Den with
     * Num = m 5^max(p,0) 2^max(t,0), Den = 5^max(-p,0) 2^max(-t,0). */
    big num, den;
    s->wide = 1;
    big_set(&num, m);
    big_set(&den, 1);
    if (p >= 0)
        big_mul_pow5(&num, p);
    else
        big_mul_pow5(&den, -p);
    if (t >= 0)
        big_shl(&num, t);
    else
        big_shl(&den, -t);
    /* F < 10^18 < 2^60 (even with E one too small): long division by bits */
    uint64_t F = 0;
    for (int b = 60; b >= 0; b--) {
        big d = den;
        big_shl(&d, b);
        if (big_cmp(&num, &d) >= 0) {
            big_sub(&num, &d);
            F |= (uint64_t)1 << b;
        }
    }
    s->F = F;
    s->bR = num;
    s->bDen = den;
    /* H = 2^e 10^p Den = 5^max(p,0) 2^max(t,0) (see the Den above) */
    big_set(&s->bH, 1);
    if (p >= 0) big_mul_pow5(&s->bH, p);
    if (t >= 0) big_shl(&s->bH, t);
}

/* Compares 2R with Den: the remainder against one half. */
static int half_cmp(const scaled *s)
{
    if (!s->wide) {
        u128 r2 = s->R << 1; /* R < Den <= 2^119 */
        return r2 < s->Den ? -1 : r2 > s->Den;
    }
    big r2 = s->bR;
    big_shl(&r2, 1);
    return big_cmp(&r2, &s->bDen);
}

static int rem_zero(const scaled *s)
{
    return s->wide ? s->bR.n == 0 : s->R == 0;
}

/* Compares |k Den - R| * mult with H (mult 2, or 4 below a power of two). */
static int dist_cmp(const scaled *s, int k, int mult, int *above)
{
    if (!s->wide) {
        u128 kd = (u128)(k < 0 ? -k : k) * s->Den, d;
        if (k >= 0) { /* the decimal is k Den - R above x (or below, when negative) */
            *above = kd > s->R;
            d = kd > s->R ? kd - s->R : s->R - kd;
        } else {
            *above = 0;
            d = kd + s->R;
        }
        d *= (u128)mult; /* |k| <= 50, Den <= 2^119: fits */
        return d < s->H ? -1 : d > s->H;
    }
    big kd = s->bDen, d;
    big_mul_small(&kd, (uint32_t)(k < 0 ? -k : k));
    if (k >= 0) {
        int c = big_cmp(&kd, &s->bR);
        *above = c > 0;
        if (c >= 0) {
            d = kd;
            big_sub(&d, &s->bR);
        } else {
            d = s->bR;
            big_sub(&d, &kd);
        }
    } else { /* the decimal is below F, so |k| Den + R below x */
        *above = 0;
        d = s->bR;
        big t = kd;
        /* d = kd + R */
        uint64_t carry = 0;
        int n = t.n > d.n ? t.n : d.n;
        for (int i = 0; i < n; i++) {
            uint64_t v = (uint64_t)(i < t.n ? t.d[i] : 0) + (i < d.n ? d.d[i] : 0) + carry;
            d.d[i] = (uint32_t)v;
            carry = v >> 32;
        }
        d.n = n;
        if (carry) d.d[d.n++] = (uint32_t)carry;
    }
    big_mul_small(&d, (uint32_t)mult);
    return big_cmp(&d, &s->bH);
}

/* ------------------------------------------------ spelling */

static const uint64_t POW10[18] = {1ull,
                                   10ull,
                                   100ull,
                                   1000ull,
                                   10000ull,
                                   100000ull,
                                   1000000ull,
                                   10000000ull,
                                   100000000ull,
                                   1000000000ull,
                                   10000000000ull,
                                   100000000000ull,
                                   1000000000000ull,
                                   10000000000000ull,
                                   100000000000000ull,
                                   1000000000000000ull,
                                   10000000000000000ull,
                                   100000000000000000ull};

/* "00" to "99": digits two at a time, half the divisions (the CSVs' 330k
 * numbers are mostly 17 digits; spelling them was 40 % of building the
 * figures) */
static const char PAIRS[201] = "00010203040506070809101112131415161718192021222324"
                               "25262728293031323334353637383940414243444546474849"
                               "50515253545556575859606162636465666768697071727374"
                               "75767778798081828384858687888990919293949596979899";

/* %.{P}g of the P-digit integer v (10^(P-1) <= v < 10^P) times 10^(X-P+1). */
static size_t spell(char *o, uint64_t v, int P, int X)
{
    char dig[20];
    int left = P; /* digits still to write, from the right */
    for (; left >= 2; left -= 2) {
        const uint64_t q = v / 100;
        memcpy(dig + left - 2, PAIRS + 2 * (v - 100 * q), 2);
        v = q;
    }
    if (left) dig[0] = (char)('0' + v);
    int nd = P;
    while (nd > 1 && dig[nd - 1] == '0') nd--; /* %g drops trailing zeros */
    char *s = o;
    if (X < -4 || X >= P) {
        *s++ = dig[0];
        if (nd > 1) {
            *s++ = '.';
            memcpy(s, dig + 1, (size_t)nd - 1);
            s += nd - 1;
        }
        *s++ = 'e';
        *s++ = X < 0 ? '-' : '+';
        int a = X < 0 ? -X : X;
        if (a >= 100) *s++ = (char)('0' + a / 100);
        *s++ = (char)('0' + a / 10 % 10);
        *s++ = (char)('0' + a % 10);
    } else if (X >= 0) {
        for (int i = 0; i <= X; i++) *s++ = i < nd ? dig[i] : '0';
        if (nd > X + 1) {
            *s++ = '.';
            memcpy(s, dig + X + 1, (size_t)(nd - X - 1));
            s += nd - X - 1;
        }
    } else {
        *s++ = '0';
        *s++ = '.';
        for (int i = 0; i < -X - 1; i++) *s++ = '0';
        memcpy(s, dig, (size_t)nd);
        s += nd;
    }
    *s = '\0';
    return (size_t)(s - o);
}

/* x = m 2^e with m of bitlen bits, scaled to s->F = floor(x 10^(16-E)) of
 * exactly 17 digits; returns E, x's decimal exponent. */
static int scale_17_digits(uint64_t m, int e, int bitlen, scaled *s)
{
    /* E = floor(log10 x) from the bit length: off by at most one, fixed below */
    int E = (int)((e + bitlen - 1) * 0.30102999566398120);
    if ((e + bitlen - 1) < 0) E -= 1;
    for (;;) {
        scale(m, e, 16 - E, s);
        if (s->F >= POW10[17])
            E++;
        else if (s->F < POW10[16])
            E--;
        else
            return E;
    }
}

/* Spells d of `digits` digits (a rounded F, so it may have reached 10^digits)
 * at decimal exponent E. */
static size_t spell_rounded(char *o, uint64_t d, int digits, int E)
{
    if (d == POW10[digits]) {
        d = POW10[digits - 1];
        E++;
    }
    return spell(o, d, digits, E);
}

/* The 17 digits of s rounded half to even, spelled. */
static size_t spell_17(char *o, const scaled *s, int E)
{
    const int h = half_cmp(s);
    return spell_rounded(o, s->F + (uint64_t)(h > 0 || (h == 0 && (s->F & 1))), 17, E);
}

size_t stv_format_double(double x, char out[32])
{
    uint64_t bits;
    memcpy(&bits, &x, sizeof bits);
    char *o = out;
    int be = (int)(bits >> 52 & 0x7ff);
    uint64_t frac = bits & ((1ull << 52) - 1);
    if (be == 0x7ff) {
        strcpy(out, frac ? "nan" : bits >> 63 ? "-inf" : "inf");
        return strlen(out);
    }
    if (bits >> 63) *o++ = '-';
    if (!be && !frac) {
        strcpy(o, "0");
        return (size_t)(o - out) + 1;
    }
    uint64_t m = be ? frac | 1ull << 52 : frac;
    int e = be ? be - 1075 : -1074;
    scaled s;
    const int E = scale_17_digits(m, e, 64 - __builtin_clzll(m), &s);
    /* 15 digits: F / 100 rounded half to even (R/Den breaks the tie) */
    uint64_t q = s.F / 100, r = s.F % 100;
    int up = r > 50 || (r == 50 && (!rem_zero(&s) || (q & 1)));
    uint64_t d15 = q + (uint64_t)up;
    int k = (int)((int64_t)(d15 * 100) - (int64_t)s.F), above;
    /* reads back as x when nearer than half the gap to the neighbour on
     * that side (half as wide below a power of two); on the tie, strtod
     * rounds to the even mantissa */
    int c = dist_cmp(&s, k, 2, &above);
    if (!above && frac == 0 && be > 1) c = dist_cmp(&s, k, 4, &above);
    if (c < 0 || (c == 0 && !(m & 1))) return (size_t)(o - out) + spell_rounded(o, d15, 15, E);
    return (size_t)(o - out) + spell_17(o, &s, E);
}

/* ------------------------------------------------ cJSON's spelling */

/* Compares 2 |k Den − R| with 3 H: the decimal's distance to x against one
 * and a half gaps (the fast, 128-bit scaling only). */
static int dist_cmp_3half(const scaled *s, int k)
{
    u128 kd = (u128)(k < 0 ? -k : k) * s->Den, d;
    if (k >= 0)
        d = kd > s->R ? kd - s->R : s->R - kd;
    else
        d = kd + s->R;
    d <<= 1; /* |k| <= 50, Den <= 2^119: below 2^127 */
    const u128 h3 = s->H * 3;
    return d < h3 ? -1 : d > h3;
}

/* cJSON 1.7's own rule, through printf and strtod as cJSON does it. */
static size_t cjson_slow(double x, char out[32])
{
    int n = snprintf(out, 32, "%1.15g", x);
    const double t = strtod(out, NULL);
    if (!(fabs(t - x) <= fmax(fabs(t), fabs(x)) * DBL_EPSILON)) n = snprintf(out, 32, "%1.17g", x);
    return (size_t)n;
}

size_t stv_format_double_cjson(double x, char out[32])
{
    uint64_t bits;
    memcpy(&bits, &x, sizeof bits);
    const int be = (int)(bits >> 52 & 0x7ff);
    const uint64_t frac = bits & ((1ull << 52) - 1);
    /* zero, subnormals, inf and NaN; and two mantissas from either end of a
     * binade, where a neighbour within 1.5 gaps has the other binade's gap */
    if (be == 0x7ff || be == 0 || frac <= 1 || frac >= (1ull << 52) - 2) return cjson_slow(x, out);
    char *o = out;
    if (bits >> 63) *o++ = '-';
    const uint64_t m = frac | 1ull << 52;
    const int e = be - 1075;
    scaled s;
    const int E = scale_17_digits(m, e, 53, &s);
    if (s.wide) return cjson_slow(x, out);
    uint64_t q = s.F / 100, r = s.F % 100;
    int up = r > 50 || (r == 50 && (!rem_zero(&s) || (q & 1)));
    uint64_t d15 = q + (uint64_t)up;
    const int k = (int)((int64_t)(d15 * 100) - (int64_t)s.F);
    /* cJSON keeps the 15 digits when they read back within DBL_EPSILON of x
     * relative: as x itself or as either neighbour (a gap u, and x ε >= u),
     * i.e. nearer than 1.5 u; on the tie strtod takes the even mantissa, the
     * neighbour when m is odd. */
    const int c = dist_cmp_3half(&s, k);
    if (c < 0 || (c == 0 && (m & 1))) return (size_t)(o - out) + spell_rounded(o, d15, 15, E);
    return (size_t)(o - out) + spell_17(o, &s, E);
}
