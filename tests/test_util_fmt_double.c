/* test_util_fmt_double.c: stv_format_double against the printf/strtod rule
 * it replaces ("%.15g" when that reads back, else "%.17g"), on random bit
 * patterns, on every power of two and of ten and their neighbours, and on
 * every number of every CSV of the thesis report. */
#include <ctype.h>
#include <float.h>
#include <stdint.h>

#include "check.h"
#include "stv/buf.h"
#include "stv/config.h"
#include "stv/figures.h"
#include "stv/study.h"

/* The reference: glibc's correctly rounded printf and strtod. */
static void reference(double x, char *out)
{
    if (isnan(x)) {
        strcpy(out, "nan");
        return;
    }
    if (isinf(x)) {
        strcpy(out, x > 0 ? "inf" : "-inf");
        return;
    }
    snprintf(out, 40, "%.15g", x);
    if (strtod(out, NULL) != x) snprintf(out, 40, "%.17g", x);
}

/* cJSON 1.7.15's print_number, as it is written: NaN and inf as null, else
 * "%1.15g" when sscanf reads it back within DBL_EPSILON of x relative. */
static void cjson_reference(double x, char *out)
{
    if (isnan(x) || isinf(x)) {
        strcpy(out, "null");
        return;
    }
    double t = 0;
    snprintf(out, 40, "%1.15g", x);
    if (sscanf(out, "%lg", &t) != 1 || !(fabs(t - x) <= fmax(fabs(t), fabs(x)) * DBL_EPSILON))
        snprintf(out, 40, "%1.17g", x);
}

static long cjson_differences;

static void same_cjson(double x)
{
    if (isnan(x) || isinf(x)) return; /* the JSON writer prints null itself */
    char a[40], b[40];
    cjson_reference(x, a);
    size_t n = stv_format_double_cjson(x, b);
    if (strcmp(a, b) || n != strlen(b)) {
        if (cjson_differences++ < 10) fprintf(stderr, "%a: cJSON %s, ours %s\n", x, a, b);
    }
}

static long differences;

static void same(double x)
{
    char a[40], b[40];
    reference(x, a);
    size_t n = stv_format_double(x, b);
    if (strcmp(a, b) || n != strlen(b)) {
        if (differences++ < 10) fprintf(stderr, "%a: printf %s, ours %s\n", x, a, b);
    }
    same_cjson(x);
}

static uint64_t state = 0x9e3779b97f4a7c15ull;
static uint64_t next(void)
{
    state ^= state << 13;
    state ^= state >> 7;
    state ^= state << 17;
    return state;
}

static void random_doubles_should_match_printf(void)
{
    differences = cjson_differences = 0;
    for (long i = 0; i < 400000; i++) {
        uint64_t r = next();
        double x;
        switch (i % 4) {
        case 0: /* any bit pattern: every magnitude, subnormals, NaNs */
            memcpy(&x, &r, sizeof x);
            break;
        case 1: /* the magnitudes of a report, log-uniform */
            x = exp((double)(r % 1000000) / 1e6 * 60 - 30) * (r >> 63 ? -1 : 1);
            break;
        case 2: /* short decimals: 15 digits read back */
            x = (double)(int64_t)(r % 2000001 - 1000000) / pow(10, (int)(r >> 40) % 12);
            break;
        default: /* integers scaled by powers of two */
            x = ldexp((double)(r >> 11), (int)(r % 2100) - 1100);
        }
        same(x);
    }
    CHECK_MSG(differences == 0, "%ld differences", differences);
    CHECK_MSG(cjson_differences == 0, "%ld differences from cJSON", cjson_differences);
}

