#include "dsg_outputs.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

/* Bit k of dsg_row.outputs is entry k. The data files come first (the gait's pipeline
 * writes them), then the images (the animations drawn by the pipeline, the others by the
 * plot script from the data); the report shows a gait's images in this order. */
const dsg_gait_output *const dsg_gait_outputs[] = {
    &dsg_output_cycle_csv,        /* <gait>.csv */
    &dsg_output_track_csv,        /* <gait>_track.csv */
    &dsg_output_track_cycles_csv, /* <gait>_track_cycles.csv */
    &dsg_output_frames_csv,       /* <gait>_frames.csv */
    &dsg_output_track_frames_csv, /* <gait>_track_frames.csv */
    &dsg_output_resonance_csv,    /* <gait>_resonance.csv */
    &dsg_output_floquet_csv,      /* <gait>_floquet.csv */
    &dsg_output_ctl_h,            /* <gait>_ctl.h */
    &dsg_output_margins_csv,      /* <gait>_margins.csv */
    &dsg_output_gif,              /* <gait>.gif */
    &dsg_output_cycle_png,        /* <gait>_cycle.png */
    &dsg_output_track_gif,        /* <gait>_track.gif */
    &dsg_output_track_png,        /* <gait>_track.png */
    &dsg_output_resonance_png,    /* <gait>_resonance.png */
    &dsg_output_margins_png,      /* <gait>_margins.png */
};
const int dsg_n_gait_outputs = (int)(sizeof dsg_gait_outputs / sizeof dsg_gait_outputs[0]);

/* row->outputs has a bit per entry. */
_Static_assert(sizeof dsg_gait_outputs / sizeof dsg_gait_outputs[0] <= 8 * sizeof(unsigned),
               "more per-gait outputs than bits in dsg_row.outputs");

void dsg_output_file(char *buf, size_t len, const char *gait, int k)
{
    snprintf(buf, len, "%s%s", gait, dsg_gait_outputs[k]->suffix);
}

int dsg_output_index(const char *suffix)
{
    for (int k = 0; k < dsg_n_gait_outputs; k++)
        if (strcmp(dsg_gait_outputs[k]->suffix, suffix) == 0)
            return k;
    return -1;
}

static void remove_output(const char *dir, const char *gait, int k)
{
    char file[DSG_NAME_MAX + 64], p[2048];
    dsg_output_file(file, sizeof file, gait, k);
    snprintf(p, sizeof p, "%s/%s", dir, file);
    unlink(p);
}

int dsg_write_gait_outputs(const dsg_gait_result *r, const char *dir, dsg_row *row)
{
    int failed = 0;
    row->outputs = 0;
    for (int k = 0; k < dsg_n_gait_outputs; k++) {
        const dsg_gait_output *o = dsg_gait_outputs[k];
        if (!o->write || (r->sink && dsg_output_is_image(k)))
            continue;
        char file[DSG_NAME_MAX + 64], err[512];
        dsg_output_file(file, sizeof file, row->gait, k);
        int st = o->write(r, dir, file, err, sizeof err);
        if (st == 0) {
            row->outputs |= 1u << k;
            continue;
        }
        if (r->sink)
            dsg_sink_drop(r->sink, file);
        else
            remove_output(dir, row->gait, k);
        if (st < 0 && !failed) {
            /* The file and the system's reason, as one CSV field. */
            dsg_row_set_status(row, DSG_STATUS_IO, err);
            for (char *c = row->status; *c; c++)
                *c = *c == ',' ? ';' : *c;
            failed = 1;
        }
    }
    /* An image whose data this gait does not have would be an earlier run's. */
    for (int k = 0; !r->sink && k < dsg_n_gait_outputs; k++)
        if (!dsg_gait_outputs[k]->write && !dsg_output_present(row, k, 1))
            remove_output(dir, row->gait, k);
    return failed;
}

int dsg_link_gait_outputs(const char *from, const char *to, const dsg_row *row, char *err,
                          size_t errlen)
{
    for (int k = 0; k < dsg_n_gait_outputs; k++) {
        if (!dsg_gait_outputs[k]->write || !((row->outputs >> k) & 1u))
            continue;
        char file[DSG_NAME_MAX + 64], src[2048], dst[2048];
        dsg_output_file(file, sizeof file, row->gait, k);
        snprintf(src, sizeof src, "%s/%s", from, file);
        snprintf(dst, sizeof dst, "%s/%s", to, file);
        if (link(src, dst) != 0) {
            snprintf(err, errlen, "cannot link %s to %s: %s", src, dst, strerror(errno));
            return -1;
        }
    }
    return 0;
}

void dsg_remove_gait_outputs(const char *dir, const char *gait)
{
    for (int k = 0; k < dsg_n_gait_outputs; k++)
        remove_output(dir, gait, k);
}

int dsg_output_is_image(int k)
{
    const char *s = dsg_gait_outputs[k]->suffix;
    size_t n = strlen(s);
    return n >= 4 && (strcmp(s + n - 4, ".png") == 0 || strcmp(s + n - 4, ".gif") == 0);
}

int dsg_output_present(const dsg_row *row, int k, int plots_drawn)
{
    const dsg_gait_output *o = dsg_gait_outputs[k];
    if (o->write)
        return (row->outputs >> k) & 1u;
    int from = dsg_output_index(o->from);
    return plots_drawn && from >= 0 && ((row->outputs >> from) & 1u);
}
