/* test_report_template.c: the template engine: escaping, sections, lookup, errors, limits. */
#include "check.h"
#include "stv/template.h"

/* Allocation-failure injection: this test program defines malloc and
 * friends over glibc's, so the library's calls land here. Off under ASan
 * (it owns malloc); under valgrind the replacement is replaced in turn,
 * which the test notices and reports as skipped. */
#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
#define OOM_INJECTION 1
extern void *__libc_malloc(size_t n);
extern void *__libc_calloc(size_t k, size_t n);
extern void *__libc_realloc(void *p, size_t n);
extern void __libc_free(void *p);
static long oom_countdown = -1; /* allocations left before one fails; -1: none will */
static long oom_live;           /* blocks allocated and not yet freed */
static long oom_calls;

static int oom_should_fail(void)
{
    oom_calls++;
    return oom_countdown >= 0 && oom_countdown-- == 0;
}

void *malloc(size_t n)
{
    void *p = oom_should_fail() ? NULL : __libc_malloc(n);
    oom_live += p != NULL;
    return p;
}

void *calloc(size_t k, size_t n)
{
    void *p = oom_should_fail() ? NULL : __libc_calloc(k, n);
    oom_live += p != NULL;
    return p;
}

void *realloc(void *q, size_t n)
{
    void *p = oom_should_fail() ? NULL : __libc_realloc(q, n);
    oom_live += p != NULL && q == NULL;
    return p;
}

void free(void *p)
{
    oom_live -= p != NULL;
    __libc_free(p);
}
#endif

/* Renders tmpl with ctx; returns a malloc'd copy of the output, or NULL and fills err. */
static char *render_opts(const char *tmpl, const stv_tval *ctx, const stv_template_opts *o,
                         stv_error *err)
{
    stv_buf b = {0};
    stv_error local = {0};
    if (!err) err = &local;
    if (stv_template_render_opts(tmpl, strlen(tmpl), ctx, o, &b, err) != 0) {
        stv_buf_free(&b);
        return NULL;
    }
    return b.data; /* the buffer's memory becomes the result */
}

static char *render(const char *tmpl, const stv_tval *ctx)
{
    return render_opts(tmpl, ctx, NULL, NULL);
}

#define CHECK_RENDERS(tmpl, ctx, want)                                                             \
    do {                                                                                           \
        stv_error e_ = {0};                                                                        \
        char *got_ = render_opts((tmpl), (ctx), NULL, &e_);                                        \
        CHECK_MSG(got_ &&strcmp(got_, (want)) == 0, "got \"%s\" want \"%s\" (%s)",                 \
                  got_ ? got_ : "(error)", (want), e_.msg);                                        \
        free(got_);                                                                                \
    } while (0)

/* The template must fail with STV_ERR_INPUT and a message containing want. */
#define CHECK_FAILS(tmpl, want)                                                                    \
    do {                                                                                           \
        stv_error e_ = {0};                                                                        \
        stv_template_opts o_ = {.name = "report.html"};                                            \
        char *got_ = render_opts((tmpl), NULL, &o_, &e_);                                          \
        CHECK_MSG(!got_, "rendered \"%s\"", got_ ? got_ : "");                                     \
        CHECK(e_.code == STV_ERR_INPUT);                                                           \
        CHECK_STR_CONTAINS(e_.msg, (want));                                                        \
        free(got_);                                                                                \
    } while (0)

static void variables_should_escape_html_special_characters_by_default(void)
{
    stv_tval *o = stv_tval_object();
    stv_tval_set_str(o, "s", "a & b < c > d \" e ' f");
    CHECK_RENDERS("[{{s}}]", o, "[a &amp; b &lt; c &gt; d &quot; e &#39; f]");
    stv_tval_free(o);
}

static void a_hostile_string_should_come_out_escaped(void)
{
    stv_tval *o = stv_tval_object();
    stv_tval_set_str(o, "vehicle", "<img src=x onerror=alert(1)>");
    stv_tval *l = stv_tval_set_list(o, "names");
    stv_tval_list_push_str(l, "<script>alert('x')</script>");
    char *got =
        render("<h1>{{vehicle}}</h1><a title=\"{{vehicle}}\">{{#names}}{{.}}{{/names}}</a>", o);
    CHECK(got != NULL);
    CHECK_STR_CONTAINS(got, "&lt;img src=x onerror=alert(1)&gt;");
    CHECK_STR_CONTAINS(got, "&lt;script&gt;alert(&#39;x&#39;)&lt;/script&gt;");
    CHECK(got && !strstr(got, "<img") && !strstr(got, "<script"));
    free(got);
    stv_tval_free(o);
}

