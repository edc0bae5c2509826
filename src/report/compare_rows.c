/* compare_rows.c: the rows of `stv compare`: study-file keys that differ (from the config echo,
 * so every key the reader knows is compared), key results paired by id, changes ranked by
 * |Δ%|, and compare.json. */
#include "report/compare.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "report/report_tables.h"
#include "stv/results_json.h"

/* Relative changes below this are rounding, not a change of the design. */
#define SAME_REL 1e-12

static void set_delta(stv__cmp_row *r)
{
    r->delta = r->rel = NAN;
    const int nums = r->has[0] && r->has[1] && !isnan(r->v[0]) && !isnan(r->v[1]);
    if (nums) {
        r->delta = r->v[1] - r->v[0];
        r->rel = r->v[0] != 0 ? r->delta / fabs(r->v[0]) : r->delta == 0 ? 0 : INFINITY;
        if (isfinite(r->rel) && fabs(r->rel) < SAME_REL) r->delta = r->rel = 0;
        r->changed = r->delta != 0 || r->rel != 0;
    } else {
        r->changed = r->has[0] != r->has[1] || strcmp(r->text[0], r->text[1]) != 0;
    }
}

/* ---- Inputs: the config echo of both, key by key of the table ---------------------------- */

static void json_text(const cJSON *v, double *num, char *buf, size_t n)
{
    *num = NAN;
    if (cJSON_IsNumber(v)) {
        *num = v->valuedouble;
        stv__rpt_fmt_val(buf, n, v->valuedouble, 10);
    } else if (cJSON_IsString(v)) {
        snprintf(buf, n, "%s", v->valuestring);
    } else if (cJSON_IsBool(v)) {
        snprintf(buf, n, "%s", cJSON_IsTrue(v) ? "true" : "false");
    } else if (cJSON_IsArray(v)) {
        size_t len = 0;
        buf[0] = '\0';
        for (const cJSON *e = v->child; e && len + 1 < n; e = e->next) {
            char one[STV__RPT_NUM];
            double d;
            json_text(e, &d, one, sizeof one);
            len += (size_t)snprintf(buf + len, n - len, "%s%s", len ? ", " : "", one);
        }
    } else {
        snprintf(buf, n, "—");
    }
}

static int compare_inputs(const stv_config *cb, const stv_config *cp, stv__compare *c,
                          stv_error *err)
{
    cJSON *echo[2] = {stv_config_to_json(cb), stv_config_to_json(cp)};
    if (!echo[0] || !echo[1]) {
        cJSON_Delete(echo[0]);
        cJSON_Delete(echo[1]);
        return stv_error_set(err, STV_ERR_NOMEM, "out of memory comparing the study files");
    }
    c->ninputs = 0;
    for (size_t i = 0; i < stv_config_key_count() && c->ninputs < STV_CONFIG_MAX_KEYS; i++) {
        const stv_config_key *k = stv_config_key_at(i);
        char name[64];
        snprintf(name, sizeof name, "%s%s", k->name, k->flags & STV_CFG_IN_UNIT ? "_rad_s" : "");
        const cJSON *v[2];
        for (int s = 0; s < 2; s++)
            v[s] = cJSON_GetObjectItemCaseSensitive(
                cJSON_GetObjectItemCaseSensitive(echo[s], k->section), name);
        if (!v[0] && !v[1]) continue;
        if (v[0] && v[1] && cJSON_Compare(v[0], v[1], 1)) continue;
        stv__cmp_row *r = &c->inputs[c->ninputs++];
        memset(r, 0, sizeof *r);
        snprintf(r->id, sizeof r->id, "%s.%s", k->section, k->name);
        snprintf(r->group, sizeof r->group, "%s", k->section);
        snprintf(r->label, sizeof r->label, "[%s] %s", k->section, k->name);
        snprintf(r->unit, sizeof r->unit, "%s", k->unit);
        r->sig = 10;
        for (int s = 0; s < 2; s++) {
            r->has[s] = v[s] != NULL;
            if (v[s])
                json_text(v[s], &r->v[s], r->text[s], sizeof r->text[s]);
            else {
                r->v[s] = NAN;
                snprintf(r->text[s], sizeof r->text[s], "—");
            }
        }
        set_delta(r);
    }
    cJSON_Delete(echo[0]);
    cJSON_Delete(echo[1]);
    return 0;
}

/* ---- Key results: both lists merged by id ------------------------------------------------ */

static const stv__key_row *find(const stv__key_rows *k, const char *id)
{
    for (int i = 0; i < k->n; i++)
        if (!strcmp(k->row[i].id, id)) return &k->row[i];
    return NULL;
}

static void fill_side(stv__cmp_row *r, int s, const stv__key_row *k)
{
    r->has[s] = k != NULL;
    r->v[s] = k ? k->value : NAN;
    if (k) {
        stv__key_value_text(k, r->text[s], sizeof r->text[s]);
        /* The mode's kind beside its value: mode 1 may be bounce on one side, pitch on the other.
         */
        snprintf(r->note[s], sizeof r->note[s], "%.30s%s%s", k->tag ? k->tag : "",
                 k->tag && k->note[0] ? "; " : "", k->note);
    } else
        snprintf(r->text[s], sizeof r->text[s], "—");
}

