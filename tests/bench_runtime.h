/* The benchmark's runtime rows (bench_runtime.c). */
#ifndef BENCH_RUNTIME_H
#define BENCH_RUNTIME_H

#include "dsg_config.h"
#include "dsg_summary.h"

/* ns per gaitctl_step of gait gi (analysed into row) against one evaluation of the
 * continuous loop's feedback and oscillator, the same work, in the same run. */
int bench_runtime(const dsg_config *cfg, int gi, dsg_row *row);

/* CPU of the built-in run with the controller's margins (SPEC 10.3) on and off, and their
 * share of the default run. */
int bench_margins(void);

#endif
