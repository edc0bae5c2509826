/* template.h: a small mustache-like template engine and the value tree it renders. */
#ifndef STV_TEMPLATE_H
#define STV_TEMPLATE_H

#include <stddef.h>

#include "stv/buf.h"
#include "stv/error.h"

/* ---- Values -------------------------------------------------------------
 *
 * A context is a tree of stv_tval: strings, numbers (formatted to text when
 * set, so the template never decides precision), booleans, lists, and
 * objects whose keys keep insertion order. Build it top-down:
 *
 *     stv_tval *o = stv_tval_object();
 *     stv_tval_set_str(o, "name", "Yamaha");
 *     stv_tval *rows = stv_tval_set_list(o, "poles");
 *     stv_tval *r = stv_tval_list_push_object(rows);
 *     stv_tval_set_fmt(r, "freq", "%.2f", 1.234);
 *     if (stv_tval_failed(o)) ...out of memory...
 *     stv_tval_free(o);
 *
 * Allocation failures are sticky, like stv_buf: a failing setter returns
 * non-zero (or NULL for the container-returning ones) and marks the whole
 * tree failed; every setter accepts a NULL container as a harmless no-op
 * that fails, so a chain of calls can be checked once at the end with
 * stv_tval_failed(root). stv_template_render refuses a failed tree.
 * Strings are copied; the caller keeps ownership of what it passes in.
 * Setting a key that already exists replaces its value in place. */

typedef struct stv_tval stv_tval;

typedef enum stv_tval_kind {
    STV_TVAL_STR = 1, /* text, rendered as is (escaped unless raw) */
    STV_TVAL_NUM,     /* a number already formatted to text */
    STV_TVAL_BOOL,
    STV_TVAL_LIST,
    STV_TVAL_OBJECT,
} stv_tval_kind;

/* Roots. NULL when out of memory. Free with stv_tval_free (NULL is a no-op);
 * only roots are freed, children belong to their parent. */
stv_tval *stv_tval_object(void);
stv_tval *stv_tval_list(void);
void stv_tval_free(stv_tval *v);

/* Non-zero if any allocation in this tree failed (or v is NULL). */
int stv_tval_failed(const stv_tval *v);

/* Object members; return 0 on success. Numbers: stv_tval_set_num uses the
 * shortest text that reads back equal ("nan"/"inf" spelled out);
 * stv_tval_set_fmt takes a printf format for the caller's own precision.
 * Both make a NUM, which sections treat as truthy even when it reads "0". */
