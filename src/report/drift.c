/* drift.c: a run's results.json against a baseline one: inputs first, then every number. */
#include "report/drift.h"

#include <cjson/cJSON.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "stv/digest.h"

/* ---- Reading the baseline ------------------------------------------------- */

/* Reads a regular file of at most STV_DRIFT_MAX_BYTES into b. O_NONBLOCK so
 * that opening a FIFO does not wait for a writer; it is then refused by type. */
static int read_bounded(const char *path, stv_buf *b, stv_error *err)
{
    int fd = open(path, O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
    if (fd < 0)
        return stv_error_set(err, STV_ERR_INPUT, "%s: cannot open baseline: %s", path,
                             strerror(errno));
    struct stat st;
    int rc = 0;
    if (fstat(fd, &st) != 0)
        rc = stv_error_set(err, STV_ERR_INPUT, "%s: cannot read baseline: %s", path,
                           strerror(errno));
    else if (S_ISDIR(st.st_mode))
        rc = stv_error_set(err, STV_ERR_INPUT,
                           "%s: baseline is a folder; name its results.json (e.g. %s/results.json)",
                           path, path);
    else if (!S_ISREG(st.st_mode))
        rc = stv_error_set(err, STV_ERR_INPUT,
                           "%s: baseline is not a regular file (a device, FIFO or socket)", path);
    else if ((unsigned long long)st.st_size > STV_DRIFT_MAX_BYTES)
        rc = stv_error_set(err, STV_ERR_INPUT,
                           "%s: baseline is %lld bytes, more than the %u MiB a results.json "
                           "can be",
                           path, (long long)st.st_size, STV_DRIFT_MAX_BYTES >> 20);
    char chunk[65536];
    /* The size can grow while we read: the cap holds whatever fstat said. */
    while (!rc) {
        ssize_t n = read(fd, chunk, sizeof chunk);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0)
            rc = stv_error_set(err, STV_ERR_INPUT, "%s: cannot read baseline: %s", path,
                               strerror(errno));
        if (n <= 0) break;
        stv_buf_add(b, chunk, (size_t)n);
        if (stv_buf_failed(b))
            rc = stv_error_set(err, STV_ERR_NOMEM, "%s: out of memory reading the baseline", path);
        else if (b->len > STV_DRIFT_MAX_BYTES)
            rc = stv_error_set(err, STV_ERR_INPUT, "%s: baseline is more than %u MiB", path,
                               STV_DRIFT_MAX_BYTES >> 20);
    }
    close(fd);
    return rc;
}

/* An upper bound on the JSON values in text, counted before cJSON allocates
 * one node (about 64 bytes) for each: every value but the first follows one
 * of , [ { outside a string. */
static size_t count_values(const char *s, size_t n)
{
    size_t values = 1;
    int in_string = 0;
    for (size_t i = 0; i < n; i++) {
        char ch = s[i];
        if (in_string) {
            if (ch == '\\')
                i++;
            else if (ch == '"')
                in_string = 0;
        } else if (ch == '"')
            in_string = 1;
        else if (ch == ',' || ch == '[' || ch == '{')
            values++;
    }
    return values;
}

static int is_hex_digest(const char *s)
{
    size_t n = strspn(s, "0123456789abcdef");
    return n == STV_SHA256_HEX_SIZE - 1 && s[n] == '\0';
}

static int validate(stv_drift *d, const char *path, const stv_buf *b, stv_error *err)
{
    const char *nul = b->len ? memchr(b->data, '\0', b->len) : NULL;
    if (nul)
        return stv_error_set(err, STV_ERR_INPUT,
                             "%s: baseline has a NUL byte at offset %zu: not a results.json", path,
                             (size_t)(nul - b->data));
    size_t values = b->len ? count_values(b->data, b->len) : 0;
    if (values > STV_DRIFT_MAX_VALUES)
        return stv_error_set(err, STV_ERR_INPUT,
                             "%s: baseline has more than %d values, far more than a results.json",
                             path, STV_DRIFT_MAX_VALUES);
    const char *end = NULL;
    cJSON *j = b->len ? cJSON_ParseWithLengthOpts(b->data, b->len, &end, 0) : NULL;
    if (j && end) end += strspn(end, " \t\r\n");
    if (!j || (end && end != b->data + b->len)) {
        cJSON_Delete(j);
        return stv_error_set(err, STV_ERR_INPUT,
                             "%s: baseline is not a results.json (invalid JSON%s)", path,
                             j ? ": text after the value" : "");
    }
    d->baseline_json = j;
    const cJSON *sw = cJSON_GetObjectItemCaseSensitive(j, "software");
    const cJSON *dg = cJSON_GetObjectItemCaseSensitive(j, "config_digest");
    if (!cJSON_IsObject(j) || !cJSON_IsString(sw) || strncmp(sw->valuestring, "stv ", 4) != 0 ||
        !cJSON_IsString(dg) || !is_hex_digest(dg->valuestring))
        return stv_error_set(err, STV_ERR_INPUT,
                             "%s: baseline is not a stv results.json (it needs \"software\": "
                             "\"stv ...\" and a \"config_digest\")",
                             path);
    snprintf(d->baseline_software, sizeof d->baseline_software, "%s", sw->valuestring);
    snprintf(d->baseline_digest, sizeof d->baseline_digest, "%s", dg->valuestring);
    return 0;
}

