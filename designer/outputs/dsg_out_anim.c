/* The animations (SPEC 9.5): DIR/<gait>.gif, a few cycles of the optimal gait sampled from
 * the collocation interpolant, and <gait>_track.gif, the controller's start scenario
 * settling, sampled from its simulation. Both in real time at DSG_ANIM_FPS frames per
 * second. Each is drawn with libgd (dsg_anim_gd.c) from the rows of its frame file
 * (<gait>_frames.csv, <gait>_track_frames.csv), one row per frame with the drawing in
 * metres: the legs to scale from leg_length, hinged at the hip (0, 0), the ground at the
 * top of the uncompressed foot springs, each spring compressed onto the ground while its leg
 * is in contact, the normal force as an arrow and each hip torque as a bar. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "dsg_anim.h"
#include "dsg_io.h"
#include "dsg_outputs.h"

enum {
    COLS = DSG_AF_COLS,   /* the columns of HEADER */
    TRACK_MIN_CYCLES = 4, /* the start scenario is shown until it has settled, plus two */
    TRACK_MAX_CYCLES = 8, /* cycles, within these bounds */
};
static const char HEADER[] = "frame,t,phase,q1,q2,u1,u2,phi1,phi2,kx1,ky1,fx1,fy1,kx2,ky2,fx2,"
                             "fy2,arrow1,arrow2,bar1,bar2,cycle";
static const double ARROW = DSG_ANIM_ARROW; /* of leg_length */
static const double BAR = DSG_ANIM_BAR;

int dsg_anim_frames(double cycles, double T)
{
    return (int)lround(cycles * DSG_ANIM_FPS * T);
}

/* One leg's drawing: the rigid part ends where the spring starts (k), the foot (f). */
static void leg(const dyn_contact *c, double q, double phi, double k[2], double f[2])
{
    double l = c->leg_length, rigid = l * (1.0 - c->eps);
    k[0] = rigid * sin(q);
    k[1] = -rigid * cos(q);
    if (phi > 0.0) {
        /* On the ground: the spring shortened along the leg down to the ground line. */
        f[0] = rigid * tan(q);
        f[1] = -rigid;
    } else {
        f[0] = l * sin(q);
        f[1] = -l * cos(q);
    }
}

/* Fills one frame row from the state at t (phase in cycles, 0..1). */
static void frame_row(double *r, int k, const dyn_contact *c, double t, double phase, double T,
                      const double x[4], const double u[2], const double phi[2])
{
    double k1[2], f1[2], k2[2], f2[2];
    leg(c, x[0], phi[0], k1, f1);
    leg(c, x[1], phi[1], k2, f2);
    const double v[COLS] = {k,      t,     phase, x[0],  x[1],  u[0],        u[1],  phi[0],
                            phi[1], k1[0], k1[1], f1[0], f1[1], k2[0],       k2[1], f2[0],
                            f2[1],  0.0,   0.0,   0.0,   0.0,   floor(t / T)};
    for (int j = 0; j < COLS; j++)
        r[j] = v[j];
}

/* Arrow and bar lengths, scaled by the largest force and torque of the animation. */
static void scale_frames(double *rows, int n, double l)
{
    double phi_ref = 0.0, u_ref = 0.0;
    for (int k = 0; k < n; k++) {
        const double *r = rows + (size_t)k * COLS;
        phi_ref = fmax(phi_ref, fmax(r[7], r[8]));
        u_ref = fmax(u_ref, fmax(fabs(r[5]), fabs(r[6])));
    }
    for (int k = 0; k < n; k++) {
        double *r = rows + (size_t)k * COLS;
        r[17] = phi_ref > 0.0 ? ARROW * l * r[7] / phi_ref : 0.0;
        r[18] = phi_ref > 0.0 ? ARROW * l * r[8] / phi_ref : 0.0;
        r[19] = u_ref > 0.0 ? BAR * l * r[5] / u_ref : 0.0;
        r[20] = u_ref > 0.0 ? BAR * l * r[6] / u_ref : 0.0;
    }
}

/* The frames of one animation (malloc'd, scaled) into *out: 0, 1 when there are none, or
 * -1 with a message. */
typedef int frames_fn(const dsg_gait_result *r, const char *file, double **out, int *n, char *err,
                      size_t errlen);

static int gait_frames(const dsg_gait_result *r, const char *file, double **out, int *n_out,
                       char *err, size_t errlen)
{
    const dyn_contact *c = &r->gait->contact;
    const ocp_result *res = r->opt;
    double T = res->T_opt;
    if (r->cfg->animation_cycles == 0)
        return 1;
    int n = dsg_anim_frames(r->cfg->animation_cycles, T);
    double *rows = malloc((size_t)(n > 0 ? n : 1) * COLS * sizeof *rows);
    if (!rows) {
        snprintf(err, errlen, "out of memory for %s", file);
        return -1;
    }
    for (int k = 0; k < n; k++) {
        double t = (double)k / DSG_ANIM_FPS, s = fmod(t, T), x[4], u[2];
        ocp_sample(res, s, x, u);
        /* As in the cycle's file: no leg of the optimal cycle sticks, its switch is c(v). */
        const double phi[2] = {dyn_contact_leg_force(c, x[0], dyn_contact_switch(x[2])),
                               dyn_contact_leg_force(c, x[1], dyn_contact_switch(x[3]))};
        frame_row(rows + (size_t)k * COLS, k, c, t, s / T, T, x, u, phi);
    }
    scale_frames(rows, n, c->leg_length);
    *out = rows;
    *n_out = n;
    return 0;
}

