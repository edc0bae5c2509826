/* test_util_buf.c: the byte buffer's appenders: numbers round-trip, HTML and CSV escape. */
#include <gsl/gsl_rng.h>

#include "check.h"
#include "stv/buf.h"

static void doubles_should_read_back_exactly(void)
{
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    stv_buf b = {0};
    for (int i = 0; i < 20000; i++) {
        /* Random mantissas over 600 decades, and both signs. */
        double x = (gsl_rng_uniform(r) - 0.5) * pow(10, gsl_rng_uniform_int(r, 600) - 300.0);
        stv_buf_reset(&b);
        stv_buf_add_double(&b, x);
        CHECK_MSG(strtod(b.data, NULL) == x, "%s != %.17g", b.data, x);
    }
    gsl_rng_free(r);
    const struct {
        double x;
        const char *s;
    } tidy[] = {
        {0.1, "0.1"},      {570, "570"}, {-2.5e-3, "-0.0025"}, {0, "0"},
        {1e300, "1e+300"}, {NAN, "nan"}, {INFINITY, "inf"},    {-INFINITY, "-inf"},
    };
    for (size_t i = 0; i < sizeof tidy / sizeof tidy[0]; i++) {
        stv_buf_reset(&b);
        stv_buf_add_double(&b, tidy[i].x);
        CHECK_MSG(!strcmp(b.data, tidy[i].s), "%s, expected %s", b.data, tidy[i].s);
    }
    stv_buf_free(&b);
}

static void html_should_escape_the_five_specials(void)
{
    stv_buf b = {0};
    stv_buf_add_html(&b, "<img src=x onerror=alert('1')> & \"q\"");
    CHECK(!strcmp(b.data, "&lt;img src=x onerror=alert(&#39;1&#39;)&gt; &amp; &quot;q&quot;"));
    stv_buf_free(&b);
}

static void csv_should_quote_only_when_needed(void)
{
    stv_buf b = {0};
    stv_buf_add_csv(&b, "plain");
    stv_buf_addc(&b, ',');
    stv_buf_add_csv(&b, "Bob's, \"fast\"\nbike");
    CHECK(!strcmp(b.data, "plain,\"Bob's, \"\"fast\"\"\nbike\""));
    stv_buf_free(&b);
}

static void printf_should_grow_the_buffer(void)
{
    stv_buf b = {0};
    for (int i = 0; i < 10000; i++) stv_buf_printf(&b, "%d,", i);
    CHECK(!stv_buf_failed(&b));
    CHECK(b.len == strlen(b.data));
    CHECK(!strncmp(b.data + b.len - 5, "9999,", 5));
    stv_buf_free(&b);
    stv_buf_free(&b); /* a freed buffer is a zeroed one: freeing again is harmless */
}

int main(void)
{
    RUN(doubles_should_read_back_exactly);
    RUN(html_should_escape_the_five_specials);
    RUN(csv_should_quote_only_when_needed);
    RUN(printf_should_grow_the_buffer);
    return check_finish();
}