int stv_drift_load(stv_drift *d, const char *path, const stv_config *cfg, stv_error *err)
{
    memset(d, 0, sizeof *d);
    d->baseline_path = path;
    d->tolerance = cfg->report.drift_tolerance;
    memcpy(d->floors, cfg->report.drift_abs, sizeof d->floors);
    stv_buf b = {0};
    int rc = read_bounded(path, &b, err);
    if (!rc) rc = validate(d, path, &b, err);
    stv_buf_free(&b);
    if (rc) stv_drift_free(d);
    return rc;
}

/* ---- Comparing ------------------------------------------------------------ */

/* The objects enclosing the key being compared, innermost first, so a key
 * can take its unit from a "unit" member above it. */
typedef struct frame {
    const cJSON *b, *c;
    const struct frame *up;
} frame;

typedef struct walker {
    stv_drift *d;
    const cJSON *root; /* the current results.json */
    size_t cap;
    char path[STV_DRIFT_PATH];
    size_t len;
    int rc;
    stv_error *err;
    char last_norm[STV_DRIFT_PATH]; /* the rule of the last key, which its siblings share */
    const char *last_rule;
} walker;

static const char *rule_of(walker *w)
{
    char norm[STV_DRIFT_PATH];
    stv_drift_key_norm(w->path, norm);
    if (strcmp(norm, w->last_norm) != 0) {
        memcpy(w->last_norm, norm, sizeof norm);
        w->last_rule = stv_drift_norm_unit(norm);
    }
    return w->last_rule;
}

static int is_num(const cJSON *j)
{
    return j && (cJSON_IsNumber(j) || cJSON_IsNull(j) || cJSON_IsBool(j));
}

/* cJSON writes non-finite numbers as null: null reads back as NaN. */
static double num_of(const cJSON *j)
{
    if (!is_num(j)) return NAN;
    if (cJSON_IsNull(j)) return NAN;
    if (cJSON_IsBool(j)) return cJSON_IsTrue(j) ? 1 : 0;
    return j->valuedouble;
}

static const char *enclosing_unit(const frame *f)
{
    for (; f; f = f->up)
        for (int side = 0; side < 2; side++) {
            const cJSON *u = cJSON_GetObjectItemCaseSensitive(side ? f->b : f->c, "unit");
            if (cJSON_IsString(u)) return u->valuestring;
        }
    return "?";
}

/* The unit and floor of the key at w->path. A derivative ∂R/∂x_p (theta)
 * moves R by θ·x_p over a 100 % change of x_p: its floor is R's over |x_p|. */
static const char *unit_and_floor(walker *w, const frame *f, double *floor)
{
    const char *rule = rule_of(w);
    *floor = 0;
    if (!rule) return "?";
    if (!strcmp(rule, "diagnostic")) return rule;
    const char *unit =
        stv_drift_unit_floor(rule[0] == '@' ? enclosing_unit(f) : rule, w->d->floors, floor);
    if (!unit) return "?";
    if (!strcmp(rule, "@theta")) {
        const char *p = strrchr(w->path, '.') + 1; /* the rule matched "*.theta.*" */
        const cJSON *par = cJSON_GetObjectItemCaseSensitive(w->root, "sensitivities");
        par = cJSON_GetObjectItemCaseSensitive(par, "parameters");
        double x = num_of(
            cJSON_GetObjectItemCaseSensitive(cJSON_GetObjectItemCaseSensitive(par, p), "value"));
        if (isfinite(x) && x != 0) *floor /= fabs(x);
    }
    return unit;
}

