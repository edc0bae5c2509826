/* template.c: parses a mustache-like template, checks it whole, then renders it. */
#include "stv/template.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum {
    DEFAULT_MAX_DEPTH = 64,
    NAME_SHOWN = 40,      /* longest name quoted in an error message */
    MAX_PARTIAL_NEST = 8, /* {{>a}} inside a inside ...: also stops a partial using itself */
};
#define DEFAULT_MAX_OUTPUT ((size_t)256 << 20)
#define DEFAULT_MAX_STEPS  ((size_t)64 << 20)

typedef enum tok_kind { T_TEXT, T_VAR, T_RAW, T_SECTION, T_INVERTED, T_CLOSE, T_PARTIAL } tok_kind;

typedef struct tok {
    tok_kind kind;
    const char *s; /* text, or the tag's name (trimmed); points into the template */
    size_t n;      /* bytes at s */
    int line;      /* line of the tag's "{{" (of the text's first byte for T_TEXT) */
    size_t close;  /* T_SECTION, T_INVERTED: index of the matching T_CLOSE;
                      T_PARTIAL: index into opts.partials */
} tok;

/* Everything the parser needs; the token list is the result. */
typedef struct parser {
    const char *t;
    size_t len;
    const stv_template_opts *opts;
    stv_error *err;
    tok *toks;
    size_t n, cap;
    size_t *open;  /* indices of the sections not closed yet */
    int depth;     /* entries in open */
    int max_depth; /* from opts */
    int deepest;   /* deepest nesting seen: sizes the render context stack */
} parser;

static int fail_at(const stv_template_opts *o, stv_error *err, int code, int line, const char *what)
{
    if (o->name) return stv_error_set(err, code, "%s:%d: %s", o->name, line, what);
    return stv_error_set(err, code, "line %d: %s", line, what);
}

/* A name for a message: quoted as written when printable and short. */
static void describe_name(char *dst, size_t cap, const char *s, size_t n)
{
    size_t shown = n < NAME_SHOWN ? n : NAME_SHOWN;
    for (size_t i = 0; i < shown; i++) {
        unsigned char c = (unsigned char)s[i];
        if (c < 0x20 || c >= 0x7f) {
            snprintf(dst, cap, "(unprintable)");
            return;
        }
    }
    snprintf(dst, cap, "%.*s%s", (int)shown, s, n > shown ? "..." : "");
}

static int push_tok(parser *p, tok_kind kind, const char *s, size_t n, int line)
{
    if (p->n == p->cap) {
        size_t cap = p->cap ? p->cap * 2 : 64;
        if (cap > SIZE_MAX / sizeof *p->toks) cap = 0;
        tok *t = cap ? realloc(p->toks, cap * sizeof *t) : NULL;
        if (!t) return stv_error_set(p->err, STV_ERR_NOMEM, "out of memory parsing a template");
        p->toks = t;
        p->cap = cap;
    }
    p->toks[p->n++] = (tok){.kind = kind, .s = s, .n = n, .line = line};
    return 0;
}

static int count_newlines(const char *s, size_t n)
{
    int k = 0;
    for (size_t i = 0; i < n; i++) k += s[i] == '\n';
    return k;
}

static int is_name_char(unsigned char c)
{
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-';
}

/* "." alone, or segments of [A-Za-z0-9_-] joined by single dots. */
static int check_name(parser *p, const char *s, size_t n, int line)
{
    char shown[NAME_SHOWN + 16], msg[128];
    if (n == 0) return fail_at(p->opts, p->err, STV_ERR_INPUT, line, "empty tag name");
    if (n == 1 && s[0] == '.') return 0;
    int seg = 0; /* bytes in the current dotted segment */
    for (size_t i = 0; i < n; i++) {
        if (s[i] == '.') {
            if (seg == 0) break;
            seg = 0;
        } else if (is_name_char((unsigned char)s[i])) {
            seg++;
        } else {
            seg = -1;
            break;
        }
    }
    if (seg > 0) return 0;
    describe_name(shown, sizeof shown, s, n);
    snprintf(msg, sizeof msg, "bad tag name '%s' (letters, digits, _ - and dots only)", shown);
    return fail_at(p->opts, p->err, STV_ERR_INPUT, line, msg);
}

/* Finds `close` (2 or 3 bytes) from i; -1 if absent, or if a newline comes
 * first and the tag must fit on one line: a missing "}}" is then reported on
 * the line of the "{{" rather than swallowing text up to some later tag. */
