/* json_print.h: cJSON_Print's bytes, appended to a buffer, without its printf round trips. */
#ifndef STV_REPORT_JSON_PRINT_H
#define STV_REPORT_JSON_PRINT_H

#include <cjson/cJSON.h>

#include "stv/buf.h"

/* Appends item as cJSON_Print (cJSON 1.7, formatted) would print it; 0, or
 * -1 for an invalid item (the buffer then holds part of it). */
int stv__json_print(const cJSON *item, stv_buf *out);

#endif
