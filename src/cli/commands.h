/* commands.h: one function per stv sub-command; each returns the exit code. */
#ifndef STV_CLI_COMMANDS_H
#define STV_CLI_COMMANDS_H

#include "stv/config.h"

/* argv[0] is the command name. */
int stv_cmd_report(int argc, char **argv);
int stv_cmd_modes(int argc, char **argv);
int stv_cmd_check(int argc, char **argv);
int stv_cmd_results(int argc, char **argv);
int stv_cmd_init(int argc, char **argv);
int stv_cmd_optimize(int argc, char **argv);

/* Options every command shares. */
typedef struct stv_cli_opts {
    const char *config;   /* -c */
    const char *outdir;   /* -o */
    int jobs;             /* -j, 0 = number of cores */
    int width, height;    /* --size, 0 = from the config */
    int embed;            /* --embed */
    int quiet;            /* -q */
    const char *baseline; /* --baseline */
    int optimize;         /* --optimize: [optimize] in_report = true */
} stv_cli_opts;

/* Parses the options `allowed` names (a string of letters: c o j s e q b p).
 * Returns 0, or 2 after printing a usage error. */
int stv_cli_parse(int argc, char **argv, const char *allowed, stv_cli_opts *o);

/* Loads -c FILE over the defaults (or the built-in thesis case). Prints the
 * error and returns 2 on bad input. */
int stv_cli_config(const stv_cli_opts *o, stv_config *cfg);

#endif
