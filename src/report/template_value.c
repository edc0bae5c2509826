/* template_value.c: the value tree (strings, numbers, lists, objects) templates render. */
#include "stv/template.h"

#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct stv_tval {
    stv_tval_kind kind;
    int failed;       /* an allocation in this subtree failed (propagated to the root) */
    stv_tval *parent; /* so a failure deep down marks the root */
    char *text;       /* STR, NUM: owned, NUL-terminated */
    int b;            /* BOOL */
    stv_tval **items; /* LIST, OBJECT: owned children */
    char **keys;      /* OBJECT: owned names, parallel to items */
    size_t n, cap;
};

/* Marks v and every ancestor failed; returns -1 for the caller to pass on. */
static int mark_failed(stv_tval *v)
{
    for (; v; v = v->parent) v->failed = 1;
    return -1;
}

static stv_tval *new_value(stv_tval_kind kind)
{
    stv_tval *v = calloc(1, sizeof *v);
    if (v) v->kind = kind;
    return v;
}

stv_tval *stv_tval_object(void)
{
    return new_value(STV_TVAL_OBJECT);
}
stv_tval *stv_tval_list(void)
{
    return new_value(STV_TVAL_LIST);
}

static void free_children(stv_tval *v)
{
    for (size_t i = 0; i < v->n; i++) {
        stv_tval_free(v->items[i]);
        if (v->keys) free(v->keys[i]);
    }
    free(v->items);
    free(v->keys);
}

void stv_tval_free(stv_tval *v)
{
    if (!v) return;
    free_children(v);
    free(v->text);
    free(v);
}

int stv_tval_failed(const stv_tval *v)
{
    return !v || v->failed;
}

static char *dup_str(const char *s)
{
    size_t n = strlen(s) + 1;
    char *p = malloc(n);
    if (p) memcpy(p, s, n);
    return p;
}

static char *vformat(const char *fmt, va_list ap)
{
    stv_buf b = {0};
    stv_buf_vprintf(&b, fmt, ap);
    if (stv_buf_failed(&b) || !b.data) {
        stv_buf_free(&b);
        return NULL;
    }
    return b.data; /* ownership moves to the caller */
}

static char *format_double(double x)
{
    stv_buf b = {0};
    stv_buf_add_double(&b, x);
    if (stv_buf_failed(&b) || !b.data) {
        stv_buf_free(&b);
        return NULL;
    }
    return b.data;
}

/* Makes room for one more child; keys too for objects. */
static int grow(stv_tval *c)
{
    if (c->n < c->cap) return 0;
    size_t cap = c->cap ? c->cap * 2 : 4;
    if (cap > SIZE_MAX / sizeof *c->items) return -1;
    stv_tval **items = realloc(c->items, cap * sizeof *items);
    if (!items) return -1;
    c->items = items;
    if (c->kind == STV_TVAL_OBJECT) {
        char **keys = realloc(c->keys, cap * sizeof *keys);
        if (!keys) return -1; /* items grew harmlessly; cap stays old */
        c->keys = keys;
    }
    c->cap = cap;
    return 0;
}

/* Attaches child v (owned from now on, even on failure) to container c:
 * appended for lists, under key for objects (replacing an existing key). */
static int attach(stv_tval *c, const char *key, stv_tval *v)
{
    if (!c) {
        stv_tval_free(v);
        return -1;
    }
    if (!v) return mark_failed(c);
    v->parent = c;
    if (c->kind == STV_TVAL_OBJECT) {
        if (!key) {
            stv_tval_free(v);
            return mark_failed(c);
        }
        for (size_t i = 0; i < c->n; i++) {
            if (strcmp(c->keys[i], key) == 0) {
                stv_tval_free(c->items[i]);
                c->items[i] = v;
                return 0;
            }
        }
        char *k = dup_str(key);
        if (!k || grow(c) != 0) {
            free(k);
            stv_tval_free(v);
            return mark_failed(c);
        }
        c->keys[c->n] = k;
    } else if (c->kind == STV_TVAL_LIST && !key) {
        if (grow(c) != 0) {
            stv_tval_free(v);
            return mark_failed(c);
        }
    } else {
        stv_tval_free(v);
        return mark_failed(c); /* wrong container for the call: a caller bug, reported */
    }
    c->items[c->n++] = v;
    return 0;
}

/* A STR or NUM value owning text (freed here if the value can't be made). */
static stv_tval *text_value(stv_tval_kind kind, char *text)
{
    if (!text) return NULL;
    stv_tval *v = new_value(kind);
    if (!v) {
        free(text);
        return NULL;
    }
    v->text = text;
    return v;
}

static stv_tval *bool_value(int b)
{
    stv_tval *v = new_value(STV_TVAL_BOOL);
    if (v) v->b = b != 0;
    return v;
}

/* Both setters and pushers come down to attach(); key is NULL for lists. */
static int put_text(stv_tval *c, const char *key, stv_tval_kind kind, char *text)
{
    if (!c) {
        free(text);
        return -1;
    }
    return attach(c, key, text_value(kind, text));
}

