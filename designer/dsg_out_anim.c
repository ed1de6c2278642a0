/* The animations (SPEC 9.5): DIR/<gait>.gif, a few cycles of the optimal gait sampled from
 * the collocation interpolant, and <gait>_track.gif, the controller's start scenario
 * settling, sampled from its simulation. Both in real time at DSG_ANIM_FPS frames per
 * second. Each is drawn by the plot script from its frame file (<gait>_frames.csv,
 * <gait>_track_frames.csv), which holds one row per frame with the drawing in metres: the
 * legs to scale from leg_length, hinged at the hip (0, 0), the ground at the top of the
 * uncompressed foot springs, each spring compressed onto the ground while its leg is in
 * contact, the normal force as an arrow and each hip torque as a bar. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dsg_io.h"
#include "dsg_outputs.h"

enum {
    COLS = 22,            /* the columns of HEADER */
    TRACK_MIN_CYCLES = 4, /* the start scenario is shown until it has settled, plus two */
    TRACK_MAX_CYCLES = 8, /* cycles, within these bounds */
};
static const char HEADER[] = "frame,t,phase,q1,q2,u1,u2,phi1,phi2,kx1,ky1,fx1,fy1,kx2,ky2,fx2,"
                             "fy2,arrow1,arrow2,bar1,bar2,cycle";
static const double ARROW = 0.35; /* of leg_length: the force arrow at the largest force */
static const double BAR = 0.45;   /* of leg_length: the torque bar at the largest torque */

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

static int write_rows(const char *dir, const char *file, double *rows, int n, double l, char *err,
                      size_t errlen)
{
    scale_frames(rows, n, l);
    int st = dsg_write_table(dir, file, HEADER, rows, n, COLS, err, errlen);
    free(rows);
    return st;
}

/* Normal force of the exact model (2): phi(q) while the leg swings backward, else 0. */
static double normal_force(const dyn_contact *c, double q, double v)
{
    return v < 0.0 ? dyn_contact_force(c, q) : 0.0;
}

static int write_gait_frames(const dsg_gait_result *r, const char *dir, const char *file, char *err,
                             size_t errlen)
{
    const dyn_contact *c = &r->cfg->gaits[r->gi].contact;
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
        const double phi[2] = {normal_force(c, x[0], x[2]), normal_force(c, x[1], x[3])};
        frame_row(rows + (size_t)k * COLS, k, c, t, s / T, T, x, u, phi);
    }
    return write_rows(dir, file, rows, n, c->leg_length, err, errlen);
}

const dsg_gait_output dsg_output_frames_csv = {
    .suffix = "_frames.csv",
    .caption = "the frames of the animation, from the collocation interpolant",
    .write = write_gait_frames};

static int write_track_frames(const dsg_gait_result *r, const char *dir, const char *file,
                              char *err, size_t errlen)
{
    const dyn_track_run *run = r->track;
    if (!run || run->n_samples < 2 || r->cfg->animation_cycles == 0)
        return 1;
    const dyn_contact *c = &r->cfg->gaits[r->gi].contact;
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
    return write_rows(dir, file, rows, n, c->leg_length, err, errlen);
}

const dsg_gait_output dsg_output_track_frames_csv = {
    .suffix = "_track_frames.csv",
    .caption = "the frames of the start scenario's animation, from its simulation",
    .write = write_track_frames};

/* The gnuplot commands of one animation: the frame file read row by row, every length in
 * metres and to scale (size ratio -1). */
