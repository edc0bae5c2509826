/* cmd_optimize.c: `stv optimize`: placeholder until the road analysis is wired in. */
#include <stdio.h>

#include "cli/commands.h"

int stv_cmd_optimize(int argc, char **argv)
{
    fprintf(stderr, "stv optimize: not built yet\n");
    return 1;
}
