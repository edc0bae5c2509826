/* fuzz_config.c: libFuzzer target: any bytes as a study file must parse to a valid config or fail
 * with "file:line: ...". */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "stv/config.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    stv_config cfg;
    stv_error err = {0};
    int rc = stv_config_parse(&cfg, (const char *)data, size, "fuzz.ini", &err);
    if (rc == 0) {
        /* What the reader accepts, validation accepts: nothing invalid slips through. */
        stv_error again = {0};
        if (stv_config_validate(&cfg, &again) != 0) abort();
        if (!memchr(cfg.vehicle.name, '\0', sizeof cfg.vehicle.name)) abort();
        if (strcmp(cfg.source, "fuzz.ini")) abort();
        return 0;
    }
    /* Every failure is bad input, reported as "fuzz.ini:<line>: <key>: ...". */
    if (rc != STV_ERR_INPUT || err.code != STV_ERR_INPUT) abort();
    if (strncmp(err.msg, "fuzz.ini:", 9)) abort();
    char *end;
    long line = strtol(err.msg + 9, &end, 10);
    if (end == err.msg + 9 || line < 0 || strncmp(end, ": ", 2)) abort();
    if (!strstr(end + 2, ": ")) abort();
    if (strchr(err.msg, '\n')) abort();
    return 0;
}
