/* main.c: the stv command line: dispatch to a sub-command, or help and version. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/commands.h"
#include "stv/error.h"
#include "stv/heap.h"

/* Output that never reached stdout (a full disk, a closed pipe) is a
 * failure, not a success: `stv init > /dev/full` exits 1. */
static int check_stdout(int rc)
{
    if (fflush(stdout) == 0 && !ferror(stdout)) return rc;
    fprintf(stderr, "stv: cannot write to standard output: %s\n",
            errno ? strerror(errno) : "write error");
    return rc ? rc : 1;
}

/* What the main thread allocates in a report: the study's curves, the
 * tables, results.json and the HTML. */
#define MAIN_HEAP_BYTES (16u * 1024 * 1024)

int main(int argc, char **argv)
{
    /* GSL's default handler calls abort(): every return code is checked instead. */
    stv_gsl_quiet();
    /* llvmpipe's own raster threads: stv renders figures in parallel already,
     * and under a memory limit the driver deadlocks waiting for threads it
     * could not create. The user's setting wins. */
    setenv("LP_NUM_THREADS", "0", 0);
    /* the study's results, tables and HTML: a few MB, on huge pages */
    stv_heap_keep_freed();
    stv_heap_prefer_huge_pages(MAIN_HEAP_BYTES);
    if (argc < 2) {
        stv_cli_usage(stderr);
        return 2;
    }
    const char *cmd = argv[1];
    if (!strcmp(cmd, "--help") || !strcmp(cmd, "-h")) {
        stv_cli_usage(stdout);
        return check_stdout(0);
    }
    if (!strcmp(cmd, "help")) return stv_cli_help_cmd(argc - 1, argv + 1);
    if (!strcmp(cmd, "--version")) {
        printf("stv %s\n", STV_VERSION);
        return check_stdout(0);
    }
    const stv_cli_command *c = stv_cli_find(cmd);
    if (c) return check_stdout(c->run(argc - 1, argv + 1));
    fprintf(stderr, "stv: unknown command '%s' (try stv --help)\n", cmd);
    int n;
    const stv_cli_command *all = stv_cli_commands(&n);
    const char *names[16];
    for (int i = 0; i < n && i < 16; i++) names[i] = all[i].name;
    const char *s = stv_cli_suggest(cmd, names, n < 16 ? n : 16);
    if (s) fprintf(stderr, "stv: did you mean '%s'?\n", s);
    return 2;
}
