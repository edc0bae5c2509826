/* test_report_claims.c: each ranking sentence of the report's conclusions, rebuilt from
 * results.json alone and checked against what the page says (thesis case and MT-07). */
#include <cjson/cJSON.h>

#include "check.h"
#include "stv/report_html.h"
#include "stv/results_json.h"
#include "stv/study.h"
#include "stv/thesis_check.h"

static const char *const short_names[][2] = {
    {"m", "mass"},           {"I", "pitch_inertia"},    {"a", "cg_to_front"},
    {"b", "cg_to_rear"},     {"kF", "front_stiffness"}, {"kR", "rear_stiffness"},
    {"cF", "front_damping"}, {"cR", "rear_damping"},
};
#define NPAR 8

static int param_of(const char *name, size_t len)
{
    for (int p = 0; p < NPAR; p++)
        if (strlen(short_names[p][0]) == len && !strncmp(short_names[p][0], name, len)) return p;
    return -1;
}

/* A number as the page prints it: "0.640", "2.35×10⁻⁷". */
static double parse_shown(const char *s, const char **end)
{
    char *e;
    double v = strtod(s, &e);
    static const char *const sup[10] = {"⁰", "¹", "²", "³", "⁴", "⁵", "⁶", "⁷", "⁸", "⁹"};
    if (!strncmp(e, "×10", strlen("×10"))) {
        e += strlen("×10");
        int sign = 1, x = 0;
        if (!strncmp(e, "⁻", strlen("⁻"))) {
            sign = -1;
            e += strlen("⁻");
        }
        for (int more = 1; more;) {
            more = 0;
            for (int d = 0; d < 10; d++)
                if (!strncmp(e, sup[d], strlen(sup[d]))) {
                    x = 10 * x + d;
                    e += strlen(sup[d]);
                    more = 1;
                }
        }
        v *= pow(10, sign * x);
    }
    *end = e;
    return v;
}

/* Rounded to 3 significant digits, the precision the sentences show. */
static double round3(double x)
{
    char b[32];
    snprintf(b, sizeof b, "%.2e", x);
    return strtod(b, NULL);
}

/* "kF and kR (0.450)" at s: the named set as a bit mask, and the value. */
static int parse_claim(const char *s, unsigned *set, double *value, const char **end)
{
    *set = 0;
    for (;;) {
        size_t len = strcspn(s, " (");
        int p = param_of(s, len);
        if (p < 0) return -1;
        *set |= 1u << p;
        s += len;
        if (!strncmp(s, " and ", 5)) {
            s += 5;
            continue;
        }
        if (strncmp(s, " (", 2)) return -1;
        *value = parse_shown(s + 2, &s);
        if (*s != ')') return -1;
        *end = s + 1;
        return 0;
    }
}

/* max over the results whose key starts with `prefix` ("" = all) of |S_p|. */
static int max_abs_S(const cJSON *results, const char *prefix, double mx[NPAR])
{
    int count = 0;
    for (int p = 0; p < NPAR; p++) mx[p] = 0;
    const cJSON *r;
    cJSON_ArrayForEach(r, results)
    {
        const char *key = cJSON_GetStringValue(cJSON_GetObjectItem(r, "result"));
        if (!key || strncmp(key, prefix, strlen(prefix))) continue;
        count++;
        const cJSON *S = cJSON_GetObjectItem(r, "normalized");
        for (int p = 0; p < NPAR; p++)
            mx[p] =
                fmax(mx[p], fabs(cJSON_GetNumberValue(cJSON_GetObjectItem(S, short_names[p][1]))));
    }
    return count;
}

/* The claim "most sensitive to SET (v)" (top) or "least to SET (v)" holds: v
 * is the extreme of mx at the digits shown, and SET is every parameter that
 * shares it. */