static int add_row(walker *w, const stv_drift_row *r)
{
    stv_drift *d = w->d;
    if ((size_t)d->nrows == w->cap) {
        size_t ncap = w->cap ? 2 * w->cap : 256;
        stv_drift_row *v = realloc(d->rows, ncap * sizeof *v);
        if (!v) return -1;
        d->rows = v;
        w->cap = ncap;
    }
    char *key = strdup(w->path);
    if (!key) return -1;
    d->rows[d->nrows] = *r;
    d->rows[d->nrows++].key = key;
    return 0;
}

static void leaf(walker *w, const cJSON *b, const cJSON *c, const frame *f)
{
    const char *rule = rule_of(w);
    if (rule && !strcmp(rule, "input")) return; /* compared as inputs */
    stv_drift *d = w->d;
    stv_drift_row r = {.baseline = num_of(b), .current = num_of(c)};
    r.unit = unit_and_floor(w, f, &r.floor);
    int diagnostic = !strcmp(r.unit, "diagnostic");
    double x = r.baseline, y = r.current;
    r.limit = fmax(d->tolerance * fmax(fabs(x), fabs(y)), r.floor);
    if (!strcmp(r.unit, "flag")) r.limit = 0;
    if (b && c) {
        d->compared++;
        r.deviation = isnan(x) && isnan(y) ? 0 : isnan(x) || isnan(y) ? INFINITY : fabs(y - x);
        int same = x == y || (isnan(x) && isnan(y));
        r.verdict = same                    ? STV_DRIFT_SAME
                    : diagnostic            ? STV_DRIFT_DIAGNOSTIC
                    : r.deviation > r.limit ? STV_DRIFT_BEYOND
                                            : STV_DRIFT_WITHIN;
    } else {
        r.deviation = INFINITY;
        r.verdict = diagnostic ? STV_DRIFT_DIAGNOSTIC
                    : b        ? STV_DRIFT_ONLY_BASELINE
                               : STV_DRIFT_ONLY_CURRENT;
        if (!diagnostic) d->missing++;
    }
    d->moved += r.verdict != STV_DRIFT_SAME;
    d->beyond += r.verdict == STV_DRIFT_BEYOND || r.verdict == STV_DRIFT_ONLY_BASELINE ||
                 r.verdict == STV_DRIFT_ONLY_CURRENT;
    if (add_row(w, &r))
        w->rc = stv_error_set(w->err, STV_ERR_NOMEM, "out of memory comparing with the baseline");
}

/* Appends ".name" or "[i]" to the path; 0 when it would not fit. */
static int push(walker *w, const char *name, int index)
{
    size_t room = sizeof w->path - w->len;
    int n = name ? snprintf(w->path + w->len, room, "%s%s", w->len ? "." : "", name)
                 : snprintf(w->path + w->len, room, "[%d]", index);
    if (n < 0 || (size_t)n >= room) {
        w->path[w->len] = '\0';
        w->rc = stv_error_set(w->err, STV_ERR_INPUT, "%s: a key path is longer than %zu bytes",
                              w->d->baseline_path, sizeof w->path - 1);
        return 0;
    }
    w->len += (size_t)n;
    return 1;
}

static void walk(walker *w, const cJSON *b, const cJSON *c, const frame *up);

static void walk_child(walker *w, const char *name, int index, const cJSON *b, const cJSON *c,
                       const frame *f)
{
    size_t len = w->len;
    if (w->rc || !push(w, name, index)) return;
    walk(w, b, c, f);
    w->len = len;
    w->path[len] = '\0';
}

static int is_container(const cJSON *j)
{
    return j && (cJSON_IsObject(j) || cJSON_IsArray(j));
}

/* Pairs objects by key and arrays by index; a side that lacks a key is NULL
 * there, so every key of either side is listed once, in document order. */
static void walk(walker *w, const cJSON *b, const cJSON *c, const frame *up)
{
    int bc = is_container(b), cc = is_container(c);
    /* Different kinds on the two sides: each side on its own. */
    if ((bc && c && (!cc || cJSON_IsArray(b) != cJSON_IsArray(c))) || (cc && b && !bc)) {
        walk(w, b, NULL, up);
        walk(w, NULL, c, up);
        return;
    }
    if (!bc && !cc) {
        const cJSON *bn = is_num(b) ? b : NULL, *cn = is_num(c) ? c : NULL;
        if (bn || cn) leaf(w, bn, cn, up);
        return;
    }
    int arr = cJSON_IsArray(bc ? b : c);
    frame f = {bc && !arr ? b : NULL, cc && !arr ? c : NULL, up};
    /* hint: the baseline's next element, so that arrays and objects in the
     * same order pair up without a search. */
    const cJSON *hint = bc ? b->child : NULL;
    int i = 0, nc = 0;
    for (const cJSON *x = cc ? c->child : NULL; x && !w->rc; x = x->next, i++, nc++) {
        const cJSON *y = hint;
        if (!arr && bc && !(hint && hint->string && !strcmp(hint->string, x->string)))
            y = cJSON_GetObjectItemCaseSensitive(b, x->string);
        hint = y ? y->next : NULL;
        walk_child(w, arr ? NULL : x->string, i, y, x, &f);
    }
    i = 0;
    for (const cJSON *y = bc ? b->child : NULL; y && !w->rc; y = y->next, i++) {
        int only = arr ? i >= nc : !cc || !cJSON_GetObjectItemCaseSensitive(c, y->string);
        if (only) walk_child(w, arr ? NULL : y->string, i, y, NULL, &f);
    }
}