static void triple_braces_and_ampersand_should_insert_raw_text(void)
{
    stv_tval *o = stv_tval_object();
    stv_tval_set_str(o, "svg", "<svg a=\"1\">&</svg>");
    CHECK_RENDERS(
        "{{{svg}}}|{{& svg }}|{{svg}}", o,
        "<svg a=\"1\">&</svg>|<svg a=\"1\">&</svg>|&lt;svg a=&quot;1&quot;&gt;&amp;&lt;/svg&gt;");
    stv_tval_free(o);
}

static void numbers_and_booleans_should_render_as_the_builder_formatted_them(void)
{
    stv_tval *o = stv_tval_object();
    stv_tval_set_num(o, "x", 0.1);
    stv_tval_set_num(o, "big", 1e300);
    stv_tval_set_fmt(o, "f", "%.2f Hz", 1.23456);
    stv_tval_set_bool(o, "yes", 1);
    stv_tval_set_bool(o, "no", 0);
    CHECK_RENDERS("{{x}} {{big}} {{f}} {{yes}} {{no}}", o, "0.1 1e+300 1.23 Hz true false");
    stv_tval_free(o);
}

static void sections_should_repeat_once_per_list_item_in_order(void)
{
    stv_tval *o = stv_tval_object();
    stv_tval *poles = stv_tval_set_list(o, "poles");
    for (int i = 1; i <= 3; i++) {
        stv_tval *p = stv_tval_list_push_object(poles);
        stv_tval_set_fmt(p, "n", "%d", i);
    }
    CHECK_RENDERS("<ul>{{#poles}}<li>{{n}}</li>{{/poles}}</ul>", o,
                  "<ul><li>1</li><li>2</li><li>3</li></ul>");
    stv_tval_free(o);
}

static void nested_sections_should_see_the_inner_and_outer_items(void)
{
    stv_tval *o = stv_tval_object();
    stv_tval *figs = stv_tval_set_list(o, "figs");
    const char *names[] = {"A", "B"};
    for (int i = 0; i < 2; i++) {
        stv_tval *f = stv_tval_list_push_object(figs);
        stv_tval_set_str(f, "name", names[i]);
        stv_tval *s = stv_tval_set_list(f, "series");
        stv_tval_list_push_fmt(s, "%d", i * 10 + 1);
        stv_tval_list_push_fmt(s, "%d", i * 10 + 2);
    }
    CHECK_RENDERS("{{#figs}}{{name}}:{{#series}}{{name}}{{.}},{{/series}};{{/figs}}", o,
                  "A:A1,A2,;B:B11,B12,;");
    stv_tval_free(o);
}

static void a_section_over_an_object_or_true_should_render_once(void)
{
    stv_tval *o = stv_tval_object();
    stv_tval *v = stv_tval_set_object(o, "vehicle");
    stv_tval_set_str(v, "name", "Yamaha");
    stv_tval_set_bool(o, "embed", 1);
    stv_tval_set_str(o, "note", "wet road");
    CHECK_RENDERS(
        "{{#vehicle}}<b>{{name}}</b>{{/vehicle}}{{#embed}}E{{/embed}}{{#note}}({{.}}){{/note}}", o,
        "<b>Yamaha</b>E(wet road)");
    stv_tval_free(o);
}

static void falsy_values_should_skip_sections_and_show_inverted_ones(void)
{
    stv_tval *o = stv_tval_object();
    stv_tval_set_list(o, "empty");
    stv_tval_set_bool(o, "off", 0);
    stv_tval_set_str(o, "blank", "");
    stv_tval_list_push_str(stv_tval_set_list(o, "full"), "x");
    CHECK_RENDERS("{{#empty}}E{{/empty}}{{^empty}}no rows{{/empty}}", o, "no rows");
    CHECK_RENDERS("{{#off}}O{{/off}}{{^off}}off{{/off}}", o, "off");
    CHECK_RENDERS("{{#blank}}B{{/blank}}{{^blank}}blank{{/blank}}", o, "blank");
    CHECK_RENDERS("{{#missing}}M{{/missing}}{{^missing}}missing{{/missing}}", o, "missing");
    CHECK_RENDERS("{{^full}}F{{/full}}", o, "");
    stv_tval_free(o);
}