/* A frequency of a file in the other [frequency] unit, in the base's (rad/s against Hz), so
 * the two can be subtracted; NULL for anything else. */
static const stv__key_row *in_unit_of(const stv__key_row *a, const stv__key_row *b,
                                      stv__key_row *tmp)
{
    const double two_pi = 6.283185307179586;
    double scale = 0;
    if (!strcmp(a->unit, "Hz") && !strcmp(b->unit, "rad/s")) scale = 1 / two_pi;
    if (!strcmp(a->unit, "rad/s") && !strcmp(b->unit, "Hz")) scale = two_pi;
    if (!scale) return NULL;
    *tmp = *b;
    tmp->value = b->value * scale;
    snprintf(tmp->unit, sizeof tmp->unit, "%s", a->unit);
    return tmp;
}

static void pair_row(stv__compare *c, const stv__key_row *a, const stv__key_row *b)
{
    if (c->nrows >= STV__CMP_MAX_ROWS) return;
    stv__key_row converted;
    if (a && b && in_unit_of(a, b, &converted)) b = &converted;
    const stv__key_row *any = a ? a : b;
    stv__cmp_row *r = &c->rows[c->nrows++];
    memset(r, 0, sizeof *r);
    snprintf(r->id, sizeof r->id, "%s", any->id);
    snprintf(r->group, sizeof r->group, "%s", any->group);
    snprintf(r->label, sizeof r->label, "%s", any->label);
    snprintf(r->unit, sizeof r->unit, "%s", any->unit);
    r->sig = any->sig;
    r->href = any->href;
    fill_side(r, 0, a);
    fill_side(r, 1, b);
    set_delta(r);
    /* Numbers in different units (one file in Hz, the other in rad/s) are not subtracted. */
    if (a && b && strcmp(a->unit, b->unit) != 0) r->delta = r->rel = NAN, r->changed = 1;
}

/* The base's rows in box order, each proposal-only row after the last row of its group (a
 * wheel-hop mode after the body modes), or at the end. */
static void compare_keys(const stv__key_rows *kb, const stv__key_rows *kp, stv__compare *c)
{
    c->nrows = 0;
    for (int i = 0; i < kb->n; i++) {
        pair_row(c, &kb->row[i], find(kp, kb->row[i].id));
        const int last_of_group =
            i + 1 == kb->n || strcmp(kb->row[i + 1].group, kb->row[i].group) != 0;
        if (!last_of_group) continue;
        for (int j = 0; j < kp->n; j++)
            if (!strcmp(kp->row[j].group, kb->row[i].group) && !find(kb, kp->row[j].id))
                pair_row(c, NULL, &kp->row[j]);
    }
    for (int j = 0; j < kp->n; j++) {
        int group_seen = 0;
        for (int i = 0; i < kb->n && !group_seen; i++)
            group_seen = !strcmp(kb->row[i].group, kp->row[j].group);
        if (!group_seen && !find(kb, kp->row[j].id)) pair_row(c, NULL, &kp->row[j]);
    }
}

/* ---- Ranking: the largest |Δ%| first; changes without one (words, one side only) after,
 * in their order; ties in their order, so the ranking is deterministic. ---------------- */

typedef struct rank_item {
    double key; /* |rel|; -1 for a change without a relative size */
    int index;
} rank_item;

static int by_size(const void *pa, const void *pb)
{
    const rank_item *a = pa, *b = pb;
    if (a->key != b->key) return a->key > b->key ? -1 : 1;
    return a->index - b->index;
}

/* Writes the ranked indices of the changed rows into order and their ranks into the rows. */
static int rank_rows(stv__cmp_row *rows, int n, int *order)
{
    rank_item
        item[STV__CMP_MAX_ROWS > STV_CONFIG_MAX_KEYS ? STV__CMP_MAX_ROWS : STV_CONFIG_MAX_KEYS];
    int m = 0;
    for (int i = 0; i < n; i++)
        if (rows[i].changed)
            item[m++] = (rank_item){isnan(rows[i].rel) ? -1 : fabs(rows[i].rel), i};
    qsort(item, (size_t)m, sizeof item[0], by_size);
    for (int i = 0; i < m; i++) {
        if (order) order[i] = item[i].index;
        rows[item[i].index].rank = i + 1;
    }
    return m;
}