static void boundaries_should_match_printf(void)
{
    differences = cjson_differences = 0;
    const double sp[] = {0.0,     -0.0, 5e-324,   -5e-324,  2.2250738585072014e-308,
                         DBL_MAX, 1e23, 0.1,      0.3,      1.0 / 3,
                         1e15,    1e16, 1e17,     4.35,     9007199254740993.0,
                         NAN,     -NAN, INFINITY, -INFINITY};
    for (size_t i = 0; i < sizeof sp / sizeof *sp; i++) same(sp[i]);
    for (int e = -1074; e <= 1023; e++) {
        double x = ldexp(1, e);
        same(x);
        same(nextafter(x, 0));
        same(-nextafter(x, INFINITY));
    }
    for (int e = -323; e <= 308; e++) {
        char s[16];
        snprintf(s, sizeof s, "1e%d", e);
        double x = strtod(s, NULL);
        same(x);
        same(nextafter(x, 0));
        same(nextafter(x, INFINITY));
        same(x * 5); /* 5e..: ties of 15 and 17 digits */
        same(x * 1.5);
    }
    CHECK_MSG(differences == 0, "%ld differences", differences);
    CHECK_MSG(cjson_differences == 0, "%ld differences from cJSON", cjson_differences);
}

/* Where the two rules part: a double one, two or three gaps from a 15-digit
 * decimal (cJSON keeps the 15 digits for one gap, and for a gap and a half
 * on a tie), on either side, at every magnitude; the others above ran
 * same_cjson too. */
static void cjson_spelling_should_match_cjson_next_to_15_digit_decimals(void)
{
    cjson_differences = 0;
    for (long i = 0; i < 200000; i++) {
        uint64_t r = next();
        char d[40];
        snprintf(d, sizeof d, "%.14e", (double)(r % 1000000000000000ull) * 1e-15 + 1.0);
        d[sizeof d - 1] = 0;
        char *e = strchr(d, 'e');
        snprintf(e, 8, "e%d", (int)(r >> 50) % 600 - 300);
        double y = strtod(d, NULL), up = y, down = y;
        for (int k = 0; k < 3; k++) {
            up = nextafter(up, INFINITY);
            down = nextafter(down, -INFINITY);
            same_cjson(up);
            same_cjson(-down);
        }
        same_cjson(y);
    }
    CHECK_MSG(cjson_differences == 0, "%ld differences", cjson_differences);
}

static void every_number_of_the_report_csvs_should_match_printf(void)
{
    stv_config cfg;
    stv_config_default(&cfg);
    stv_study s;
    stv_error err = {0};
    if (stv_study_run(&cfg, &s, &err)) {
        CHECK_MSG(0, "study: %s", err.msg);
        return;
    }
    differences = 0;
    long numbers = 0;
    for (int i = 0; i < stv_figures_count(); i++) {
        if (!stv_figures_applies(&s, i)) continue;
        stv_figure_style st = {.width = 800, .height = 500};
        stv_figure *f = NULL;
        stv_buf csv = {0};
        if (stv_figures_build(&s, i, &st, &f, &csv, &err) == 0 && csv.data) {
            /* every field that reads as a whole number must be spelled as printf would */
            for (char *p = csv.data; *p;) {
                size_t len = strcspn(p, ",\n");
                char field[64];
                if (len > 0 && len < sizeof field) {
                    memcpy(field, p, len);
                    field[len] = '\0';
                    char *end, ref[40];
                    double x = strtod(field, &end);
                    if (*end == '\0' && (isdigit((unsigned char)field[0]) || field[0] == '-')) {
                        reference(x, ref);
                        numbers++;
                        if (strcmp(ref, field) && differences++ < 10)
                            fprintf(stderr, "csv %s, printf %s\n", field, ref);
                    }
                }
                p += len;
                if (*p) p++;
            }
        }
        stv_figure_free(f);
        stv_buf_free(&csv);
    }
    stv_study_free(&s);
    printf("%ld numbers in the CSVs\n", numbers);
    CHECK(numbers > 100000);
    CHECK_MSG(differences == 0, "%ld differences", differences);
}

int main(void)
{
    RUN(random_doubles_should_match_printf);
    RUN(boundaries_should_match_printf);
    RUN(cjson_spelling_should_match_cjson_next_to_15_digit_decimals);
    RUN(every_number_of_the_report_csvs_should_match_printf);
    return check_finish();
}
