/* commands.h: one function per stv sub-command; each returns the exit code. */
#ifndef STV_CLI_COMMANDS_H
#define STV_CLI_COMMANDS_H

#include <stdio.h>

#include "stv/config.h"

/* Exit codes, documented in `stv --help`, the man page and the README. */
enum {
    STV_EXIT_OK = 0,
    STV_EXIT_FAIL = 1,  /* analysis or check failed, or an I/O error */
    STV_EXIT_USAGE = 2, /* bad usage or bad input */
    STV_EXIT_DRIFT = 3, /* numbers drifted against --baseline */
};

/* argv[0] is the command name. */
int stv_cmd_report(int argc, char **argv);
int stv_cmd_modes(int argc, char **argv);
int stv_cmd_check(int argc, char **argv);
int stv_cmd_results(int argc, char **argv);
int stv_cmd_init(int argc, char **argv);
int stv_cmd_optimize(int argc, char **argv);
int stv_cmd_compare(int argc, char **argv);

/* A sub-command, its options and its help text: the one source of
 * `stv CMD --help`, `stv --help`, the man page and the shell completions. */
typedef struct stv_cli_command {
    const char *name;
    int (*run)(int argc, char **argv);
    const char *options;  /* letters of stv_cli_option.letter it accepts */
    const char *operand;  /* "[FILE]" for a positional argument, "BASE.ini PROPOSAL.ini" for
                             two (one word each), or NULL */
    const char *summary;  /* one line */
    const char *details;  /* paragraph(s) */
    const char *examples; /* lines */
} stv_cli_command;

typedef struct stv_cli_option {
    char letter;        /* key in stv_cli_command.options */
    const char *shorts; /* "-c", or NULL */
    const char *longs;  /* "--config" */
    const char *value;  /* "FILE", or NULL for a flag */
    const char *help;
} stv_cli_option;

const stv_cli_command *stv_cli_commands(int *n);
const stv_cli_command *stv_cli_find(const char *name);
const stv_cli_option *stv_cli_options(int *n);

/* Help output, all from the tables above (help.c). */
void stv_cli_usage(FILE *f);                                  /* stv --help */
void stv_cli_command_help(const stv_cli_command *c, FILE *f); /* stv CMD --help */
void stv_cli_synopsis(const stv_cli_command *c, FILE *f);     /* "stv CMD [-c FILE] ..." */
int stv_cli_help_cmd(int argc,
                     char **argv); /* stv help [CMD | --man | --bash | --zsh | --synopsis] */
/* "did you mean": the candidate within edit distance 2 of word, or NULL. */
const char *stv_cli_suggest(const char *word, const char *const *candidates, int n);

/* Options every command shares. */
typedef struct stv_cli_opts {
    const char *config;      /* -c */
    const char *outdir;      /* -o */
    int jobs;                /* -j, 0 = number of cores */
    int width, height;       /* --size, 0 = from the config */
    int embed;               /* --embed */
    int quiet;               /* -q */
    int progress;            /* --progress */
    const char *baseline;    /* --baseline */
    const char *junit;       /* --junit */
    int optimize;            /* --optimize: [optimize] in_report = true */
    int force;               /* --force */
    int json;                /* --json: machine-readable output on stdout */
    const char *operand;     /* the first positional argument, when the command takes one */
    const char *operands[2]; /* every positional argument (stv compare BASE PROPOSAL) */
    int noperands;
    int help;            /* -h/--help was given: help printed, exit 0 */
    const char *figures; /* --figures 11-14,40: [report] figures (checked) */
    int no_titles;       /* --no-titles: [report] titles = false */
    int formats; /* --format png,svg,pdf: [report] format (STV_FORMAT_* bits; 0 = not given) */
} stv_cli_opts;

/* Parses argv for command argv[0] (its options from the table). Returns 0;
 * or 2 after printing a usage error; with -h/--help prints the command's
 * help, sets o->help and returns 0. */
int stv_cli_parse(int argc, char **argv, stv_cli_opts *o);

/* Loads -c FILE over the defaults (or the built-in thesis case). Prints the
 * error and returns 2 on bad input. */
int stv_cli_config(const stv_cli_opts *o, stv_config *cfg);

/* Loads --baseline (when given) with cfg's tolerance and floors into *d;
 * prints the error and returns 2 when it is not a stv results.json. */
struct stv_drift;
int stv_cli_baseline(const stv_cli_opts *o, const stv_config *cfg, struct stv_drift *d);

/* Prints "inputs changed: ..." and the drift verdict on stderr; returns
 * STV_EXIT_DRIFT when numbers drifted, else 0. */
int stv_cli_drift_summary(const char *cmd, const struct stv_drift *d);

#endif