static ptrdiff_t find_close(const char *t, size_t len, size_t i, const char *close, int one_line)
{
    size_t cn = strlen(close);
    for (; i + cn <= len; i++) {
        if (one_line && t[i] == '\n') return -1;
        if (memcmp(t + i, close, cn) == 0) return (ptrdiff_t)i;
    }
    return -1;
}

/* A section, inverted, closing or comment tag alone on its line (with blanks)
 * takes the whole line with it. Returns 1 and sets *cut (where the text
 * before it ends) and *next (where scanning resumes) when standalone. */
static int standalone(const char *t, size_t len, size_t text_start, size_t tag_start,
                      size_t tag_end, size_t *cut, size_t *next)
{
    size_t ls = tag_start;
    while (ls > text_start && (t[ls - 1] == ' ' || t[ls - 1] == '\t')) ls--;
    if (ls != 0 && t[ls - 1] != '\n') return 0;
    size_t re = tag_end;
    while (re < len && (t[re] == ' ' || t[re] == '\t')) re++;
    if (re == len)
        *next = len;
    else if (t[re] == '\n')
        *next = re + 1;
    else if (t[re] == '\r' && re + 1 < len && t[re + 1] == '\n')
        *next = re + 2;
    else
        return 0;
    *cut = ls;
    return 1;
}

static int open_section(parser *p, int line)
{
    if (p->depth >= p->max_depth) {
        char msg[96];
        snprintf(msg, sizeof msg, "sections nested deeper than %d", p->opts->max_depth);
        return fail_at(p->opts, p->err, STV_ERR_INPUT, line, msg);
    }
    p->open[p->depth++] = p->n - 1;
    if (p->depth > p->deepest) p->deepest = p->depth;
    return 0;
}

static int close_section(parser *p, const char *s, size_t n, int line)
{
    char shown[NAME_SHOWN + 16], shown2[NAME_SHOWN + 16], msg[256];
    describe_name(shown, sizeof shown, s, n);
    if (p->depth == 0) {
        snprintf(msg, sizeof msg, "'{{/%s}}' closes no open section", shown);
        return fail_at(p->opts, p->err, STV_ERR_INPUT, line, msg);
    }
    tok *o = &p->toks[p->open[p->depth - 1]];
    if (o->n != n || memcmp(o->s, s, n) != 0) {
        describe_name(shown2, sizeof shown2, o->s, o->n);
        snprintf(msg, sizeof msg, "'{{/%s}}' does not match '{{%c%s}}' opened on line %d", shown,
                 o->kind == T_SECTION ? '#' : '^', shown2, o->line);
        return fail_at(p->opts, p->err, STV_ERR_INPUT, line, msg);
    }
    o->close = p->n - 1;
    p->depth--;
    return 0;
}

/* Reads one tag starting at "{{" (t[at]); sets *end past its closing braces. */
static int parse_tag(parser *p, size_t at, int line, size_t text_start, size_t *resume,
                     size_t *text_end)
{
    const char *t = p->t;
    size_t q = at + 2, body, tag_end;
    int kind = T_VAR, comment = 0;
    ptrdiff_t c;
    char sigil = q < p->len ? t[q] : '\0';
    if (sigil == '{') {
        kind = T_RAW;
        body = q + 1;
        c = find_close(t, p->len, body, "}}}", 1);
        if (c < 0)
            return fail_at(p->opts, p->err, STV_ERR_INPUT, line,
                           "unterminated tag '{{{' (no '}}}' on the same line)");
        tag_end = (size_t)c + 3;
    } else {
        body = q + 1;
        switch (sigil) {
        case '#':
            kind = T_SECTION;
            break;
        case '^':
            kind = T_INVERTED;
            break;
        case '/':
            kind = T_CLOSE;
            break;
        case '&':
            kind = T_RAW;
            break;
        case '!':
            comment = 1;
            break;
        case '>':
            kind = T_PARTIAL;
            break;
        case '=':
            return fail_at(p->opts, p->err, STV_ERR_INPUT, line,
                           "delimiter changes '{{=...=}}' are not supported");
        default:
            body = q;
        }
        c = find_close(t, p->len, body, "}}", !comment);
        if (c < 0)
            return fail_at(p->opts, p->err, STV_ERR_INPUT, line,
                           comment ? "unterminated comment '{{!' (no closing '}}')"
                                   : "unterminated tag '{{' (no '}}' on the same line)");
        tag_end = (size_t)c + 2;
    }

    *resume = tag_end;
    *text_end = at;
    if (comment || kind == T_SECTION || kind == T_INVERTED || kind == T_CLOSE || kind == T_PARTIAL)
        standalone(t, p->len, text_start, at, tag_end, text_end, resume);
    if (*text_end > text_start &&
        push_tok(p, T_TEXT, t + text_start, *text_end - text_start, 0) != 0)
        return STV_ERR_NOMEM;
    if (comment) return 0;

    const char *s = t + body;
    size_t n = (size_t)c - body;
    while (n && (s[0] == ' ' || s[0] == '\t')) {
        s++;
        n--;
    }
    while (n && (s[n - 1] == ' ' || s[n - 1] == '\t')) n--;
    int rc = check_name(p, s, n, line);
    if (rc) return rc;
    if (push_tok(p, kind, s, n, line) != 0) return STV_ERR_NOMEM;
    if (kind == T_PARTIAL) {
        size_t k = 0;
        while (k < p->opts->npartials && (strlen(p->opts->partials[k].name) != n ||
                                          memcmp(p->opts->partials[k].name, s, n) != 0))
            k++;
        if (k == p->opts->npartials) {
            char shown[NAME_SHOWN + 16], msg[160];
            describe_name(shown, sizeof shown, s, n);
            snprintf(msg, sizeof msg, "no partial named '%s'", shown);
            return fail_at(p->opts, p->err, STV_ERR_INPUT, line, msg);
        }
        p->toks[p->n - 1].close = k;
        return 0;
    }
    if (kind == T_SECTION || kind == T_INVERTED) return open_section(p, line);
    if (kind == T_CLOSE) return close_section(p, s, n, line);
    return 0;
}

