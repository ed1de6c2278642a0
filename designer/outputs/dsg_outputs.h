/* The files of one gait, DIR/<gait><suffix>: one table (dsg_gait_outputs) read by the
 * gait's pipeline (which writes the data files), the cleanup of a failed gait, the plot
 * script (which draws the images) and the report page.
 *
 * Adding a per-gait output: write its descriptor (a dsg_gait_output with its writer, or
 * its gnuplot commands for an image drawn from another output) in the file that produces
 * it, and add one entry to dsg_gait_outputs in dsg_outputs.c. Files ending in .png or .gif
 * are shown in the report, the others are linked. */
#ifndef DSG_OUTPUTS_H
#define DSG_OUTPUTS_H

#include <stddef.h>

#include "dsg_config.h"
#include "dsg_gnuplot.h"
#include "dsg_resonance.h"
#include "dsg_sink.h"
#include "dsg_summary.h"
#include "dsg_track.h"
#include "dyn_track.h"
#include "ocp_solve.h"

/* What one gait's pipeline produced, for the writers. */
typedef struct {
    const dsg_config *cfg; /* the library */
    const dsg_gait *gait;  /* the gait (of a co-design: the designed robot) */
    const dsg_row *row;
    const ocp_result *opt;                /* the solved gait */
    const dyn_track_run *track;           /* the controller's start scenario, or NULL */
    const dsg_resonance_curve *resonance; /* the resonance curve, or NULL */
    const struct dsg_floquet *floquet;    /* the Floquet multipliers, or NULL */
    const dsg_margins *margins;           /* the controller's margins' ladders, or NULL */
    dsg_sink *sink; /* not NULL: the data files go there, in memory, and no image is drawn */
} dsg_gait_result;

typedef struct {
    const char *suffix;  /* the file is DIR/<gait><suffix> */
    const char *caption; /* what the report calls it */
    /* A file written by the gait's pipeline atomically into DIR/file (a data file, or an
     * image it draws itself, the animations). Returns 0, 1 when this gait has nothing for
     * it (no file), or -1 with a message. NULL: an image the plot script draws. */
    int (*write)(const dsg_gait_result *r, const char *dir, const char *file, char *err,
                 size_t errlen);
    /* An image of the plot script: the suffix of the output it is drawn from, and its
     * commands in the plot script (drawing `file` from `from_file`, both names relative to DIR). */
    const char *from;
    void (*plot)(dsg_gp_script *s, const char *file, const char *from_file, const dsg_row *row);
} dsg_gait_output;

extern const dsg_gait_output *const dsg_gait_outputs[];
extern const int dsg_n_gait_outputs;

/* The descriptors, each next to its writer. */
extern const dsg_gait_output dsg_output_cycle_csv, dsg_output_cycle_png;
extern const dsg_gait_output dsg_output_track_csv, dsg_output_track_cycles_csv,
    dsg_output_track_png;
extern const dsg_gait_output dsg_output_resonance_csv, dsg_output_resonance_png;
extern const dsg_gait_output dsg_output_frames_csv, dsg_output_track_frames_csv, dsg_output_gif,
    dsg_output_track_gif;

/* The animations (dsg_out_anim.c): animation.cycles (default 3) cycles of the optimal gait in
 * real time at DSG_ANIM_FPS frames per second, DSG_ANIM_WIDTH x DSG_ANIM_HEIGHT pixels. */
enum { DSG_ANIM_FPS = 25, DSG_ANIM_WIDTH = 480, DSG_ANIM_HEIGHT = 360 };

/* Frames of an animation of `cycles` cycles of period T (s): cycles x 25 x T, rounded. */
int dsg_anim_frames(double cycles, double T);
extern const dsg_gait_output dsg_output_floquet_csv;
extern const dsg_gait_output dsg_output_ctl_h;
extern const dsg_gait_output dsg_output_margins_csv, dsg_output_margins_png;

/* The C identifier of a gait in its exported controller (gaitctl_<id>): the name with every
 * character outside [A-Za-z0-9_] replaced by '_'. */
void dsg_ctl_id(char *buf, size_t len, const char *gait);

/* "<gait><suffix>" of output k. */
void dsg_output_file(char *buf, size_t len, const char *gait, int k);

/* Index of the output with this suffix, or -1. */
int dsg_output_index(const char *suffix);

/* Writes every data file of a finished gait into dir and records them in row->outputs;
 * one it has nothing for is removed (no stale file of an earlier run). Returns 0, or 1
 * when one could not be written (row->status says which). */
int dsg_write_gait_outputs(const dsg_gait_result *r, const char *dir, dsg_row *row);

/* Hard-links the data files the row records (row->outputs) from directory `from` into `to`
 * (a merge gathering the parts' files into its generation). Returns 0, or -1 with a
 * message naming the file and the system's reason. */
int dsg_link_gait_outputs(const char *from, const char *to, const dsg_row *row, char *err,
                          size_t errlen);

/* Removes every file of the gait from dir (a failed gait leaves nothing of an earlier
 * run behind to be taken for its own). */
void dsg_remove_gait_outputs(const char *dir, const char *gait);

/* 1 when output k is an image (its suffix ends in .png or .gif): the report shows it. */
int dsg_output_is_image(int k);

/* 1 when output k of the row's gait is in the directory: a data file its pipeline wrote,
 * or an image drawn from one (when the plots were drawn). */
int dsg_output_present(const dsg_row *row, int k, int plots_drawn);

#endif