/* ---- Inputs --------------------------------------------------------------- */

static int add_input(stv_drift *d, size_t *cap, const char *key, const cJSON *b, const cJSON *c)
{
    if ((size_t)d->ninputs == *cap) {
        size_t ncap = *cap ? 2 * *cap : 16;
        stv_drift_input *v = realloc(d->inputs, ncap * sizeof *v);
        if (!v) return -1;
        d->inputs = v;
        *cap = ncap;
    }
    stv_drift_input *in = &d->inputs[d->ninputs];
    in->key = strdup(key);
    in->baseline = b ? cJSON_PrintUnformatted(b) : strdup("(absent)");
    in->current = c ? cJSON_PrintUnformatted(c) : strdup("(absent)");
    d->ninputs++;
    return in->key && in->baseline && in->current ? 0 : -1;
}

static int add_key(stv_drift *d, size_t *cap, const cJSON *sec, const cJSON *k, const cJSON *b,
                   const cJSON *c)
{
    char key[STV_DRIFT_PATH];
    snprintf(key, sizeof key, "%s.%s", sec->string, k->string);
    return add_input(d, cap, key, b, c);
}

/* The config echo, section by section: every key whose value differs or
 * that one side lacks. */
static int compare_inputs(stv_drift *d, const cJSON *b, const cJSON *c)
{
    size_t cap = 0;
    if (!cJSON_IsObject(b)) b = NULL;
    if (!cJSON_IsObject(c)) c = NULL;
    for (const cJSON *sec = c ? c->child : NULL; sec; sec = sec->next) {
        const cJSON *bsec = cJSON_GetObjectItemCaseSensitive(b, sec->string);
        if (!cJSON_IsObject(sec)) continue;
        if (!cJSON_IsObject(bsec)) bsec = NULL;
        for (const cJSON *k = sec->child; k; k = k->next) {
            const cJSON *o = cJSON_GetObjectItemCaseSensitive(bsec, k->string);
            if ((!o || !cJSON_Compare(o, k, 1)) && add_key(d, &cap, sec, k, o, k)) return -1;
        }
        for (const cJSON *k = bsec ? bsec->child : NULL; k; k = k->next)
            if (!cJSON_GetObjectItemCaseSensitive(sec, k->string) &&
                add_key(d, &cap, sec, k, k, NULL))
                return -1;
    }
    for (const cJSON *sec = b ? b->child : NULL; sec; sec = sec->next)
        if (cJSON_IsObject(sec) &&
            !cJSON_IsObject(cJSON_GetObjectItemCaseSensitive(c, sec->string)))
            for (const cJSON *k = sec->child; k; k = k->next)
                if (add_key(d, &cap, sec, k, k, NULL)) return -1;
    return 0;
}

int stv_drift_compare(stv_drift *d, const char *current_json, stv_error *err)
{
    cJSON *cur = cJSON_Parse(current_json);
    if (!cur) return stv_error_set(err, STV_ERR_NOMEM, "cannot re-read our own results.json");
    const cJSON *b = d->baseline_json;
    const cJSON *dg = cJSON_GetObjectItemCaseSensitive(cur, "config_digest");
    d->digest_changed = !cJSON_IsString(dg) || strcmp(dg->valuestring, d->baseline_digest) != 0;
    walker w = {.d = d, .root = cur, .err = err, .last_norm = "\001"};
    if (compare_inputs(d, cJSON_GetObjectItemCaseSensitive(b, "config"),
                       cJSON_GetObjectItemCaseSensitive(cur, "config")))
        w.rc = stv_error_set(err, STV_ERR_NOMEM, "out of memory comparing with the baseline");
    if (!w.rc) walk(&w, b, cur, NULL);
    cJSON_Delete(cur);
    return w.rc;
}