/* Tokenizes and checks the whole template; p->toks holds the result. */
static int parse(parser *p)
{
    size_t pos = 0, text_start = 0;
    int line = 1;
    for (;;) {
        size_t at = pos;
        while (at + 1 < p->len && !(p->t[at] == '{' && p->t[at + 1] == '{')) at++;
        if (at + 1 >= p->len) break;
        line += count_newlines(p->t + pos, at - pos);
        size_t resume = at, text_end = at;
        int rc = parse_tag(p, at, line, text_start, &resume, &text_end);
        if (rc) return rc;
        line += count_newlines(p->t + at, resume - at);
        pos = text_start = resume;
    }
    if (p->len > text_start && push_tok(p, T_TEXT, p->t + text_start, p->len - text_start, 0) != 0)
        return STV_ERR_NOMEM;
    if (p->depth > 0) {
        const tok *o = &p->toks[p->open[p->depth - 1]];
        char shown[NAME_SHOWN + 16], msg[160];
        describe_name(shown, sizeof shown, o->s, o->n);
        snprintf(msg, sizeof msg, "section '{{%c%s}}' is never closed",
                 o->kind == T_SECTION ? '#' : '^', shown);
        return fail_at(p->opts, p->err, STV_ERR_INPUT, o->line, msg);
    }
    return 0;
}

/* ---- Rendering ---------------------------------------------------------- */

/* A template parsed and checked: the main one, or a partial. */
typedef struct parsed {
    tok *toks;
    size_t n;
    int deepest;
} parsed;

typedef struct renderer {
    const tok *toks;
    const parsed *partials; /* opts.partials, parsed */
    int nest;               /* partials being rendered inside each other */
    const stv_tval **stack; /* context stack, innermost last */
    int sp;                 /* entries in stack */
    stv_buf *out;
    size_t start; /* out->len on entry */
    size_t steps;
    const stv_template_opts *opts;
    size_t max_output, max_steps;
    stv_error *err;
} renderer;

/* Dotted lookup: the first segment walks up the stack, the rest stay inside. */
static const stv_tval *lookup(const renderer *r, const char *s, size_t n)
{
    if (n == 1 && s[0] == '.') return r->stack[r->sp - 1];
    const char *dot = memchr(s, '.', n);
    size_t seg = dot ? (size_t)(dot - s) : n;
    const stv_tval *v = NULL;
    for (int f = r->sp - 1; f >= 0 && !v; f--) v = stv_tval_get(r->stack[f], s, seg);
    while (v && seg < n) {
        s += seg + 1;
        n -= seg + 1;
        dot = memchr(s, '.', n);
        seg = dot ? (size_t)(dot - s) : n;
        v = stv_tval_get(v, s, seg);
    }
    return v;
}