static void plot_anim(dsg_gp_script *s, const char *gif, const char *csv, const dsg_row *r,
                      int track)
{
    FILE *f = s->f;
    double l = r->leg_length, yg = -l * (1.0 - r->eps);
    double y0 = -1.3 * l, y1 = 0.45 * l;
    double x1 = 0.5 * (y1 - y0) * DSG_ANIM_WIDTH / DSG_ANIM_HEIGHT, tx = -x1 + 0.03 * l;
    fprintf(f, "\n# %s: %s, %d frames per second (real time)\n", r->gait,
            track ? "animation of the controller's start scenario"
                  : "animation of the optimal gait",
            DSG_ANIM_FPS);
    /* butt: thick lines as gd polygons; the default round ends stamp a brush per pixel,
     * each stamp a search of the palette (most of a frame's time). */
    fprintf(f,
            "set terminal gif animate delay %d loop 0 size %d,%d butt noenhanced "
            "font 'DejaVuSans,9'\n",
            100 / DSG_ANIM_FPS, DSG_ANIM_WIDTH, DSG_ANIM_HEIGHT);
    dsg_gp_output(s, gif);
    fputs("f = ", f);
    dsg_gp_quoted(f, csv);
    fprintf(f,
            "\nstats f using 1 nooutput\nn_frames = STATS_records\n"
            "unset key\nunset border\nunset xtics\nunset ytics\nunset grid\n"
            "set margins 0,0,0,0\nset size ratio -1\n"
            "set xrange [%.6g:%.6g]\nset yrange [%.6g:%.6g]\n"
            "set object 1 rectangle from %.6g,%.6g to %.6g,%.6g fillcolor rgb '#ece3cf' "
            "fillstyle solid noborder behind\n"
            "set arrow 1 from %.6g,%.6g to %.6g,%.6g nohead lw 2 lc rgb '#7a6a4f'\n",
            -x1, x1, y0, y1, -x1, y0, x1, yg, -x1, yg, x1, yg);
    char title[DSG_NAME_MAX + 128];
    if (track)
        snprintf(title, sizeof title, "%s: controller start from rest", r->gait);
    else
        snprintf(title, sizeof title, "%s (%s): optimal gait, T = %.4f s", r->gait, r->type,
                 r->T_opt);
    fputs("set label 1 ", f);
    dsg_gp_quoted(f, title);
    fprintf(f,
            " at %.6g,%.6g left\n"
            "set label 2 'real time, %d frames/s' at %.6g,%.6g right\n"
            "set arrow 2 from 0,%.6g to 0,%.6g nohead lc rgb '#999999'\n",
            tx, 0.39 * l, DSG_ANIM_FPS, -tx, 0.39 * l, 0.07 * l, 0.24 * l);
    const char *clock = track ? "sprintf('t = %5.2f s   cycle %2d   oscillator phase %.2f', $2, "
                                "$22 + 1, $3)"
                              : "sprintf('t = %5.2f s   phase %.2f of the cycle', $2, $3)";
    /* One hip motor (SPEC 10.1) is one bar: its torque u, acting on leg 1 (u1 = u, u2 = -u). */
    int hip = strcmp(r->actuation, "hip") == 0;
    const char *bar2 = hip ? "(NaN)" : "21";
    const char *label1 =
        hip ? "sprintf('hip motor u %+6.1f N m', $6)" : "sprintf('hip torque u1 %+6.1f N m', $6)";
    const char *label2 = hip ? "''" : "sprintf('hip torque u2 %+6.1f N m', $7)";
    /* Legs (rigid part; spring loaded on the ground, or free and dashed; foot), hip, force
     * arrows from the ground to the foot, torque bars from x = 0. gd draws a point symbol
     * with the last line's thickness: a 1-pixel line under the hip comes first, so that a
     * free foot stays an open circle. */
    fprintf(
        f,
        "do for [i=1:n_frames] {\n"
        "  plot f every ::i::i using (0):(0):10:11 with vectors nohead lw 7 lc rgb '#1f5fa8', \\\n"
        "    '' every ::i::i using (0):(0):14:15 with vectors nohead lw 7 lc rgb '#c0392b', \\\n"
        "    '' every ::i::i using 10:11:($8 > 0 ? $12 - $10 : NaN):($13 - $11) with vectors "
        "nohead lw 4 lc rgb '#e67e22', \\\n"
        "    '' every ::i::i using 14:15:($9 > 0 ? $16 - $14 : NaN):($17 - $15) with vectors "
        "nohead lw 4 lc rgb '#e67e22', \\\n"
        "    '' every ::i::i using 10:11:($8 > 0 ? NaN : $12 - $10):($13 - $11) with vectors "
        "nohead lw 2 dt 2 lc rgb '#777777', \\\n"
        "    '' every ::i::i using 14:15:($9 > 0 ? NaN : $16 - $14):($17 - $15) with vectors "
        "nohead lw 2 dt 2 lc rgb '#777777', \\\n"
        "    '' every ::i::i using (0):(0):(%.6g):(0) with vectors nohead lw 1 lc rgb 'black', "
        "\\\n"
        "    '' every ::i::i using 12:13:($8 > 0 ? 7 : 6) with points pt variable ps 1 lc rgb "
        "'#1f5fa8', \\\n"
        "    '' every ::i::i using 16:17:($9 > 0 ? 7 : 6) with points pt variable ps 1 lc rgb "
        "'#c0392b', \\\n"
        "    '' every ::i::i using (0):(0) with points pt 7 ps 1.6 lc rgb 'black', \\\n"
        "    '' every ::i::i using 12:($13 - $18):(0):($18 > 0 ? $18 : NaN) with vectors head "
        "filled size screen 0.02,25 lw 3 lc rgb '#2e8b57', \\\n"
        "    '' every ::i::i using 16:($17 - $19):(0):($19 > 0 ? $19 : NaN) with vectors head "
        "filled size screen 0.02,25 lw 3 lc rgb '#2e8b57', \\\n"
        "    '' every ::i::i using ($12 + %.6g):($13 - 0.5 * $18):($8 > 0 && $12 >= 0 ? "
        "sprintf('phi1 %%.0f N', $8) : '') with labels left tc rgb '#2e8b57', \\\n"
        "    '' every ::i::i using ($12 - %.6g):($13 - 0.5 * $18):($8 > 0 && $12 < 0 ? "
        "sprintf('phi1 %%.0f N', $8) : '') with labels right tc rgb '#2e8b57', \\\n"
        "    '' every ::i::i using ($16 + %.6g):($17 - 0.5 * $19):($9 > 0 && $16 >= 0 ? "
        "sprintf('phi2 %%.0f N', $9) : '') with labels left tc rgb '#2e8b57', \\\n"
        "    '' every ::i::i using ($16 - %.6g):($17 - 0.5 * $19):($9 > 0 && $16 < 0 ? "
        "sprintf('phi2 %%.0f N', $9) : '') with labels right tc rgb '#2e8b57', \\\n"
        "    '' every ::i::i using (0):(%.6g):20:(0) with vectors nohead lw 8 lc rgb '#1f5fa8', "
        "\\\n"
        "    '' every ::i::i using (0):(%.6g):%s:(0) with vectors nohead lw 8 lc rgb '#c0392b', "
        "\\\n"
        "    '' every ::i::i using (%.6g):(%.6g):(%s) with labels left tc rgb '#1f5fa8', \\\n"
        "    '' every ::i::i using (%.6g):(%.6g):(%s) with labels left tc rgb '#c0392b', \\\n"
        "    '' every ::i::i using (%.6g):(%.6g):(%s) with labels left\n"
        "}\n",
        0.01 * l, 0.04 * l, 0.04 * l, 0.04 * l, 0.04 * l, 0.20 * l, 0.11 * l, bar2, tx, 0.20 * l,
        label1, tx, 0.11 * l, label2, tx, 0.30 * l, clock);
    fputs("set output\nreset\n@png_terminal\n@defaults\n", f);
}

static void plot_gait_anim(dsg_gp_script *s, const char *gif, const char *csv, const dsg_row *r)
{
    plot_anim(s, gif, csv, r, 0);
}

const dsg_gait_output dsg_output_gif = {.suffix = ".gif",
                                        .caption = "animation of the optimal gait (real time)",
                                        .from = "_frames.csv",
                                        .plot = plot_gait_anim};

static void plot_track_anim(dsg_gp_script *s, const char *gif, const char *csv, const dsg_row *r)
{
    plot_anim(s, gif, csv, r, 1);
}

const dsg_gait_output dsg_output_track_gif = {
    .suffix = "_track.gif",
    .caption = "animation of the controller settling from its start (real time)",
    .from = "_track_frames.csv",
    .plot = plot_track_anim};