/* ---- drift.json ----------------------------------------------------------- */

const char *stv_drift_verdict_name(stv_drift_verdict v)
{
    static const char *names[] = {"same",       "within",           "drift",
                                  "diagnostic", "only in baseline", "only in current"};
    return (unsigned)v < sizeof names / sizeof names[0] ? names[v] : "?";
}

/* drift.json is written as text, not built as a cJSON tree: a baseline of
 * many values would otherwise cost a dozen nodes per key. */
static void json_str(stv_buf *out, const char *s)
{
    stv_buf_addc(out, '"');
    for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
        if (*p == '"' || *p == '\\')
            stv_buf_printf(out, "\\%c", *p);
        else if (*p < 0x20)
            stv_buf_printf(out, "\\u%04x", *p);
        else
            stv_buf_addc(out, (char)*p);
    }
    stv_buf_addc(out, '"');
}

static void json_num(stv_buf *out, double x)
{
    if (!isfinite(x)) {
        stv_buf_adds(out, "null"); /* as results.json writes non-finite numbers */
        return;
    }
    /* 15 digits, or 17 when 15 do not read back (stv_format_double) */
    stv_buf_add_double(out, x);
}

int stv_drift_json(const stv_drift *d, stv_buf *out, stv_error *err)
{
    stv_buf_adds(out, "{\n\t\"software\": \"stv " STV_VERSION "\",\n\t\"baseline\": ");
    json_str(out, d->baseline_path ? d->baseline_path : "");
    stv_buf_adds(out, ",\n\t\"baseline_software\": ");
    json_str(out, d->baseline_software);
    stv_buf_adds(out, ",\n\t\"baseline_config_digest\": ");
    json_str(out, d->baseline_digest);
    stv_buf_printf(out, ",\n\t\"inputs_changed\": %s,\n\t\"changed_inputs\": [",
                   d->digest_changed ? "true" : "false");
    for (int i = 0; i < d->ninputs; i++) {
        stv_buf_adds(out, i ? ", {\"key\": " : "{\"key\": ");
        json_str(out, d->inputs[i].key);
        stv_buf_adds(out, ", \"baseline\": ");
        json_str(out, d->inputs[i].baseline);
        stv_buf_adds(out, ", \"current\": ");
        json_str(out, d->inputs[i].current);
        stv_buf_addc(out, '}');
    }
    stv_buf_adds(out, "],\n\t\"tolerance\": ");
    json_num(out, d->tolerance);
    stv_buf_printf(out,
                   ",\n\t\"drift\": %s,\n\t\"compared\": %d,\n\t\"moved\": %d,\n\t\"beyond\": %d,"
                   "\n\t\"missing\": %d,\n\t\"keys\": [",
                   d->beyond ? "true" : "false", d->compared, d->moved, d->beyond, d->missing);
    for (int i = 0; i < d->nrows; i++) {
        const stv_drift_row *r = &d->rows[i];
        stv_buf_adds(out, i ? ",\n\t\t{\"key\": " : "\n\t\t{\"key\": ");
        json_str(out, r->key);
        stv_buf_adds(out, ", \"unit\": ");
        json_str(out, r->unit);
        const double v[5] = {r->baseline, r->current, r->deviation, r->floor, r->limit};
        static const char *names[5] = {"baseline", "current", "deviation", "floor", "limit"};
        for (int k = 0; k < 5; k++) {
            stv_buf_printf(out, ", \"%s\": ", names[k]);
            json_num(out, v[k]);
        }
        stv_buf_adds(out, ", \"verdict\": ");
        json_str(out, stv_drift_verdict_name(r->verdict));
        stv_buf_addc(out, '}');
    }
    stv_buf_adds(out, "]\n}\n");
    return stv_buf_failed(out) ? stv_error_set(err, STV_ERR_NOMEM, "out of memory for drift.json")
                               : 0;
}

void stv_drift_free(stv_drift *d)
{
    if (!d) return;
    cJSON_Delete(d->baseline_json);
    for (int i = 0; i < d->nrows; i++) free(d->rows[i].key);
    for (int i = 0; i < d->ninputs; i++) {
        free(d->inputs[i].key);
        cJSON_free(d->inputs[i].baseline);
        cJSON_free(d->inputs[i].current);
    }
    free(d->rows);
    free(d->inputs);
    d->baseline_json = NULL;
    d->rows = NULL;
    d->inputs = NULL;
    d->nrows = d->ninputs = 0;
}
