/* `gd_bench run [--before GAITDESIGN]`: the six figures of the whole run (issue 27), each
 * measured on the before binary and on this build's gaitdesign in the same run. */
#ifndef BENCH_RUN_H
#define BENCH_RUN_H

/* argv[0] is "run"; returns 0, or 1 when a run failed. */
int bench_run(int argc, char **argv);

#endif