static void empty_lists_should_render_nothing(void)
{
    stv_tval *o = stv_tval_object();
    stv_tval_set_list(o, "rows");
    CHECK_RENDERS("<table>{{#rows}}<tr>{{x}}</tr>{{/rows}}</table>", o, "<table></table>");
    stv_tval_free(o);
}

static void dotted_names_should_descend_into_objects(void)
{
    stv_tval *o = stv_tval_object();
    stv_tval *a = stv_tval_set_object(o, "a");
    stv_tval *b = stv_tval_set_object(a, "b");
    stv_tval_set_str(b, "c", "deep");
    stv_tval_set_str(o, "c", "top");
    CHECK_RENDERS("{{a.b.c}}|{{a.x.c}}|{{#a.b}}{{c}}{{/a.b}}", o, "deep||deep");
    stv_tval_free(o);
}

static void a_dotted_name_should_not_walk_up_once_its_first_part_is_found(void)
{
    /* mustache rule: a.b resolves a up the stack, then b only inside that a */
    stv_tval *o = stv_tval_object();
    stv_tval_set_str(stv_tval_set_object(o, "a"), "b", "outer");
    stv_tval *inner = stv_tval_set_object(o, "inner");
    stv_tval_set_object(inner, "a"); /* an a without b */
    CHECK_RENDERS("{{#inner}}[{{a.b}}]{{/inner}}", o, "[]");
    stv_tval_free(o);
}

static void names_should_be_looked_up_through_the_context_stack(void)
{
    stv_tval *o = stv_tval_object();
    stv_tval_set_str(o, "unit", "Hz");
    stv_tval_set_str(o, "name", "root");
    stv_tval *rows = stv_tval_set_list(o, "rows");
    stv_tval *r = stv_tval_list_push_object(rows);
    stv_tval_set_str(r, "name", "bounce");
    stv_tval_set_num(r, "f", 1.5);
    CHECK_RENDERS("{{#rows}}{{name}} {{f}} {{unit}}{{/rows}} {{name}}", o, "bounce 1.5 Hz root");
    stv_tval_free(o);
}

static void the_dot_should_name_the_current_item(void)
{
    stv_tval *o = stv_tval_object();
    stv_tval *l = stv_tval_set_list(o, "l");
    stv_tval_list_push_str(l, "a&b");
    stv_tval_list_push_num(l, 2);
    stv_tval_list_push_bool(l, 1);
    CHECK_RENDERS("{{#l}}<{{.}}>{{/l}}", o, "<a&amp;b><2><true>");
    stv_tval_free(o);
}

static void comments_should_vanish_even_across_lines(void)
{
    CHECK_RENDERS("a{{! a comment }}b{{!\n two\n lines }}c", NULL, "abc");
}

static void tags_alone_on_a_line_should_take_the_line_with_them(void)
{
    stv_tval *o = stv_tval_object();
    stv_tval *l = stv_tval_set_list(o, "l");
    stv_tval_list_push_str(l, "x");
    stv_tval_list_push_str(l, "y");
    CHECK_RENDERS("<ul>\n  {{#l}}\n  <li>{{.}}</li>\n  {{/l}}\n  {{! note }}\n</ul>\n", o,
                  "<ul>\n  <li>x</li>\n  <li>y</li>\n</ul>\n");
    /* a variable on its own line keeps it; a section tag next to text keeps it */
    CHECK_RENDERS("{{#l}}{{.}}\n{{/l}}", o, "x\ny\n");
    stv_tval_free(o);
}

static void missing_variables_should_render_empty_unless_strict(void)
{
    stv_tval *o = stv_tval_object();
    stv_tval_set_list(o, "list");
    CHECK_RENDERS("[{{nope}}][{{list}}]", o, "[][]");
    stv_error e = {0};
    stv_template_opts strict = {.strict = 1, .name = "t.html"};
    char *got = render_opts("ok\n{{nope}}", o, &strict, &e);
    CHECK(got == NULL);
    CHECK_STR_CONTAINS(e.msg, "t.html:2: no value named 'nope'");
    got = render_opts("{{list}}", o, &strict, &e);
    CHECK(got == NULL);
    CHECK_STR_CONTAINS(e.msg, "is a list or object");
    stv_tval_free(o);
}

