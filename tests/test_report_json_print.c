/* test_report_json_print.c: report/json_print.c against cJSON_Print itself, byte for byte. */
#include <cjson/cJSON.h>
#include <float.h>
#include <stdint.h>

#include "check.h"
#include "report/json_print.h"
#include "stv/config.h"
#include "stv/results_json.h"
#include "stv/study.h"

static void same_as_cjson(const cJSON *root, const char *what)
{
    char *want = cJSON_Print(root);
    stv_buf got = {0};
    CHECK(stv__json_print(root, &got) == 0);
    CHECK_MSG(want && got.data && !strcmp(want, got.data), "%s: differs from cJSON_Print", what);
    if (want && got.data && strcmp(want, got.data)) {
        size_t k = 0;
        while (want[k] == got.data[k]) k++;
        fprintf(stderr, "  at byte %zu: cJSON ...%.40s, ours ...%.40s\n", k, want + k,
                got.data + k);
    }
    free(want);
    stv_buf_free(&got);
}

/* Every kind of item and layout: escapes of every control character,
 * quotes, backslashes and UTF-8; empty and nested objects and arrays,
 * objects inside arrays; numbers of every magnitude, integers, -0, NaN and
 * inf (printed as null), and doubles one or two gaps from a 15-digit
 * decimal. */
static void every_kind_of_item_should_print_as_cjson_does(void)
{
    cJSON *root = cJSON_CreateObject();
    char s[96];
    for (int c = 1; c < 32; c++) s[c - 1] = (char)c;
    strcpy(s + 31, "\"quoted\" back\\slash caf\xc3\xa9 \xe2\x89\xa4 1e-7");
    cJSON_AddStringToObject(root, "controls and escapes", s);
    cJSON_AddStringToObject(root, "", "");
    cJSON_AddItemToObject(root, "empty object", cJSON_CreateObject());
    cJSON_AddItemToObject(root, "empty array", cJSON_CreateArray());
    cJSON_AddTrueToObject(root, "true");
    cJSON_AddFalseToObject(root, "false");
    cJSON_AddNullToObject(root, "null");
    cJSON *nested = cJSON_CreateObject(), *inner = cJSON_CreateObject();
    cJSON_AddItemToObject(inner, "deeper", cJSON_CreateObject());
    cJSON_AddItemToObject(nested, "inner", inner);
    cJSON_AddItemToObject(root, "nested", nested);
    cJSON *list = cJSON_CreateArray();
    for (int i = 0; i < 3; i++) {
        cJSON *o = cJSON_CreateObject(), *pair = cJSON_CreateArray();
        cJSON_AddNumberToObject(o, "i", i);
        cJSON_AddItemToArray(pair, cJSON_CreateNumber(i * 0.1));
        cJSON_AddItemToArray(pair, cJSON_CreateArray());
        cJSON_AddItemToObject(o, "pair", pair);
        cJSON_AddItemToArray(list, o);
    }
    cJSON_AddItemToObject(root, "objects in an array", list);
    cJSON *nums = cJSON_CreateArray();
    static const double special[] = {
        0,    -0.0,    1,    -1,       570,       2147483647.0, 2147483648.0, -2147483649.0,
        1e15, 1e16,    1e17, 1e20,     1e300,     5e-324,       DBL_MIN,      DBL_MAX,
        0.1,  1.0 / 3, NAN,  INFINITY, -INFINITY, 4.35,         1e-5,         123456.789};
    for (size_t i = 0; i < sizeof special / sizeof *special; i++)
        cJSON_AddItemToArray(nums, cJSON_CreateNumber(special[i]));
    uint64_t st = 0x243f6a8885a308d3ull;
    for (int i = 0; i < 3000; i++) {
        st ^= st << 13, st ^= st >> 7, st ^= st << 17;
        double x;
        if (i % 3 == 0) {
            memcpy(&x, &st, sizeof x);
        } else {
            char d[40];
            snprintf(d, sizeof d, "%.14e", exp((double)(st % 100000) / 1000 - 50));
            x = strtod(d, NULL);
            for (int k = 0; k < i % 3; k++) x = nextafter(x, INFINITY);
        }
        cJSON_AddItemToArray(nums, cJSON_CreateNumber(x));
    }
    cJSON_AddItemToObject(root, "numbers", nums);
    same_as_cjson(root, "every kind");
    same_as_cjson(nums, "an array at the top");
    cJSON *lone = cJSON_CreateNumber(2.5);
    same_as_cjson(lone, "a number at the top");
    cJSON_Delete(lone);
    cJSON_Delete(root);
}

/* results.json of the thesis study and the MT-07's, read back by cJSON and
 * printed by it: the same bytes as stv wrote. */
static void results_json_should_be_what_cjson_prints(void)
{
    static const char *files[] = {NULL, STV_TEMPLATE_DIR "/vehicles/yamaha-mt07.ini"};
    for (int i = 0; i < 2; i++) {
        stv_config cfg;
        stv_error err = {0};
        stv_config_default(&cfg);
        if (files[i]) CHECK(stv_config_load(&cfg, files[i], &err) == 0);
        stv_study s;
        CHECK_MSG(stv_study_run(&cfg, &s, &err) == 0, "%s", err.msg);
        stv_buf b = {0};
        CHECK(stv_results_json(&s, NULL, &b, &err) == 0);
        cJSON *j = cJSON_Parse(b.data);
        CHECK(j != NULL);
        char *again = j ? cJSON_Print(j) : NULL;
        CHECK(again && b.len == strlen(again) + 1 && !strncmp(again, b.data, b.len - 1) &&
              b.data[b.len - 1] == '\n');
        free(again);
        cJSON_Delete(j);
        stv_buf_free(&b);
        stv_study_free(&s);
    }
}

int main(void)
{
    stv_gsl_quiet();
    RUN(every_kind_of_item_should_print_as_cjson_does);
    RUN(results_json_should_be_what_cjson_prints);
    return check_finish();
}