static stv_tval *put_container(stv_tval *c, const char *key, stv_tval_kind kind)
{
    stv_tval *v = new_value(kind);
    return attach(c, key, v) == 0 ? v : NULL;
}

int stv_tval_set_str(stv_tval *obj, const char *key, const char *s)
{
    return put_text(obj, key, STV_TVAL_STR, dup_str(s ? s : ""));
}

int stv_tval_set_num(stv_tval *obj, const char *key, double x)
{
    return put_text(obj, key, STV_TVAL_NUM, format_double(x));
}

int stv_tval_set_fmt(stv_tval *obj, const char *key, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    char *text = vformat(fmt, ap);
    va_end(ap);
    return put_text(obj, key, STV_TVAL_NUM, text);
}

int stv_tval_set_bool(stv_tval *obj, const char *key, int b)
{
    return attach(obj, key, bool_value(b));
}

stv_tval *stv_tval_set_list(stv_tval *obj, const char *key)
{
    return put_container(obj, key, STV_TVAL_LIST);
}

stv_tval *stv_tval_set_object(stv_tval *obj, const char *key)
{
    return put_container(obj, key, STV_TVAL_OBJECT);
}

int stv_tval_list_push_str(stv_tval *list, const char *s)
{
    return put_text(list, NULL, STV_TVAL_STR, dup_str(s ? s : ""));
}

int stv_tval_list_push_num(stv_tval *list, double x)
{
    return put_text(list, NULL, STV_TVAL_NUM, format_double(x));
}

int stv_tval_list_push_fmt(stv_tval *list, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    char *text = vformat(fmt, ap);
    va_end(ap);
    return put_text(list, NULL, STV_TVAL_NUM, text);
}

int stv_tval_list_push_bool(stv_tval *list, int b)
{
    return attach(list, NULL, bool_value(b));
}

stv_tval *stv_tval_list_push_list(stv_tval *list)
{
    return put_container(list, NULL, STV_TVAL_LIST);
}

stv_tval *stv_tval_list_push_object(stv_tval *list)
{
    return put_container(list, NULL, STV_TVAL_OBJECT);
}

/* One cell as text: the caller's printf format, or the round-trip default. */
static char *format_cell(const char *fmt, double x)
{
    if (!fmt) return format_double(x);
    stv_buf b = {0};
    stv_buf_printf(&b, fmt, x);
    if (stv_buf_failed(&b) || !b.data) {
        stv_buf_free(&b);
        return NULL;
    }
    return b.data;
}

stv_tval *stv_tval_set_table(stv_tval *obj, const char *key, size_t nrows, size_t ncols,
                             const char *const *columns, const double *cells, const char *fmt)
{
    stv_tval *t = stv_tval_set_object(obj, key);
    stv_tval *cols = stv_tval_set_list(t, "columns");
    for (size_t j = 0; j < ncols; j++) stv_tval_list_push_str(cols, columns[j]);
    stv_tval *rows = stv_tval_set_list(t, "rows");
    for (size_t i = 0; rows && i < nrows; i++) {
        stv_tval *r = stv_tval_list_push_object(rows);
        stv_tval *rc = stv_tval_set_list(r, "cells");
        for (size_t j = 0; rc && j < ncols; j++) {
            double x = cells[i * ncols + j];
            put_text(rc, NULL, STV_TVAL_NUM, format_cell(fmt, x));
            put_text(r, columns[j], STV_TVAL_NUM, format_cell(fmt, x));
        }
    }
    return stv_tval_failed(t) ? NULL : t;
}

stv_tval_kind stv_tval_kind_of(const stv_tval *v)
{
    return v ? v->kind : 0;
}

const char *stv_tval_text(const stv_tval *v)
{
    return v && v->text ? v->text : "";
}

size_t stv_tval_count(const stv_tval *v)
{
    return v && (v->kind == STV_TVAL_LIST || v->kind == STV_TVAL_OBJECT) ? v->n : 0;
}

const stv_tval *stv_tval_at(const stv_tval *v, size_t i)
{
    return i < stv_tval_count(v) ? v->items[i] : NULL;
}

const char *stv_tval_key_at(const stv_tval *v, size_t i)
{
    return v && v->kind == STV_TVAL_OBJECT && i < v->n ? v->keys[i] : NULL;
}

const stv_tval *stv_tval_get(const stv_tval *obj, const char *name, size_t n)
{
    if (!obj || obj->kind != STV_TVAL_OBJECT) return NULL;
    for (size_t i = 0; i < obj->n; i++) {
        /* memcmp after the length test: name may hold NULs and is not terminated */
        if (strlen(obj->keys[i]) == n && memcmp(obj->keys[i], name, n) == 0) return obj->items[i];
    }
    return NULL;
}

int stv_tval_bool(const stv_tval *v)
{
    return v && v->kind == STV_TVAL_BOOL && v->b;
}