static void check_extreme(const char *what, const double mx[NPAR], int top, unsigned set, double v)
{
    double ext = mx[0];
    for (int p = 1; p < NPAR; p++) ext = top ? fmax(ext, mx[p]) : fmin(ext, mx[p]);
    CHECK_MSG(fabs(v - round3(ext)) <= 1e-12 * fabs(ext), "%s: shown %.6g, the %s is %.6g", what, v,
              top ? "largest" : "smallest", ext);
    unsigned want = 0;
    for (int p = 0; p < NPAR; p++)
        if (round3(mx[p]) == round3(ext)) want |= 1u << p;
    CHECK_MSG(set == want, "%s: names set 0x%x, the results give 0x%x", what, set, want);
}

/* "Over the natural frequencies alone: most sensitive to X (v), least to Y (w)." */
static void check_frequency_sentence(const char *name, const char *page, const cJSON *root)
{
    const cJSON *results =
        cJSON_GetObjectItem(cJSON_GetObjectItem(root, "sensitivities"), "results");
    double freq[NPAR];
    const int nfreq = max_abs_S(results, "wn", freq);
    unsigned set;
    double v;
    const char *s, *e;
    s = strstr(page, nfreq == 1 ? "Over the natural frequency alone: most sensitive to "
                                : "Over the natural frequencies alone: most sensitive to ");
    CHECK_MSG(s != NULL, "%s: no natural-frequency sentence for %d ωn results", name, nfreq);
    if (!s) return;
    s = strstr(s, "most sensitive to ") + strlen("most sensitive to ");
    CHECK(parse_claim(s, &set, &v, &e) == 0);
    check_extreme("natural frequencies, most", freq, 1, set, v);
    CHECK(!strncmp(e, ", least to ", 11));
    CHECK(parse_claim(e + 11, &set, &v, &e) == 0);
    check_extreme("natural frequencies, least", freq, 0, set, v);
}

static void check_page(const char *name, const char *page, const cJSON *root)
{
    const cJSON *results =
        cJSON_GetObjectItem(cJSON_GetObjectItem(root, "sensitivities"), "results");
    double all[NPAR];
    const int nall = max_abs_S(results, "", all);
    CHECK(nall > 0);

    /* "Max |S_i| over the N results: most sensitive to X (v), least to Y (w).
     *  Ranking: p v, ... ." */
    const char *s = strstr(page, "Max |S_i| over the ");
    CHECK_MSG(s != NULL, "%s: no ranking sentence", name);
    if (!s) return;
    s += strlen("Max |S_i| over the ");
    CHECK_MSG(atoi(s) == nall, "%s: 'over the %d results', results.json has %d", name, atoi(s),
              nall);
    unsigned set;
    double v;
    const char *e;
    s = strstr(s, "most sensitive to ");
    CHECK(s && parse_claim(s + strlen("most sensitive to "), &set, &v, &e) == 0);
    if (!s) return;
    check_extreme("all results, most", all, 1, set, v);
    CHECK(!strncmp(e, ", least to ", 11));
    CHECK(parse_claim(e + 11, &set, &v, &e) == 0);
    check_extreme("all results, least", all, 0, set, v);
    s = strstr(e, "Ranking: ");
    CHECK(s != NULL);
    if (!s) return;
    s += strlen("Ranking: ");
    double prev = INFINITY;
    for (int k = 0; k < NPAR; k++) {
        size_t len = strcspn(s, " ");
        int p = param_of(s, len);
        CHECK_MSG(p >= 0, "%s: ranking entry %d", name, k);
        if (p < 0) return;
        double shown = parse_shown(s + len + 1, &s);
        CHECK_MSG(fabs(shown - round3(all[p])) <= 1e-12 * all[p], "%s: ranking %s %.6g vs %.6g",
                  name, short_names[p][0], shown, all[p]);
        CHECK_MSG(all[p] <= prev, "%s: ranking not descending at %s", name, short_names[p][0]);
        prev = all[p];
        if (!strncmp(s, ", ", 2)) s += 2;
    }
}