static void an_unclosed_section_should_be_an_error_naming_its_line(void)
{
    CHECK_FAILS("a\nb\n{{#rows}}\nc", "report.html:3: section '{{#rows}}' is never closed");
    CHECK_FAILS("{{^x}}", "report.html:1: section '{{^x}}' is never closed");
}

static void a_mismatched_closing_tag_should_name_both_lines(void)
{
    CHECK_FAILS("{{#a}}\n{{#b}}\n{{/a}}",
                "report.html:3: '{{/a}}' does not match '{{#b}}' opened on line 2");
}

static void a_stray_closing_tag_should_be_an_error(void)
{
    CHECK_FAILS("x\n\n{{/a}}", "report.html:3: '{{/a}}' closes no open section");
}

static void an_unterminated_tag_should_be_an_error_naming_its_line(void)
{
    CHECK_FAILS("ok\n{{name}\nmore {{x}}", "report.html:2: unterminated tag '{{'");
    CHECK_FAILS("ok\nok\n{{{raw}}", "report.html:3: unterminated tag '{{{'");
    CHECK_FAILS("{{! never ends", "report.html:1: unterminated comment");
    CHECK_FAILS("x {{", "report.html:1: unterminated tag");
}

static void bad_names_partials_and_delimiters_should_be_errors(void)
{
    CHECK_FAILS("{{}}", "report.html:1: empty tag name");
    CHECK_FAILS("\n{{a b}}", "report.html:2: bad tag name 'a b'");
    CHECK_FAILS("{{a..b}}", "bad tag name 'a..b'");
    CHECK_FAILS("{{.a}}", "bad tag name '.a'");
    CHECK_FAILS("{{a.}}", "bad tag name 'a.'");
    CHECK_FAILS("{{>header}}", "report.html:1: no partial named 'header'");
    CHECK_FAILS("{{=<% %>=}}", "delimiter");
}

static char *render_with_partials(const char *tmpl, const stv_tval *ctx, int with_broken,
                                  stv_error *e)
{
    static const char row[] = "<tr>{{#cells}}<td>{{.}}</td>{{/cells}}</tr>";
    static const char table[] = "<table>\n{{#rows}}\n{{>row}}\n{{/rows}}\n</table>";
    static const char loop[] = "{{>loop}}";
    static const char broken[] = "ok\n{{#a}}";
    const stv_template_partial parts[] = {{"row", row, sizeof row - 1},
                                          {"table", table, sizeof table - 1},
                                          {"loop", loop, sizeof loop - 1},
                                          {"broken", broken, sizeof broken - 1}};
    stv_template_opts o = {
        .name = "report.html", .partials = parts, .npartials = 3 + !!with_broken};
    return render_opts(tmpl, ctx, &o, e);
}

static void partials_should_render_in_place_with_the_current_context(void)
{
    stv_tval *o = stv_tval_object();
    stv_tval *rows = stv_tval_set_list(o, "rows");
    for (int i = 0; i < 2; i++) {
        stv_tval *r = stv_tval_list_push_object(rows);
        stv_tval *c = stv_tval_set_list(r, "cells");
        stv_tval_list_push_fmt(c, "%d<", i);
        stv_tval_list_push_str(c, "x");
    }
    stv_error e = {0};
    char *got = render_with_partials("{{#t}}{{/t}}{{>table}}", o, 0, &e);
    /* Partials use the caller's context (rows), nest (row in table), escape,
     * and a line holding only a partial tag is dropped like a section tag. */
    CHECK_MSG(got && !strcmp(got, "<table>\n<tr><td>0&lt;</td><td>x</td></tr><tr><td>1&lt;</td>"
                                  "<td>x</td></tr></table>"),
              "got %s (%s)", got ? got : "(error)", e.msg);
    free(got);
    stv_tval_free(o);
}

static void bad_partials_should_be_errors_naming_the_partial(void)
{
    stv_error e = {0};
    char *got = render_with_partials("{{>loop}}", NULL, 0, &e);
    CHECK(!got && e.code == STV_ERR_INPUT);
    CHECK_STR_CONTAINS(e.msg, "partials nested deeper than 8");
    free(got);
    /* A broken partial is found before anything renders, even if unused. */
    got = render_with_partials("fine", NULL, 1, &e);
    CHECK(!got);
    CHECK_STR_CONTAINS(e.msg, "broken:2: section '{{#a}}' is never closed");
    free(got);
}

