/* What the library's figures (dsg_lib_*.c) share: how many curves a figure draws, its title,
 * the colour of a gait, and which gaits have what a figure draws. */
#ifndef DSG_LIB_FIGURES_IMPL_H
#define DSG_LIB_FIGURES_IMPL_H

#include <stdio.h>

#include "dsg_library_outputs.h"

/* Of `curves` curves a figure draws every stride-th (a few dozen at most). */
int dsg_lib_stride(int curves);

/* Starts the next curve of a plot command: after the first, its separator from the last. */
void dsg_lib_next_curve(FILE *f, int *first);

/* The title of a figure that draws every stride-th of n curves. */
void dsg_lib_title(FILE *f, const char *title, int stride, int n);

/* The colour of gait i in every figure: a walking gait and its equal-area partners share one. */
int dsg_lib_colour(const dsg_config *cfg, int i);

/* 1 when gait i ran and is solved (dsg_gait_solved): its curves are drawn. */
int dsg_lib_plotted(const dsg_library_result *r, int i);

/* The range of the four frequencies over the library; lo is inf when none is finite. */
void dsg_lib_frequency_range(const dsg_library_result *r, double *lo, double *hi);

#endif
