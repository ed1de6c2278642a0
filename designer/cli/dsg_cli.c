#include "dsg_cli.h"

#include <string.h>

#include "gaitdesign.h"

enum { ALL = DSG_CMD_RUN | DSG_CMD_ANALYZE | DSG_CMD_MERGE };

const dsg_cli_option dsg_cli_options[] = {
    {"--out", "DIR", DSG_CMD_RUN | DSG_CMD_ANALYZE, "outputs/<library>",
     "the output directory; DIR/current is the newest generation"},
    {"--jobs", "N", DSG_CMD_RUN, "the number of CPUs",
     "gaits solved side by side, 1 to 256 (results do not depend on it)"},
    {"--shard", "K/N", DSG_CMD_RUN, "the whole library",
     "run part K (0 <= K < N) of the library into DIR/shards/K-of-N"},
    {"--merge", NULL, DSG_CMD_RUN, "off",
     "join the parts in DIR into its summary, plots and report"},
    {"--wait", NULL, ALL, "off", "wait for another run on DIR to end (without: exit 2)"},
    {"--quiet", NULL, ALL, "off", "no progress on stderr (errors are still printed)"},
    {"--help", NULL, ALL, "", "this help (exit 0)"},
};
const int dsg_cli_n_options = (int)(sizeof dsg_cli_options / sizeof dsg_cli_options[0]);

typedef struct {
    const char *name;
    unsigned id;
    const char *operand; /* the usage line's operand */
    const char *brief;   /* the overview's line */
    const char *what;
} cli_command;

static const cli_command commands[] = {
    {"run", DSG_CMD_RUN, "[CONFIG]", "design the gaits of a library (the whole pipeline)",
     "design every gait of the library: frequencies, the minimum-effort periodic gait,\n"
     "  the nonlinear simulation, the entrainment controller, plots and the report page.\n"
     "  Exit 0: every gait ok; 1: a gait failed (its row says why) or a file could not be\n"
     "  written; 2: bad input (the message names file, line and key); 130: interrupted."},
    {"analyze", DSG_CMD_ANALYZE, "[CONFIG]", "the natural frequencies only, in seconds",
     "the natural frequencies only (linear and describing function), in seconds:\n"
     "  analysis.csv and the table on stdout. Exit 0, 1 (a file not written) or 2."},
    {"merge", DSG_CMD_MERGE, "DIR", "join the parts of a sharded run",
     "join the shard parts in DIR (from run --shard K/N) into one summary, its plots and\n"
     "  its report. Exit as run."},
};
enum { N_COMMANDS = (int)(sizeof commands / sizeof commands[0]) };

unsigned dsg_cli_command(const char *name)
{
    for (int i = 0; i < N_COMMANDS; i++)
        if (strcmp(commands[i].name, name) == 0)
            return commands[i].id;
    return 0;
}

const dsg_cli_option *dsg_cli_find(const char *name)
{
    for (int i = 0; i < dsg_cli_n_options; i++)
        if (strcmp(dsg_cli_options[i].name, name) == 0)
            return &dsg_cli_options[i];
    return NULL;
}

int dsg_cli_default_jobs(void)
{
    gd_run_options o;
    gd_run_options_init(&o);
    return o.jobs;
}

static void usage_line(FILE *f, const cli_command *c, const char *lead)
{
    fprintf(f, "%sgaitdesign %s %s", lead, c->name, c->operand);
    for (int i = 0; i < dsg_cli_n_options; i++) {
        const dsg_cli_option *o = &dsg_cli_options[i];
        if ((o->commands & c->id) && strcmp(o->name, "--help") != 0)
            fprintf(f, " [%s%s%s]", o->name, o->arg ? " " : "", o->arg ? o->arg : "");
    }
    fputc('\n', f);
}

static void command_help(FILE *f, const cli_command *c)
{
    usage_line(f, c, "usage: ");
    fprintf(f, "\n  %s\n\n", c->what);
    if (strcmp(c->operand, "[CONFIG]") == 0)
        fputs("CONFIG  a library of gaits in YAML (default: the built-in configs/paper.yaml)\n", f);
    else
        fputs("DIR     the output directory the shards wrote into\n", f);
    fputs("\noptions:\n", f);
    for (int i = 0; i < dsg_cli_n_options; i++) {
        const dsg_cli_option *o = &dsg_cli_options[i];
        if (!(o->commands & c->id))
            continue;
        char head[32];
        snprintf(head, sizeof head, "%s%s%s", o->name, o->arg ? " " : "", o->arg ? o->arg : "");
        fprintf(f, "  %-12s %s\n", head, o->what);
        if (strcmp(o->name, "--jobs") == 0)
            fprintf(f, "  %-12s default: %s (%d here)\n", "", o->deflt, dsg_cli_default_jobs());
        else if (o->deflt[0])
            fprintf(f, "  %-12s default: %s\n", "", o->deflt);
    }
}

void dsg_cli_help(FILE *f, const char *command)
{
    for (int i = 0; command && i < N_COMMANDS; i++)
        if (strcmp(commands[i].name, command) == 0) {
            command_help(f, &commands[i]);
            return;
        }
    fputs("gaitdesign: natural gaits for a biped robot with compliant feet\n\n", f);
    for (int i = 0; i < N_COMMANDS; i++)
        usage_line(f, &commands[i], i ? "       " : "usage: ");
    fputs("       gaitdesign help [COMMAND]\n       gaitdesign --version\n\n", f);
    for (int i = 0; i < N_COMMANDS; i++)
        fprintf(f, "  %-8s %s\n", commands[i].name, commands[i].brief);
    fputs("\n`gaitdesign help COMMAND` lists a command's options and their defaults;\n"
          "`man gaitdesign` and README.md are the user guide.\n",
          f);
}

void dsg_cli_version(FILE *f)
{
    fprintf(f, "gaitdesign %s (commit %s)\n", gd_version(), gd_commit());
}