static void errors_without_a_template_name_should_say_line(void)
{
    stv_error e = {0};
    char *got = render_opts("\n\n{{#a}}", NULL, NULL, &e);
    CHECK(got == NULL);
    CHECK_STR_CONTAINS(e.msg, "line 3: section");
}

static void errors_in_unrendered_sections_should_still_be_found(void)
{
    /* the whole template is checked first: a bug in a rarely taken branch shows at once */
    CHECK_FAILS("{{#never}}{{bad name}}{{/never}}", "bad tag name");
}

static void nesting_deeper_than_the_limit_should_be_refused(void)
{
    stv_buf t = {0};
    for (int i = 0; i < 70; i++) stv_buf_adds(&t, "{{#a}}");
    for (int i = 0; i < 70; i++) stv_buf_adds(&t, "{{/a}}");
    stv_error e = {0};
    char *got = render_opts(t.data, NULL, NULL, &e);
    CHECK(got == NULL);
    CHECK_STR_CONTAINS(e.msg, "line 1: sections nested deeper than 64");
    stv_template_opts shallow = {.max_depth = 2};
    got = render_opts("{{#a}}{{#b}}{{#c}}{{/c}}{{/b}}{{/a}}", NULL, &shallow, &e);
    CHECK(got == NULL);
    CHECK_STR_CONTAINS(e.msg, "deeper than 2");
    got = render_opts("{{#a}}{{#b}}{{/b}}{{/a}}", NULL, &shallow, &e);
    CHECK(got != NULL);
    free(got);
    stv_buf_free(&t);
}

static void an_exponential_template_should_hit_the_limits_not_hang(void)
{
    stv_tval *o = stv_tval_object();
    stv_tval *l = stv_tval_set_list(o, "l");
    for (int i = 0; i < 10; i++) stv_tval_list_push_num(l, i);
    stv_buf t = {0};
    for (int i = 0; i < 20; i++) stv_buf_adds(&t, "{{#l}}");
    stv_buf_adds(&t, "{{.}}");
    for (int i = 0; i < 20; i++) stv_buf_adds(&t, "{{/l}}");
    stv_error e = {0};
    stv_template_opts small = {.max_output = 1000};
    char *got = render_opts(t.data, o, &small, &e);
    CHECK(got == NULL);
    CHECK_STR_CONTAINS(e.msg, "output exceeds 1000 bytes");
    /* silent loops produce no output: the step limit catches those */
    stv_buf_reset(&t);
    for (int i = 0; i < 20; i++) stv_buf_adds(&t, "{{#l}}");
    for (int i = 0; i < 20; i++) stv_buf_adds(&t, "{{/l}}");
    stv_template_opts few = {.max_steps = 100000};
    got = render_opts(t.data, o, &few, &e);
    CHECK(got == NULL);
    CHECK_STR_CONTAINS(e.msg, "more than 100000 steps");
    stv_buf_free(&t);
    stv_tval_free(o);
}

static void a_failed_render_should_leave_the_output_buffer_as_it_was(void)
{
    stv_buf b = {0};
    stv_buf_adds(&b, "before");
    stv_error e = {0};
    const char *t = "text{{#a}}";
    CHECK(stv_template_render(t, strlen(t), NULL, &b, &e) == STV_ERR_INPUT);
    CHECK(b.len == 6 && strcmp(b.data, "before") == 0);
    stv_template_opts strict = {.strict = 1};
    t = "lots of text {{x}}";
    CHECK(stv_template_render_opts(t, strlen(t), NULL, &strict, &b, &e) == STV_ERR_INPUT);
    CHECK(b.len == 6 && strcmp(b.data, "before") == 0);
    t = " after";
    CHECK(stv_template_render(t, strlen(t), NULL, &b, &e) == 0);
    CHECK(strcmp(b.data, "before after") == 0);
    stv_buf_free(&b);
}

static void text_with_nul_bytes_and_lone_braces_should_pass_through(void)
{
    const char t[] = "a\0b { } {x} }} c";
    stv_buf b = {0};
    stv_error e = {0};
    CHECK(stv_template_render(t, sizeof t - 1, NULL, &b, &e) == 0);
    CHECK(b.len == sizeof t - 1 && memcmp(b.data, t, sizeof t - 1) == 0);
    stv_buf_free(&b);
    CHECK_RENDERS("", NULL, "");
}

