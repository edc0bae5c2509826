/* json_print.c: a cJSON tree printed as cJSON_Print prints it, numbers without printf. */
#include "report/json_print.h"

#include <math.h>
#include <stdio.h>

/* cJSON_Print spent three quarters of its time in printf and sscanf, which
 * print each number at 15 digits, read it back, and print it again at 17 if
 * it did not come back: a third of writing results.json. */
static void print_number(const cJSON *item, stv_buf *out)
{
    const double d = item->valuedouble;
    char num[32];
    /* (cJSON 1.7.15 prints integers by the same rule: 570 as "570", -0 as "-0".) */
    if (isnan(d) || isinf(d))
        stv_buf_adds(out, "null");
    else {
        stv_format_double_cjson(d, num);
        stv_buf_adds(out, num);
    }
}

static void print_string(const char *s, stv_buf *out)
{
    stv_buf_addc(out, '"');
    for (const unsigned char *p = (const unsigned char *)(s ? s : ""); *p; p++) {
        const unsigned char c = *p;
        if (c > 31 && c != '"' && c != '\\') {
            stv_buf_addc(out, (char)c);
            continue;
        }
        stv_buf_addc(out, '\\');
        switch (c) {
        case '\\':
        case '"':
            stv_buf_addc(out, (char)c);
            break;
        case '\b':
            stv_buf_addc(out, 'b');
            break;
        case '\f':
            stv_buf_addc(out, 'f');
            break;
        case '\n':
            stv_buf_addc(out, 'n');
            break;
        case '\r':
            stv_buf_addc(out, 'r');
            break;
        case '\t':
            stv_buf_addc(out, 't');
            break;
        default:
            stv_buf_printf(out, "u%04x", c);
        }
    }
    stv_buf_addc(out, '"');
}

static void tabs(int n, stv_buf *out)
{
    for (int i = 0; i < n; i++) stv_buf_addc(out, '\t');
}

/* cJSON 1.7's formatted layout: an object's members one a line, indented by
 * tabs, "key":<TAB>value; an array's elements on one line, ", " apart. */
static int print_value(const cJSON *item, int depth, stv_buf *out)
{
    switch (item->type & 0xFF) {
    case cJSON_NULL:
        stv_buf_adds(out, "null");
        return 0;
    case cJSON_False:
        stv_buf_adds(out, "false");
        return 0;
    case cJSON_True:
        stv_buf_adds(out, "true");
        return 0;
    case cJSON_Number:
        print_number(item, out);
        return 0;
    case cJSON_Raw:
        if (!item->valuestring) return -1;
        stv_buf_adds(out, item->valuestring);
        return 0;
    case cJSON_String:
        print_string(item->valuestring, out);
        return 0;
    case cJSON_Array:
        stv_buf_addc(out, '[');
        for (const cJSON *c = item->child; c; c = c->next) {
            if (print_value(c, depth + 1, out)) return -1;
            if (c->next) stv_buf_adds(out, ", ");
        }
        stv_buf_addc(out, ']');
        return 0;
    case cJSON_Object:
        stv_buf_adds(out, "{\n");
        for (const cJSON *c = item->child; c; c = c->next) {
            tabs(depth + 1, out);
            print_string(c->string, out);
            stv_buf_adds(out, ":\t");
            if (print_value(c, depth + 1, out)) return -1;
            stv_buf_adds(out, c->next ? ",\n" : "\n");
        }
        tabs(depth, out);
        stv_buf_addc(out, '}');
        return 0;
    default:
        return -1;
    }
}

int stv__json_print(const cJSON *item, stv_buf *out)
{
    return item ? print_value(item, 0, out) : -1;
}
