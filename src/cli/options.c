/* options.c: shared option parsing and config loading for the sub-commands. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/commands.h"

static int parse_int(const char *s, int lo, int hi, int *out)
{
    char *end;
    long v = strtol(s, &end, 10);
    if (end == s || *end || v < lo || v > hi) return -1;
    *out = (int)v;
    return 0;
}

int stv_cli_parse(int argc, char **argv, const char *allowed, stv_cli_opts *o)
{
    memset(o, 0, sizeof *o);
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *val = i + 1 < argc ? argv[i + 1] : NULL;
        char opt = 0;
        int attached = 0; /* -j2 as well as -j 2 */
        if (!strncmp(a, "-j", 2) && a[2] >= '0' && a[2] <= '9') {
            opt = 'j';
            val = a + 2;
            attached = 1;
        } else if (!strcmp(a, "-c") || !strcmp(a, "--config"))
            opt = 'c';
        else if (!strcmp(a, "-o") || !strcmp(a, "--output"))
            opt = 'o';
        else if (!strcmp(a, "-j") || !strcmp(a, "--jobs"))
            opt = 'j';
        else if (!strcmp(a, "--size"))
            opt = 's';
        else if (!strcmp(a, "--embed"))
            opt = 'e';
        else if (!strcmp(a, "-q") || !strcmp(a, "--quiet"))
            opt = 'q';
        else if (!strcmp(a, "--baseline"))
            opt = 'b';
        else if (!strcmp(a, "--optimize"))
            opt = 'p';
        if (!opt || !strchr(allowed, opt)) {
            fprintf(stderr, "stv %s: unknown option '%s' (try stv --help)\n", argv[0], a);
            return 2;
        }
        if (strchr("cojsb", opt) && !attached) {
            if (!val) {
                fprintf(stderr, "stv %s: option '%s' needs a value\n", argv[0], a);
                return 2;
            }
            i++;
        }
        switch (opt) {
        case 'c':
            o->config = val;
            break;
        case 'o':
            o->outdir = val;
            break;
        case 'b':
            o->baseline = val;
            break;
        case 'e':
            o->embed = 1;
            break;
        case 'q':
            o->quiet = 1;
            break;
        case 'p':
            o->optimize = 1;
            break;
        case 'j':
            if (parse_int(val, 1, 256, &o->jobs)) {
                fprintf(stderr, "stv %s: -j: expected 1..256, got '%s'\n", argv[0], val);
                return 2;
            }
            break;
        case 's': {
            char w[16] = "", h[16] = "";
            const char *x = strchr(val, 'x');
            if (!x || x - val >= (long)sizeof w || strlen(x + 1) >= sizeof h) goto bad_size;
            memcpy(w, val, (size_t)(x - val));
            strcpy(h, x + 1);
            if (parse_int(w, 200, 8000, &o->width) || parse_int(h, 200, 8000, &o->height))
                goto bad_size;
            break;
        bad_size:
            fprintf(stderr, "stv %s: --size: expected WxH with 200..8000 px each, got '%s'\n",
                    argv[0], val);
            return 2;
        }
        }
    }
    return 0;
}

int stv_cli_config(const stv_cli_opts *o, stv_config *cfg)
{
    stv_config_default(cfg);
    if (!o->config) return 0;
    stv_error err = {0};
    if (stv_config_load(cfg, o->config, &err)) {
        fprintf(stderr, "%s\n", err.msg);
        return 2;
    }
    return 0;
}