static void setting_a_key_twice_should_replace_the_value_in_place(void)
{
    stv_tval *o = stv_tval_object();
    stv_tval_set_str(o, "a", "1");
    stv_tval_set_str(o, "b", "2");
    stv_tval_set_list(o, "a"); /* replaced by a list */
    stv_tval_set_str(o, "a", "3");
    CHECK(stv_tval_count(o) == 2);
    CHECK(strcmp(stv_tval_key_at(o, 0), "a") == 0);
    CHECK(strcmp(stv_tval_text(stv_tval_at(o, 0)), "3") == 0);
    CHECK_RENDERS("{{a}}{{b}}", o, "32");
    stv_tval_free(o);
}

static void builder_calls_on_null_should_fail_harmlessly(void)
{
    CHECK(stv_tval_set_str(NULL, "a", "b") != 0);
    CHECK(stv_tval_set_list(NULL, "a") == NULL);
    CHECK(stv_tval_list_push_object(NULL) == NULL);
    CHECK(stv_tval_list_push_fmt(NULL, "%d", 1) != 0);
    CHECK(stv_tval_failed(NULL));
    stv_tval *l = stv_tval_list();
    CHECK(stv_tval_set_str(l, "key", "on a list") != 0); /* wrong container: refused */
    CHECK(stv_tval_failed(l));
    stv_buf b = {0};
    stv_error e = {0};
    CHECK(stv_template_render("x", 1, l, &b, &e) == STV_ERR_NOMEM);
    CHECK_STR_CONTAINS(e.msg, "incomplete");
    stv_buf_free(&b);
    stv_tval_free(l);
    stv_tval_free(NULL);
}

static void a_failure_deep_in_the_tree_should_mark_the_root(void)
{
    stv_tval *o = stv_tval_object();
    stv_tval *deep = stv_tval_set_object(stv_tval_set_object(o, "a"), "b");
    CHECK(!stv_tval_failed(o));
    stv_tval_set_str(deep, NULL, "no key"); /* an object member needs a key */
    CHECK(stv_tval_failed(deep));
    CHECK(stv_tval_failed(o));
    stv_tval_free(o);
}

static void the_table_helper_should_give_cells_and_named_columns(void)
{
    stv_tval *o = stv_tval_object();
    const char *cols[] = {"f", "zeta"};
    const double cells[] = {1.25, 0.5, 8.125, 0.25};
    CHECK(stv_tval_set_table(o, "modes", 2, 2, cols, cells, "%.2f") != NULL);
    CHECK_RENDERS("{{#modes.columns}}<th>{{.}}</th>{{/modes.columns}}"
                  "{{#modes.rows}}<tr>{{#cells}}<td>{{.}}</td>{{/cells}}</tr>{{/modes.rows}}",
                  o,
                  "<th>f</th><th>zeta</th><tr><td>1.25</td><td>0.50</td></tr>"
                  "<tr><td>8.12</td><td>0.25</td></tr>");
    CHECK_RENDERS("{{#modes.rows}}{{zeta}};{{/modes.rows}}", o, "0.50;0.25;");
    CHECK(stv_tval_set_table(o, "raw", 1, 1, cols, cells, NULL) != NULL);
    CHECK_RENDERS("{{#raw.rows}}{{f}}{{/raw.rows}}", o, "1.25");
    stv_tval_free(o);
}

#ifdef OOM_INJECTION
/* Builds a context of every kind and renders it; 0 on success, else the
 * failure seen (a failed tree or a render error). */
