/* cmd_report.c: placeholder until the report pipeline lands. */
#include <stdio.h>

#include "cli/commands.h"

int stv_cmd_report(int argc, char **argv)
{
    fprintf(stderr, "stv report: not built yet\n");
    return 1;
}

int stv_cmd_optimize(int argc, char **argv)
{
    fprintf(stderr, "stv optimize: not built yet\n");
    return 1;
}