int stv__compare_build(const stv_config *base, const stv_config *proposal, const stv__key_rows *kb,
                       const stv__key_rows *kp, stv__compare *c, stv_error *err)
{
    int rc = compare_inputs(base, proposal, c, err);
    if (rc) return rc;
    /* Inputs are listed ranked: reorder them by their ranks. */
    int order[STV_CONFIG_MAX_KEYS];
    const int m = rank_rows(c->inputs, c->ninputs, order);
    stv__cmp_row *sorted = malloc(sizeof *sorted * (size_t)(c->ninputs ? c->ninputs : 1));
    if (!sorted) return stv_error_set(err, STV_ERR_NOMEM, "out of memory comparing inputs");
    for (int i = 0; i < m; i++) sorted[i] = c->inputs[order[i]];
    memcpy(c->inputs, sorted, sizeof *sorted * (size_t)m);
    free(sorted);
    compare_keys(kb, kp, c);
    c->nchanged = rank_rows(c->rows, c->nrows, c->order);
    return 0;
}

/* ---- Text and JSON ----------------------------------------------------------------------- */

void stv__cmp_delta_text(const stv__cmp_row *r, char *buf, size_t n)
{
    if (isnan(r->delta)) {
        /* A key one side lacks: "—" there, and no change to show. */
        snprintf(buf, n, "%s", r->changed && r->has[0] == r->has[1] ? "changed" : "—");
        return;
    }
    char v[STV__RPT_NUM];
    if (r->sig >= 10) /* a given value (an input): no zeros nobody stated */
        stv__rpt_fmt_val(v, sizeof v, r->delta, 6);
    else
        stv__rpt_fmt_num(v, sizeof v, r->delta, r->sig > 4 ? 4 : r->sig);
    snprintf(buf, n, "%s%s%s%s", r->delta > 0 ? "+" : "", v, r->unit[0] ? " " : "", r->unit);
    if (r->delta == 0) snprintf(buf, n, "0");
}

void stv__cmp_rel_text(const stv__cmp_row *r, char *buf, size_t n)
{
    if (isinf(r->rel))
        snprintf(buf, n, "from 0");
    else
        stv__rpt_fmt_pct(buf, n, r->rel); /* "—" for NaN */
}

static cJSON *num_or_null(double x)
{
    return isfinite(x) ? cJSON_CreateNumber(x) : cJSON_CreateNull();
}

static cJSON *side_value(const stv__cmp_row *r, int s)
{
    if (!r->has[s]) return cJSON_CreateNull();
    return isnan(r->v[s]) ? cJSON_CreateString(r->text[s]) : num_or_null(r->v[s]);
}

static cJSON *row_json(const stv__cmp_row *r, int with_label)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "key", r->id);
    if (with_label) {
        cJSON_AddStringToObject(o, "group", r->group);
        cJSON_AddStringToObject(o, "label", r->label);
    }
    cJSON_AddStringToObject(o, "unit", r->unit);
    cJSON_AddItemToObject(o, "base", side_value(r, 0));
    cJSON_AddItemToObject(o, "proposal", side_value(r, 1));
    if (with_label && (r->note[0][0] || r->note[1][0])) { /* the mode's kind, "RMS 12 of 40 mm" */
        cJSON_AddStringToObject(o, "base_note", r->note[0]);
        cJSON_AddStringToObject(o, "proposal_note", r->note[1]);
    }
    cJSON_AddItemToObject(o, "delta", num_or_null(r->delta));
    cJSON_AddItemToObject(o, "relative", num_or_null(r->rel));
    cJSON_AddBoolToObject(o, "changed", r->changed);
    cJSON_AddItemToObject(o, "rank", r->rank ? cJSON_CreateNumber(r->rank) : cJSON_CreateNull());
    return o;
}

int stv__compare_json(const stv__compare *c, const stv__cmp_side side[2], stv_buf *out,
                      stv_error *err)
{
    cJSON *root = cJSON_CreateObject();
    cJSON_AddStringToObject(root, "software", "stv " STV_VERSION);
    static const char *const names[2] = {"base", "proposal"};
    for (int s = 0; s < 2; s++) {
        cJSON *o = cJSON_AddObjectToObject(root, names[s]);
        cJSON_AddStringToObject(o, "source", side[s].source ? side[s].source : "");
        cJSON_AddStringToObject(o, "vehicle", side[s].vehicle ? side[s].vehicle : "");
        cJSON_AddStringToObject(o, "config_digest", side[s].digest ? side[s].digest : "");
    }
    cJSON *in = cJSON_AddArrayToObject(root, "inputs");
    for (int i = 0; i < c->ninputs; i++) cJSON_AddItemToArray(in, row_json(&c->inputs[i], 0));
    cJSON *res = cJSON_AddArrayToObject(root, "results");
    for (int i = 0; i < c->nrows; i++) cJSON_AddItemToArray(res, row_json(&c->rows[i], 1));
    char *text = cJSON_Print(root);
    cJSON_Delete(root);
    if (!text) return stv_error_set(err, STV_ERR_NOMEM, "out of memory for compare.json");
    stv_buf_reset(out);
    stv_buf_adds(out, text);
    stv_buf_addc(out, '\n');
    cJSON_free(text);
    return stv_buf_failed(out) ? stv_error_set(err, STV_ERR_NOMEM, "out of memory") : 0;
}
