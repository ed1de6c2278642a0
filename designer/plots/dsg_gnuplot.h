/* gnuplot scripts: the commands that draw the images and the files a script draws (under a
 * temporary prefix, renamed into place when gnuplot succeeds, so that every image is whole
 * or absent); dsg_gp_live.h runs the processes that draw them. */
#ifndef DSG_GNUPLOT_H
#define DSG_GNUPLOT_H

#include <stddef.h>
#include <stdio.h>

#include "dsg_config.h"

typedef struct {
    FILE *f;                          /* the script being written */
    char (*files)[DSG_NAME_MAX + 32]; /* what it draws (n of cap; free() it) */
    int n, cap;
    int out_of_memory; /* the list could not grow: dsg_gp_draw refuses */
} dsg_gp_script;

/* A gnuplot single-quoted string (quotes doubled). */
void dsg_gp_quoted(FILE *f, const char *s);

/* `set output` to DIR/<prefix>file, and file on the script's list. */
void dsg_gp_output(dsg_gp_script *s, const char *file);

/* A page of `rows` panels stacked under one title, keys inside at the top right. */
void dsg_gp_multiplot(dsg_gp_script *s, const char *png, int rows, const char *title);

/* 1 when gnuplot is on the PATH. */
int dsg_gp_available(void);

#endif