/* "... lowers the highest bounce peak from Den Hartog's X m to Y m (g %)": X, Y
 * and g from results.json's ride.tuned_mass_damper (4 significant digits). */
static void check_minmax_sentence(const char *name, const char *page, const cJSON *root)
{
    const cJSON *t = cJSON_GetObjectItem(cJSON_GetObjectItem(root, "ride"), "tuned_mass_damper");
    const cJSON *mm = cJSON_GetObjectItem(t, "minmax");
    CHECK_MSG(t && mm, "%s: no ride.tuned_mass_damper.minmax", name);
    if (!t || !mm) return;
    const double dh = cJSON_GetNumberValue(cJSON_GetObjectItem(t, "peak_bounce_m"));
    const double op = cJSON_GetNumberValue(cJSON_GetObjectItem(mm, "peak_bounce_m"));
    CHECK_MSG(op <= dh * (1 + 1e-12), "%s: the min-max %.6g m is above Den Hartog's %.6g", name, op,
              dh);
    const char *key = "highest bounce peak from Den Hartog&#39;s "; /* HTML-escaped */
    const char *s = strstr(page, key);
    CHECK_MSG(s != NULL, "%s: no min-max sentence", name);
    if (!s) return;
    const char *e;
    const double a = parse_shown(s + strlen(key), &e);
    CHECK(!strncmp(e, " m to ", 6));
    const double b = parse_shown(e + 6, &e);
    CHECK(!strncmp(e, " m (", 4));
    const double g = parse_shown(e + 4, &e);
    char want[32];
    snprintf(want, sizeof want, "%.3e", dh);
    CHECK_MSG(fabs(a - strtod(want, NULL)) <= 1e-12 * dh, "%s: Den Hartog %.6g vs %.6g", name, a,
              dh);
    snprintf(want, sizeof want, "%.3e", op);
    CHECK_MSG(fabs(b - strtod(want, NULL)) <= 1e-12 * op, "%s: min-max %.6g vs %.6g", name, b, op);
    CHECK_MSG(fabs(g - 100 * (op / dh - 1)) <= 0.005 * fabs(100 * (op / dh - 1)) + 1e-9,
              "%s: gain %.6g %% vs %.6g %%", name, g, 100 * (op / dh - 1));
}

static void run(const char *name, const char *path)
{
    stv_config cfg;
    stv_config_default(&cfg);
    stv_error err = {0};
    if (path) CHECK_MSG(stv_config_load(&cfg, path, &err) == 0, "%s", err.msg);
    stv_study s;
    CHECK_MSG(stv_study_run(&cfg, &s, &err) == 0, "%s", err.msg);
    stv_check chk;
    stv_thesis_check(&s, &chk);
    stv_report_input in = {.study = &s, .check = &chk, .digest = "0123456789abcdef0123"};
    stv_buf page = {0}, json = {0};
    CHECK(stv_report_html(&in, &page, &err) == 0);
    CHECK(stv_results_json(&s, &chk, &json, &err) == 0);
    cJSON *root = cJSON_Parse(json.data);
    CHECK(root != NULL);
    if (root && page.data) {
        check_frequency_sentence(name, page.data, root);
        check_minmax_sentence(name, page.data, root);
        check_page(name, page.data, root);
    }
    cJSON_Delete(root);
    stv_buf_free(&page);
    stv_buf_free(&json);
    stv_study_free(&s);
}

static void thesis_rankings_should_hold_over_the_results_they_name(void)
{
    run("thesis", NULL);
}

static void mt07_rankings_should_hold_over_the_results_they_name(void)
{
    run("MT-07", STV_TEST_DATA "/../../templates/vehicles/yamaha-mt07.ini");
}

int main(void)
{
    stv_gsl_quiet();
    RUN(thesis_rankings_should_hold_over_the_results_they_name);
    RUN(mt07_rankings_should_hold_over_the_results_they_name);
    return check_finish();
}
