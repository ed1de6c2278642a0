/* The gnuplot processes that draw a run's images while it goes on. */
#ifndef DSG_GP_LIVE_H
#define DSG_GP_LIVE_H

#include <signal.h>
#include <stddef.h>

#include "dsg_gnuplot.h"

/* gnuplot processes fed while a run goes on. Each reads its commands from a socket, one
 * block at a time (a gait's images, the library's figures), and says when it has drawn a
 * block, so that the blocks not yet started go to whichever process is free; every image
 * is drawn under a temporary prefix in dir and renamed into place only when all
 * processes succeeded and it is whole. A process ends with the parent, however it ends. */
enum { DSG_GP_MAX_PROCS = 16 };

typedef struct {
    int pid;      /* -1: not running */
    int cmd, ack; /* our ends of its stdin and stdout, -1 when closed */
    char *out;    /* commands still to send (out_off of out_len sent) */
    size_t out_len, out_off, out_cap;
    int in_flight; /* blocks sent and not yet drawn */
    char ack_line[32];
    size_t ack_n;
} dsg_gp_proc;

typedef struct {
    char dir[1024];
    char prefix[64]; /* of the temporary files: .gd-tmp-<pid>- */
    char *preamble;  /* sent to every process first */
    char *header;    /* starts every block, after a reset */
    dsg_gp_script s; /* the files the blocks draw; s.f is the block being written */
    char *block;     /* its text (open_memstream) */
    size_t block_len;
    char **queue; /* blocks not yet sent (q_n from q_head) */
    int q_head, q_n, q_cap;
    dsg_gp_proc proc[DSG_GP_MAX_PROCS];
    int n_proc;
    int failed; /* a process could not be started or failed: nothing is renamed */
    int bad;    /* the process whose log explains it, or -1 */
} dsg_gp_live;

/* Prepares the processes' state for drawing in dir; header (copied: terminals and defaults)
 * starts every block.
 * No process runs yet. Returns 0, or -1 when out of memory. */
int dsg_gp_live_begin(dsg_gp_live *g, const char *dir, const char *header);

/* A new block: its commands are written to the returned script (dsg_gp_output names
 * its files), then dsg_gp_live_send queues it. NULL when out of memory. */
dsg_gp_script *dsg_gp_live_block(dsg_gp_live *g);

/* Queues the block and feeds the processes (dsg_gp_live_pump). Never waits. */
void dsg_gp_live_send(dsg_gp_live *g, int max_procs, int depth);

/* Feeds the processes without waiting: hands queued blocks to the process with the fewest in
 * hand while it has fewer than depth, starting one when none is free and fewer than max_procs
 * run. Between calls far apart (a gait's computation) depth is what keeps a process busy;
 * the blocks not handed out can still go to another process later. */
void dsg_gp_live_pump(dsg_gp_live *g, int max_procs, int depth);

/* Draws every queued block with up to max_procs processes, waits for them, and renames
 * every whole image into place. Stops early (all killed, nothing renamed) when *stop is
 * set. Returns 0, or -1 with gnuplot's first complaint in err; frees g either way. */
int dsg_gp_live_finish(dsg_gp_live *g, int max_procs, const volatile sig_atomic_t *stop, char *err,
                       size_t errlen);

/* Ends every process at once and removes what they drew; frees g. Harmless on a zeroed
 * or finished g. */
void dsg_gp_live_abort(dsg_gp_live *g);

#endif