static int write_frames(frames_fn *frames, const dsg_gait_result *r, const char *dir,
                        const char *file, char *err, size_t errlen)
{
    double *rows;
    int n, st = frames(r, file, &rows, &n, err, errlen);
    if (st)
        return st;
    st = dsg_write_table(r->sink, dir, file, HEADER, rows, n, COLS, err, errlen);
    free(rows);
    return st;
}

/* The GIF of the frames; none (1) when there are no frames. */
static int write_gif(frames_fn *frames, const dsg_gait_result *r, int track, const char *dir,
                     const char *file, char *err, size_t errlen)
{
    const dyn_contact *c = &r->gait->contact;
    double *rows;
    int n, st = frames(r, file, &rows, &n, err, errlen);
    if (st)
        return st;
    char title[DSG_NAME_MAX + 128];
    if (track)
        snprintf(title, sizeof title, "%s: controller start from rest", r->row->gait);
    else
        snprintf(title, sizeof title, "%s (%s): optimal gait, T = %.4f s", r->row->gait,
                 r->row->type, r->opt->T_opt);
    /* Two actuators, one per leg (u1, u2), or one hip motor (u = u1 = -u2; SPEC 10.1). */
    int hip = r->gait->actuation.type == DYN_ACT_HIP;
    dsg_anim_style style = {.title = title,
                            .leg_length = c->leg_length,
                            .eps = c->eps,
                            .track = track,
                            .actuators = hip ? 1 : 2};
    st = n > 0 ? dsg_anim_gif(dir, file, rows, n, &style, err, errlen) : 1;
    free(rows);
    return st;
}

static int write_gait_frames(const dsg_gait_result *r, const char *dir, const char *file, char *err,
                             size_t errlen)
{
    return write_frames(gait_frames, r, dir, file, err, errlen);
}

const dsg_gait_output dsg_output_frames_csv = {
    .suffix = "_frames.csv",
    .caption = "the frames of the animation, from the collocation interpolant",
    .write = write_gait_frames};

static int track_frames(const dsg_gait_result *r, const char *file, double **out, int *n_out,
                        char *err, size_t errlen)
{
    const dyn_track_run *run = r->track;
    if (!run || run->n_samples < 2 || r->cfg->animation_cycles == 0)
        return 1;
    const dyn_contact *c = &r->gait->contact;
    double T = r->row->T_opt;
    int settle = r->row->track_settle_cycles;
    int cycles = settle < 0 ? TRACK_MAX_CYCLES : settle + 2;
    cycles = cycles < TRACK_MIN_CYCLES   ? TRACK_MIN_CYCLES
             : cycles > TRACK_MAX_CYCLES ? TRACK_MAX_CYCLES
                                         : cycles;
    const double *S = run->samples;
    double dt = S[DYN_TRACK_COLS] - S[0], t_last = S[(size_t)(run->n_samples - 1) * DYN_TRACK_COLS];
    int n = dsg_anim_frames(cycles, T);
    if (n > (int)(t_last * DSG_ANIM_FPS))
        n = (int)(t_last * DSG_ANIM_FPS);
    double *rows = malloc((size_t)(n > 0 ? n : 1) * COLS * sizeof *rows);
    if (!rows) {
        snprintf(err, errlen, "out of memory for %s", file);
        return -1;
    }
    for (int k = 0; k < n; k++) {
        /* Linear between the samples (100 per cycle) around the frame's time. */
        double t = (double)k / DSG_ANIM_FPS, pos = (t - S[0]) / dt;
        int j = (int)pos;
        if (j > run->n_samples - 2)
            j = run->n_samples - 2;
        double w = pos - j, v[DYN_TRACK_COLS];
        for (int m = 0; m < DYN_TRACK_COLS; m++)
            v[m] = (1.0 - w) * S[(size_t)j * DYN_TRACK_COLS + m] +
                   w * S[(size_t)(j + 1) * DYN_TRACK_COLS + m];
        const double x[4] = {v[1], v[2], v[3], v[4]}, u[2] = {v[5], v[6]};
        /* The contact of the samples on either side (a blend of the two is not a state). */
        const double *near = S + (size_t)(w < 0.5 ? j : j + 1) * DYN_TRACK_COLS;
        const double phi[2] = {near[7], near[8]};
        double phase = fmod(v[9] / (2.0 * M_PI), 1.0);
        frame_row(rows + (size_t)k * COLS, k, c, t, phase < 0.0 ? phase + 1.0 : phase, T, x, u,
                  phi);
    }
    scale_frames(rows, n, c->leg_length);
    *out = rows;
    *n_out = n;
    return 0;
}

static int write_track_frames(const dsg_gait_result *r, const char *dir, const char *file,
                              char *err, size_t errlen)
{
    return write_frames(track_frames, r, dir, file, err, errlen);
}

const dsg_gait_output dsg_output_track_frames_csv = {
    .suffix = "_track_frames.csv",
    .caption = "the frames of the start scenario's animation, from its simulation",
    .write = write_track_frames};

static int write_gait_gif(const dsg_gait_result *r, const char *dir, const char *file, char *err,
                          size_t errlen)
{
    return write_gif(gait_frames, r, 0, dir, file, err, errlen);
}

const dsg_gait_output dsg_output_gif = {.suffix = ".gif",
                                        .caption = "animation of the optimal gait (real time)",
                                        .write = write_gait_gif};

static int write_track_gif(const dsg_gait_result *r, const char *dir, const char *file, char *err,
                           size_t errlen)
{
    return write_gif(track_frames, r, 1, dir, file, err, errlen);
}

const dsg_gait_output dsg_output_track_gif = {
    .suffix = "_track.gif",
    .caption = "animation of the controller settling from its start (real time)",
    .write = write_track_gif};