static int truthy(const stv_tval *v)
{
    switch (stv_tval_kind_of(v)) {
    case STV_TVAL_STR:
        return stv_tval_text(v)[0] != '\0';
    case STV_TVAL_NUM:
        return 1;
    case STV_TVAL_BOOL:
        return stv_tval_bool(v);
    case STV_TVAL_LIST:
        return stv_tval_count(v) > 0;
    case STV_TVAL_OBJECT:
        return 1;
    default:
        return 0;
    }
}

static int render_fail(renderer *r, const tok *k, int code, const char *what)
{
    return fail_at(r->opts, r->err, code, k->line, what);
}

static int render_var(renderer *r, const tok *k)
{
    const stv_tval *v = lookup(r, k->s, k->n);
    char shown[NAME_SHOWN + 16], msg[160];
    switch (stv_tval_kind_of(v)) {
    case STV_TVAL_STR:
    case STV_TVAL_NUM:
        if (k->kind == T_RAW)
            stv_buf_adds(r->out, stv_tval_text(v));
        else
            stv_buf_add_html(r->out, stv_tval_text(v));
        return 0;
    case STV_TVAL_BOOL:
        stv_buf_adds(r->out, stv_tval_bool(v) ? "true" : "false");
        return 0;
    default:
        if (!r->opts->strict) return 0;
        describe_name(shown, sizeof shown, k->s, k->n);
        snprintf(msg, sizeof msg,
                 v ? "'%s' is a list or object, not a value" : "no value named '%s'", shown);
        return render_fail(r, k, STV_ERR_INPUT, msg);
    }
}

static int render_range(renderer *r, size_t i, size_t end);

/* Renders the body of section k (tokens up to k->close) once with v pushed,
 * or with the context unchanged when v is NULL. */
static int render_body(renderer *r, const tok *k, size_t i, const stv_tval *v)
{
    if (v) r->stack[r->sp++] = v;
    int rc = render_range(r, i + 1, k->close);
    if (v) r->sp--;
    return rc;
}

static int render_section(renderer *r, size_t i)
{
    const tok *k = &r->toks[i];
    const stv_tval *v = lookup(r, k->s, k->n);
    if (k->kind == T_INVERTED) return truthy(v) ? 0 : render_body(r, k, i, NULL);
    if (!truthy(v)) return 0;
    switch (stv_tval_kind_of(v)) {
    case STV_TVAL_LIST:
        for (size_t j = 0; j < stv_tval_count(v); j++) {
            int rc = render_body(r, k, i, stv_tval_at(v, j));
            if (rc) return rc;
        }
        return 0;
    case STV_TVAL_BOOL:
        return render_body(r, k, i, NULL);
    default:
        return render_body(r, k, i, v);
    }
}

static int render_range(renderer *r, size_t i, size_t end)
{
    char msg[160];
    while (i < end) {
        const tok *k = &r->toks[i];
        if (++r->steps > r->max_steps) {
            snprintf(msg, sizeof msg,
                     "rendering takes more than %zu steps "
                     "(sections nested over long lists?)",
                     r->max_steps);
            return render_fail(r, k, STV_ERR_INPUT, msg);
        }
        int rc = 0;
        switch (k->kind) {
        case T_TEXT:
            stv_buf_add(r->out, k->s, k->n);
            break;
        case T_VAR:
        case T_RAW:
            rc = render_var(r, k);
            break;
        case T_SECTION:
        case T_INVERTED:
            rc = render_section(r, i);
            i = k->close;
            break;
        case T_CLOSE:
            break; /* not reached: ranges end before their close */
        case T_PARTIAL:
            if (r->nest >= MAX_PARTIAL_NEST) {
                snprintf(msg, sizeof msg, "partials nested deeper than %d (one uses itself?)",
                         MAX_PARTIAL_NEST);
                rc = render_fail(r, k, STV_ERR_INPUT, msg);
                break;
            }
            const parsed *pt = &r->partials[k->close];
            const tok *saved = r->toks;
            r->toks = pt->toks;
            r->nest++;
            rc = render_range(r, 0, pt->n);
            r->nest--;
            r->toks = saved;
            break;
        }
        if (rc) return rc;
        if (stv_buf_failed(r->out))
            return render_fail(r, k, STV_ERR_NOMEM, "out of memory rendering a template");
        if (r->out->len - r->start > r->max_output) {
            snprintf(msg, sizeof msg, "output exceeds %zu bytes", r->max_output);
            return render_fail(r, k, STV_ERR_INPUT, msg);
        }
        i++;
    }
    return 0;
}

