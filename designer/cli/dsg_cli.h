/* The command line's words: the commands, their options with defaults, and the help text
 * printed by `gaitdesign --help`, `gaitdesign help [COMMAND]` and `COMMAND --help` (one
 * table, so that the help, the parser and the man page name the same options). */
#ifndef DSG_CLI_H
#define DSG_CLI_H

#include <stdio.h>

enum { DSG_CMD_RUN = 1, DSG_CMD_ANALYZE = 2, DSG_CMD_MERGE = 4 };

typedef struct {
    const char *name;  /* "--out" */
    const char *arg;   /* "DIR", NULL: a flag */
    unsigned commands; /* DSG_CMD_* that take it */
    const char *deflt; /* the default as the help says it */
    const char *what;  /* one line */
} dsg_cli_option;

extern const dsg_cli_option dsg_cli_options[];
extern const int dsg_cli_n_options;

/* DSG_CMD_* of a command's name, 0 when there is no such command. */
unsigned dsg_cli_command(const char *name);

/* The option called name, NULL when there is none. */
const dsg_cli_option *dsg_cli_find(const char *name);

/* The default of --jobs: the library's, the CPUs online within 1..256. */
int dsg_cli_default_jobs(void);

/* The overview (command NULL) or one command's usage, options and defaults. */
void dsg_cli_help(FILE *f, const char *command);

/* "gaitdesign VERSION (commit HASH)". */
void dsg_cli_version(FILE *f);

#endif