int stv_tval_set_str(stv_tval *obj, const char *key, const char *s);
int stv_tval_set_num(stv_tval *obj, const char *key, double x);
int stv_tval_set_fmt(stv_tval *obj, const char *key, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
int stv_tval_set_bool(stv_tval *obj, const char *key, int b);
/* New empty list or object under key, owned by obj; NULL when out of memory. */
stv_tval *stv_tval_set_list(stv_tval *obj, const char *key);
stv_tval *stv_tval_set_object(stv_tval *obj, const char *key);

/* List items, appended at the end; same conventions as the setters. */
int stv_tval_list_push_str(stv_tval *list, const char *s);
int stv_tval_list_push_num(stv_tval *list, double x);
int stv_tval_list_push_fmt(stv_tval *list, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
int stv_tval_list_push_bool(stv_tval *list, int b);
stv_tval *stv_tval_list_push_list(stv_tval *list);
stv_tval *stv_tval_list_push_object(stv_tval *list);

/* A table under key, for `{{#key.rows}}<tr>{{#cells}}<td>{{.}}</td>{{/cells}}</tr>{{/key.rows}}`
 * or by column name (`{{#key.rows}}{{freq}}{{/key.rows}}`):
 *     key.columns  list of the ncols column names
 *     key.rows     nrows objects, each with `cells` (list of the row's values)
 *                  and one member per column name
 * cells is row-major nrows x ncols; fmt is a printf format for one double,
 * or NULL for the shortest round-trip text. Returns the table object or NULL. */
stv_tval *stv_tval_set_table(stv_tval *obj, const char *key, size_t nrows, size_t ncols,
                             const char *const *columns, const double *cells, const char *fmt);

/* Reading (the renderer uses these; so can tests). */
stv_tval_kind stv_tval_kind_of(const stv_tval *v);
/* Text of a STR or NUM value ("" for others); the pointer lives as long as v. */
const char *stv_tval_text(const stv_tval *v);
/* Items of a list or members of an object (0 for others). */
size_t stv_tval_count(const stv_tval *v);
const stv_tval *stv_tval_at(const stv_tval *v, size_t i); /* NULL if out of range */
const char *stv_tval_key_at(const stv_tval *v, size_t i); /* objects only, else NULL */
/* Member of an object by name of n bytes (no NUL needed); NULL if absent. */
const stv_tval *stv_tval_get(const stv_tval *obj, const char *name, size_t n);
/* Booleans: value of a BOOL; other kinds answer 0. */
int stv_tval_bool(const stv_tval *v);

/* ---- Templates ----------------------------------------------------------
 *
 *   {{name}}              value of name, HTML-escaped (& < > " ')
 *   {{{name}}} {{&name}}  value of name, raw: only for markup we built ourselves
 *   {{a.b.c}}             dotted lookup: a is found up the context stack,
 *                         b and c are then looked up inside a only
 *   {{.}}                 the current item
 *   {{#name}}..{{/name}}  section: once per item of a non-empty list (the item
 *                         becomes the current context), once for an object
 *                         (pushed as context), a non-empty string or number
 *                         (pushed) or true; skipped for missing, false, "" and []
 *   {{^name}}..{{/name}}  inverted: once exactly when the section would be skipped
 *   {{! comment }}        dropped; may span lines
 *   {{>name}}             partial: the template opts.partials names `name`,
 *                         rendered in place with the current context stack
 *                         (partials may use partials, 8 deep at most)
 *
 * Names are looked up from the innermost context outwards. A missing
 * variable renders as nothing (or is an error with .strict). Booleans
 * render as "true"/"false", lists and objects as nothing (error if strict).
 * A line holding only a section, inverted, closing, comment or partial tag
 * (and blanks) is dropped entirely, so templates can put tags on their own
 * lines. Delimiter changes ({{=<% %>=}}) are not supported and are reported
 * as errors; so is a partial name opts.partials does not hold.
 *
 * The whole template is checked before anything is rendered: unterminated
 * tags, bad names, unclosed sections, mismatched or stray closing tags and
 * nesting deeper than max_depth are errors of kind STV_ERR_INPUT naming the
 * line, "NAME:LINE: ..." (or "line LINE: ..." without .name). */

/* A named template that {{>name}} renders in place. */
typedef struct stv_template_partial {
    const char *name; /* as written after {{> */
    const char *text; /* need not be NUL-terminated */
    size_t len;
} stv_template_partial;

typedef struct stv_template_opts {
    const char *name;                     /* template file name for messages; NULL: none */
    const stv_template_partial *partials; /* checked whole before rendering, like the template */
    size_t npartials;
    int max_depth;     /* section nesting limit; 0: 64 */
    size_t max_output; /* bytes one render may append; 0: 256 MiB */
    size_t max_steps;  /* tags and texts one render may visit; 0: 64 M */
    int strict;        /* a missing variable or a list/object variable is an error */
} stv_template_opts;

/* Renders tmpl (len bytes, need not be NUL-terminated, may hold NULs in
 * text) with ctx (may be NULL: every name is missing) and appends the
 * result to out. Returns 0, or an STV_ERR_* code with err filled; on
 * failure out is left as it was before the call (its length restored).
 * The limits in opts bound time and memory for hostile templates
 * (nested sections over lists multiply); opts NULL means all defaults. */
int stv_template_render_opts(const char *tmpl, size_t len, const stv_tval *ctx,
                             const stv_template_opts *opts, stv_buf *out, stv_error *err);

/* stv_template_render_opts with all defaults. */
int stv_template_render(const char *tmpl, size_t len, const stv_tval *ctx, stv_buf *out,
                        stv_error *err);

#endif