/* Parses and checks one template into out (tokens owned by the caller). */
static int parse_one(const char *t, size_t len, const stv_template_opts *o, parsed *out,
                     stv_error *err)
{
    if (!t && len) return stv_error_set(err, STV_ERR_INPUT, "template text is NULL");
    parser p = {.t = t, .len = len, .opts = o, .err = err, .max_depth = o->max_depth};
    /* The open-section stack can't be deeper than there are tags. */
    size_t open_cap = (size_t)o->max_depth < len / 5 + 1 ? (size_t)o->max_depth : len / 5 + 1;
    p.open = malloc(open_cap * sizeof *p.open);
    if (!p.open) return stv_error_set(err, STV_ERR_NOMEM, "out of memory parsing a template");
    if (p.max_depth > (int)open_cap) p.max_depth = (int)open_cap;
    int rc = parse(&p);
    free(p.open);
    if (rc) {
        free(p.toks);
        return rc;
    }
    *out = (parsed){p.toks, p.n, p.deepest};
    return 0;
}

int stv_template_render_opts(const char *tmpl, size_t len, const stv_tval *ctx,
                             const stv_template_opts *opts, stv_buf *out, stv_error *err)
{
    stv_template_opts o = opts ? *opts : (stv_template_opts){0};
    if (o.max_depth <= 0) o.max_depth = DEFAULT_MAX_DEPTH;
    if (!o.max_output) o.max_output = DEFAULT_MAX_OUTPUT;
    if (!o.max_steps) o.max_steps = DEFAULT_MAX_STEPS;
    if (!tmpl && len) return stv_error_set(err, STV_ERR_INPUT, "template text is NULL");
    if (ctx && stv_tval_failed(ctx))
        return stv_error_set(err, STV_ERR_NOMEM,
                             "template context is incomplete (out of memory building it)");
    if (stv_buf_failed(out))
        return stv_error_set(err, STV_ERR_NOMEM, "output buffer already failed");

    parsed main = {0}, *parts = o.npartials ? calloc(o.npartials, sizeof *parts) : NULL;
    int rc = o.npartials && !parts ? stv_error_set(err, STV_ERR_NOMEM, "out of memory") : 0;
    if (!rc) rc = parse_one(tmpl, len, &o, &main, err);
    for (size_t k = 0; !rc && k < o.npartials; k++) {
        stv_template_opts po = o;
        po.name = o.partials[k].name; /* messages name the partial */
        rc = parse_one(o.partials[k].text, o.partials[k].len, &po, &parts[k], err);
    }
    /* The context stack holds the main template's sections and those of up
     * to MAX_PARTIAL_NEST partials opened inside each other. */
    int deepest = main.deepest, pdeep = 0;
    for (size_t k = 0; k < o.npartials; k++)
        if (parts[k].deepest > pdeep) pdeep = parts[k].deepest;
    const stv_tval **stack =
        rc ? NULL
           : malloc(((size_t)deepest + 1 + (size_t)MAX_PARTIAL_NEST * (size_t)pdeep) *
                    sizeof *stack);
    if (!rc && !stack) rc = stv_error_set(err, STV_ERR_NOMEM, "out of memory rendering a template");
    if (rc) {
        free(main.toks);
        for (size_t k = 0; parts && k < o.npartials; k++) free(parts[k].toks);
        free(parts);
        return rc;
    }
    parser p = {.toks = main.toks, .n = main.n};
    renderer r = {.toks = p.toks,
                  .partials = parts,
                  .out = out,
                  .start = out->len,
                  .opts = &o,
                  .max_output = o.max_output,
                  .max_steps = o.max_steps,
                  .err = err};
    r.stack = stack;
    r.stack[r.sp++] = ctx;
    rc = render_range(&r, 0, p.n);
    if (rc) { /* leave out as it was: what came before this call is intact */
        out->len = r.start;
        if (out->data) out->data[out->len] = '\0';
        out->failed = 0;
    } else if (!out->data) {
        stv_buf_add(out, "", 0); /* an empty render still leaves a terminated string */
        if (stv_buf_failed(out)) rc = stv_error_set(err, STV_ERR_NOMEM, "out of memory");
    }
    free(r.stack);
    free(p.toks);
    for (size_t k = 0; k < o.npartials; k++) free(parts[k].toks);
    free(parts);
    return rc;
}

int stv_template_render(const char *tmpl, size_t len, const stv_tval *ctx, stv_buf *out,
                        stv_error *err)
{
    return stv_template_render_opts(tmpl, len, ctx, NULL, out, err);
}