static int build_and_render(void)
{
    static const char tmpl[] =
        "{{name}} {{#rows}}<tr>{{#cells}}<td>{{.}}</td>{{/cells}}</tr>{{/rows}}"
        "{{#t.rows}}{{f}}{{/t.rows}}{{^none}}-{{/none}}{{a.b}}";
    const char *cols[] = {"f", "g"};
    const double cells[] = {1, 2, 3, 4, 5, 6};
    int rc = STV_ERR_NOMEM;
    stv_tval *o = stv_tval_object();
    stv_tval_set_str(o, "name", "<Yamaha>");
    stv_tval_set_fmt(stv_tval_set_object(o, "a"), "b", "%d", 7);
    stv_tval *rows = stv_tval_set_list(o, "rows");
    for (int i = 0; i < 3; i++) {
        stv_tval *c = stv_tval_set_list(stv_tval_list_push_object(rows), "cells");
        stv_tval_list_push_num(c, i);
        stv_tval_list_push_str(c, "x&y");
    }
    stv_tval_set_table(o, "t", 3, 2, cols, cells, NULL);
    if (!stv_tval_failed(o)) {
        stv_buf b = {0};
        stv_error e = {0};
        rc = stv_template_render(tmpl, sizeof tmpl - 1, o, &b, &e);
        stv_buf_free(&b);
    }
    stv_tval_free(o);
    return rc;
}
#endif

static void every_allocation_failure_should_be_reported_and_leak_nothing(void)
{
#ifdef OOM_INJECTION
    long calls = oom_calls;
    long live = oom_live;
    CHECK(build_and_render() == 0);
    if (oom_calls == calls) {
        fprintf(stderr, "  skipped: malloc is replaced by the runner (valgrind?)\n");
        return;
    }
    CHECK(oom_live == live);
    int failures = 0, k;
    for (k = 0; k < 100000; k++) {
        oom_countdown = k;
        int rc = build_and_render();
        int injected = oom_countdown < 0;
        oom_countdown = -1;
        CHECK_MSG(oom_live == live, "failing allocation %d leaked %ld blocks", k, oom_live - live);
        if (!injected) {
            CHECK(rc == 0);
            break;
        } /* k is past the last allocation */
        CHECK_MSG(rc == STV_ERR_NOMEM, "failing allocation %d gave %d", k, rc);
        failures++;
    }
    CHECK(failures > 20);
    fprintf(stderr, "  %d allocations failed one at a time, each reported, none leaked\n",
            failures);
#else
    fprintf(stderr, "  skipped: allocation-failure injection needs glibc without ASan\n");
#endif
}

int main(void)
{
    RUN(variables_should_escape_html_special_characters_by_default);
    RUN(partials_should_render_in_place_with_the_current_context);
    RUN(bad_partials_should_be_errors_naming_the_partial);
    RUN(a_hostile_string_should_come_out_escaped);
    RUN(triple_braces_and_ampersand_should_insert_raw_text);
    RUN(numbers_and_booleans_should_render_as_the_builder_formatted_them);
    RUN(sections_should_repeat_once_per_list_item_in_order);
    RUN(nested_sections_should_see_the_inner_and_outer_items);
    RUN(a_section_over_an_object_or_true_should_render_once);
    RUN(falsy_values_should_skip_sections_and_show_inverted_ones);
    RUN(empty_lists_should_render_nothing);
    RUN(dotted_names_should_descend_into_objects);
    RUN(a_dotted_name_should_not_walk_up_once_its_first_part_is_found);
    RUN(names_should_be_looked_up_through_the_context_stack);
    RUN(the_dot_should_name_the_current_item);
    RUN(comments_should_vanish_even_across_lines);
    RUN(tags_alone_on_a_line_should_take_the_line_with_them);
    RUN(missing_variables_should_render_empty_unless_strict);
    RUN(an_unclosed_section_should_be_an_error_naming_its_line);
    RUN(a_mismatched_closing_tag_should_name_both_lines);
    RUN(a_stray_closing_tag_should_be_an_error);
    RUN(an_unterminated_tag_should_be_an_error_naming_its_line);
    RUN(bad_names_partials_and_delimiters_should_be_errors);
    RUN(errors_without_a_template_name_should_say_line);
    RUN(errors_in_unrendered_sections_should_still_be_found);
    RUN(nesting_deeper_than_the_limit_should_be_refused);
    RUN(an_exponential_template_should_hit_the_limits_not_hang);
    RUN(a_failed_render_should_leave_the_output_buffer_as_it_was);
    RUN(text_with_nul_bytes_and_lone_braces_should_pass_through);
    RUN(setting_a_key_twice_should_replace_the_value_in_place);
    RUN(builder_calls_on_null_should_fail_harmlessly);
    RUN(a_failure_deep_in_the_tree_should_mark_the_root);
    RUN(the_table_helper_should_give_cells_and_named_columns);
    RUN(every_allocation_failure_should_be_reported_and_leak_nothing);
    return check_finish();
}
