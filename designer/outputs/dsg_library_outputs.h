/* The library's own files, DIR/<name> (or DIR/<name><entry><suffix> once per swept entry):
 * one table (dsg_library_outputs) read by the finish step and the plot stage (which write
 * the data files), the plot script (which draws the images), the cleanup of images an
 * earlier run drew, the report page and the name check (dsg_file_names.h).
 *
 * Adding a library figure: write its descriptor (a dsg_library_output of stage
 * DSG_LIB_IMAGE with its plot commands, and has/needs when not every library has it) in
 * the file that draws it (dsg_lib_*.c), and add one entry to dsg_library_outputs in
 * dsg_library_outputs.c. A data file is the same with a writer (stage DSG_LIB_FINISH or
 * DSG_LIB_PLOT_DATA). Images are shown in the report, the others are linked. */
#ifndef DSG_LIBRARY_OUTPUTS_H
#define DSG_LIBRARY_OUTPUTS_H

#include <stddef.h>

#include "dsg_config.h"
#include "dsg_gnuplot.h"
#include "dsg_summary.h"

/* Who produces a file, and when. */
typedef enum {
    DSG_LIB_FINISH,    /* a data file the finish step writes first: the run fails without it */
    DSG_LIB_PLOT_DATA, /* data an image is drawn from, written by the plot stage */
    DSG_LIB_SCRIPT,    /* the plot script, DIR/plots.gp (dsg_plot.c) */
    DSG_LIB_IMAGE,     /* an image the plot script draws (plot) */
    DSG_LIB_PAGE,      /* the report page (dsg_report.c) */
    DSG_LIB_RECORD,    /* written by the run after the page: config.yaml, run.yaml */
    DSG_LIB_DESIGN,    /* written during the run by a solved shared design (dsg_design.c) */
} dsg_library_stage;

/* What the library's gaits produced, for the writers and the plots. */
typedef struct {
    const dsg_config *cfg;
    const dsg_row *rows; /* one per gait of cfg */
    const int *done;     /* done[i]: gait i ran */
} dsg_library_result;

typedef struct {
    const char *name;    /* DIR/<name>, or with suffix DIR/<name><entry><suffix> */
    const char *suffix;  /* NULL: one file of the library; else one per swept entry */
    const char *caption; /* what the report calls an image (NULL: a file it only links) */
    dsg_library_stage stage;
    /* 1 when this library has what the file needs (`needs` says what; without it the file
     * is absent); NULL: every library has it. head: the sweep's first gait, or -1. */
    int (*has)(const dsg_library_result *r, int head);
    const char *needs;
    /* DSG_LIB_FINISH, DSG_LIB_PLOT_DATA: writes DIR/file atomically. Returns 0, 1 when
     * there is nothing to write (no file), or -1 with a message. */
    int (*write)(const dsg_library_result *r, int head, const char *dir, const char *file,
                 char *err, size_t errlen);
    /* DSG_LIB_IMAGE: its commands in the plot script, drawing file (relative to DIR). */
    void (*plot)(dsg_gp_script *s, const dsg_library_result *r, int head, const char *file);
    /* A caption of one swept entry's image, composed (NULL: caption as it is). */
    void (*caption_of)(char *buf, size_t len, const dsg_config *cfg, int head);
} dsg_library_output;

extern const dsg_library_output *const dsg_library_outputs[];
extern const int dsg_n_library_outputs;

/* The descriptors, each next to its writer or plot. */
extern const dsg_library_output dsg_lib_summary_csv, dsg_lib_analysis_csv, dsg_lib_plots_gp,
    dsg_lib_index_html;
extern const dsg_library_output dsg_lib_frequencies_csv, dsg_lib_forces_csv, dsg_lib_fig1a_png,
    dsg_lib_fig1b_png, dsg_lib_fig1c_png;
extern const dsg_library_output dsg_lib_sweep_csv, dsg_lib_sweep_png;
extern const dsg_library_output dsg_lib_resonance_png;

/* The instances of entry k: -1 for a file of the library, else each sweep's first gait;
 * for (h = dsg_library_first(cfg, k); h != DSG_LIB_END; h = dsg_library_next(cfg, k, h)). */
enum { DSG_LIB_ONCE = -1, DSG_LIB_END = -2 };
int dsg_library_first(const dsg_config *cfg, int k);
int dsg_library_next(const dsg_config *cfg, int k, int head);

/* 1 when gait i is the first of a sweep's gaits (the sweep's files are named after it). */
int dsg_sweep_head(const dsg_config *cfg, int i);

/* The file of entry k (of the sweep that gait head begins). */
void dsg_library_file(char *buf, size_t len, const dsg_config *cfg, int k, int head);

/* 1 when this library has entry k (of sweep head): its has(), or every library. */
int dsg_library_has(const dsg_library_result *r, int k, int head);

/* 1 when entry k is an image (stage DSG_LIB_IMAGE): the report shows it. */
int dsg_library_is_image(int k);

/* The caption of entry k (of sweep head) into buf. */
void dsg_library_caption(char *buf, size_t len, const dsg_config *cfg, int k, int head);

/* Writes every file of stage (DSG_LIB_FINISH or DSG_LIB_PLOT_DATA) the library has into
 * dir, in the table's order. Returns 0, or -1 with a message at the first that failed. */
int dsg_write_library_outputs(const dsg_library_result *r, dsg_library_stage stage, const char *dir,
                              char *err, size_t errlen);

/* A gait whose images are drawn: solved, with its cycle file (a failed solve has none). */
int dsg_gait_solved(const dsg_row *r);

#endif
