/* drift.c: flattens two results.json trees to path -> number and reports what moved. */
#include "report/drift.h"

#include <cjson/cJSON.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct leaf {
    char path[160];
    double value; /* NaN for null (cJSON writes non-finite numbers as null) */
} leaf;

typedef struct leaves {
    leaf *v;
    size_t n, cap;
    int failed;    /* out of memory */
    int truncated; /* a key path longer than leaf.path: pairing would be wrong */
} leaves;

static void push(leaves *L, const char *path, double value)
{
    if (L->failed) return;
    if (L->n == L->cap) {
        size_t cap = L->cap ? 2 * L->cap : 1024;
        leaf *v = realloc(L->v, cap * sizeof *v);
        if (!v) {
            L->failed = 1;
            return;
        }
        L->v = v;
        L->cap = cap;
    }
    if (snprintf(L->v[L->n].path, sizeof L->v[L->n].path, "%s", path) >=
        (int)sizeof L->v[L->n].path)
        L->truncated = 1;
    L->v[L->n++].value = value;
}

/* Numbers and nulls only: strings (software version, digests) are not results. */
static void flatten(const cJSON *j, const char *path, leaves *L)
{
    char sub[160];
    if (cJSON_IsNumber(j))
        push(L, path, j->valuedouble);
    else if (cJSON_IsNull(j))
        push(L, path, NAN);
    else if (cJSON_IsBool(j))
        push(L, path, cJSON_IsTrue(j) ? 1 : 0);
    else if (cJSON_IsArray(j)) {
        int i = 0;
        for (const cJSON *c = j->child; c; c = c->next, i++) {
            if (snprintf(sub, sizeof sub, "%s[%d]", path, i) >= (int)sizeof sub) L->truncated = 1;
            flatten(c, sub, L);
        }
    } else if (cJSON_IsObject(j)) {
        for (const cJSON *c = j->child; c; c = c->next) {
            if (snprintf(sub, sizeof sub, "%s%s%s", path, *path ? "." : "", c->string) >=
                (int)sizeof sub)
                L->truncated = 1;
            flatten(c, sub, L);
        }
    }
}

static int by_path(const void *a, const void *b)
{
    return strcmp(((const leaf *)a)->path, ((const leaf *)b)->path);
}

int stv_drift_load(stv_drift *d, const char *path, double tolerance, stv_error *err)
{
    memset(d, 0, sizeof *d);
    d->baseline_path = path;
    d->tolerance = tolerance;
    FILE *f = fopen(path, "rb");
    if (!f)
        return stv_error_set(err, STV_ERR_INPUT, "%s: cannot open baseline: %s", path,
                             strerror(errno));
    stv_buf b = {0};
    char chunk[65536];
    size_t n;
    while ((n = fread(chunk, 1, sizeof chunk, f)) > 0) stv_buf_add(&b, chunk, n);
    int rerr = ferror(f);
    fclose(f);
    if (rerr || stv_buf_failed(&b)) {
        stv_buf_free(&b);
        return stv_error_set(err, STV_ERR_INPUT, "%s: cannot read baseline", path);
    }
    d->baseline_json = b.data ? cJSON_ParseWithLength(b.data, b.len) : NULL;
    stv_buf_free(&b);
    if (!d->baseline_json)
        return stv_error_set(err, STV_ERR_INPUT,
                             "%s: baseline is not a results.json (invalid JSON)", path);
    return 0;
}

static int add_row(stv_drift *d, const char *key, double b, double c, size_t *cap, int one_sided)
{
    if ((size_t)d->nrows == *cap) {
        size_t ncap = *cap ? 2 * *cap : 64;
        stv_drift_row *r = realloc(d->rows, ncap * sizeof *r);
        if (!r) return -1;
        d->rows = r;
        *cap = ncap;
    }
    stv_drift_row *r = &d->rows[d->nrows++];
    snprintf(r->key, sizeof r->key, "%s", key);
    r->baseline = b;
    r->current = c;
    if (isnan(b) && isnan(c))
        r->deviation = 0;
    else if (isnan(b) || isnan(c))
        r->deviation = INFINITY;
    else
        r->deviation = fabs(c - b) / fmax(fmax(fabs(b), fabs(c)), 1e-12);
    if (one_sided) r->deviation = INFINITY;
    r->beyond = !(r->deviation <= d->tolerance);
    d->beyond += r->beyond;
    return 0;
}

int stv_drift_compare(stv_drift *d, const char *current_json, stv_error *err)
{
    cJSON *cur = cJSON_Parse(current_json);
    if (!cur) return stv_error_set(err, STV_ERR_NOMEM, "cannot re-read our own results.json");
    leaves B = {0}, C = {0};
    flatten(d->baseline_json, "", &B);
    flatten(cur, "", &C);
    cJSON_Delete(cur);
    int rc = 0;
    if (B.failed || C.failed) {
        rc = stv_error_set(err, STV_ERR_NOMEM, "out of memory comparing with the baseline");
        goto out;
    }
    if (B.truncated || C.truncated) {
        rc = stv_error_set(err, STV_ERR_INPUT, "%s: a key path is longer than %zu bytes",
                           d->baseline_path, sizeof B.v[0].path - 1);
        goto out;
    }
    qsort(B.v, B.n, sizeof *B.v, by_path);
    qsort(C.v, C.n, sizeof *C.v, by_path);
    size_t i = 0, j = 0, cap = 0;
    while (i < B.n || j < C.n) {
        int c = i == B.n ? 1 : j == C.n ? -1 : strcmp(B.v[i].path, C.v[j].path);
        int bad;
        if (c == 0) {
            d->compared++;
            double b = B.v[i].value, x = C.v[j].value;
            int same = b == x || (isnan(b) && isnan(x));
            bad = same ? 0 : add_row(d, B.v[i].path, b, x, &cap, 0);
            i++, j++;
        } else if (c < 0) {
            d->missing++;
            bad = add_row(d, B.v[i].path, B.v[i].value, NAN, &cap, 1);
            i++;
        } else {
            d->missing++;
            bad = add_row(d, C.v[j].path, NAN, C.v[j].value, &cap, 1);
            j++;
        }
        if (bad) {
            rc = stv_error_set(err, STV_ERR_NOMEM, "out of memory comparing with the baseline");
            break;
        }
    }
out:
    free(B.v);
    free(C.v);
    return rc;
}

void stv_drift_free(stv_drift *d)
{
    if (!d) return;
    cJSON_Delete(d->baseline_json);
    free(d->rows);
    d->baseline_json = NULL;
    d->rows = NULL;
    d->nrows = 0;
}
