/* cmd_report.c: placeholder until the figure builders and the HTML report land. */
#include <stdio.h>

#include "cli/commands.h"

int stv_cmd_report(int argc, char **argv)
{
    fprintf(stderr, "stv report: not built yet\n");
    return 1;
}
