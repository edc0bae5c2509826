/* fuzz_template.c: libFuzzer target: any template against a fixed context must render or fail
 * cleanly. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "stv/template.h"

/* The context every input renders against: each kind of value, nesting,
 * lists to loop over, and hostile text; the fuzzer's own bytes after the
 * first NUL become one more string, so escaping sees arbitrary input. */
static stv_tval *make_context(const char *user)
{
    stv_tval *o = stv_tval_object();
    stv_tval_set_str(o, "name", "Yamaha");
    stv_tval_set_str(o, "evil", "<img src=x onerror=alert(1)>&\"'");
    stv_tval_set_str(o, "empty", "");
    stv_tval_set_str(o, "user", user);
    stv_tval_set_num(o, "x", 0.1);
    stv_tval_set_fmt(o, "f", "%.3f", 3.14159);
    stv_tval_set_bool(o, "yes", 1);
    stv_tval_set_bool(o, "no", 0);
    stv_tval_set_list(o, "none");
    stv_tval *a = stv_tval_set_object(o, "a");
    stv_tval_set_str(stv_tval_set_object(a, "b"), "c", "deep");
    stv_tval *poles = stv_tval_set_list(o, "poles");
    for (int i = 0; i < 3; i++) {
        stv_tval *p = stv_tval_list_push_object(poles);
        stv_tval_set_num(p, "re", -0.5 * i);
        stv_tval_set_num(p, "im", 6.28 * i);
        stv_tval *s = stv_tval_set_list(p, "shape");
        stv_tval_list_push_num(s, i);
        stv_tval_list_push_str(s, "<b>");
    }
    stv_tval *l = stv_tval_set_list(o, "l");
    stv_tval_list_push_str(l, user);
    stv_tval_list_push_bool(l, 1);
    stv_tval_list_push_list(l);
    const char *cols[] = {"f", "zeta"};
    const double cells[] = {1, 0.1, 8, 0.3};
    stv_tval_set_table(o, "modes", 2, 2, cols, cells, NULL);
    return o;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *t = (const char *)data;
    const char *nul = memchr(t, '\0', size);
    size_t tlen = nul ? (size_t)(nul - t) : size;
    char *user = malloc(size - tlen + 1); /* the rest, NUL-terminated */
    if (!user) return 0;
    if (nul) memcpy(user, nul + 1, size - tlen - 1);
    user[nul ? size - tlen - 1 : 0] = '\0';

    stv_tval *ctx = make_context(user);
    if (!ctx || stv_tval_failed(ctx)) {
        stv_tval_free(ctx);
        free(user);
        return 0;
    }

    /* Small limits keep each run fast: exponential templates must hit them. */
    /* The template is also a partial of itself ({{>self}}), so nesting and
     * recursion of partials are fuzzed; "row" is a small fixed one. */
    const stv_template_partial partials[] = {{"self", t, tlen},
                                             {"row", "<{{#poles}}{{re}}{{/poles}}>", 28}};
    stv_template_opts opts = {.name = "fuzz",
                              .max_output = 1 << 20,
                              .max_steps = 1 << 18,
                              .strict = size & 1,
                              .partials = partials,
                              .npartials = 2};
    stv_buf out = {0};
    stv_error err = {0};
    int rc = stv_template_render_opts(t, tlen, ctx, &opts, &out, &err);
    if (rc == 0 && out.len && !out.data) abort();
    if (rc != 0 && (out.len != 0 || err.msg[0] == '\0')) abort(); /* out restored, message set */

    /* Property: an escaped variable never lets markup through. */
    stv_buf esc = {0};
    if (stv_template_render("{{user}}", 8, ctx, &esc, &err) == 0 && esc.data &&
        strpbrk(esc.data, "<>\"'"))
        abort();

    stv_buf_free(&esc);
    stv_buf_free(&out);
    stv_tval_free(ctx);
    free(user);
    return 0;
}
