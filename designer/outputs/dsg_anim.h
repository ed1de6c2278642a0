/* The animations' frames (dsg_out_anim.c) and their drawing into a GIF with libgd
 * (dsg_anim_gd.c). One frame is one row of DSG_AF_COLS numbers, the columns of the frame
 * files (<gait>_frames.csv), every length in metres with the hip at (0, 0). */
#ifndef DSG_ANIM_H
#define DSG_ANIM_H

#include <stddef.h>

enum {
    DSG_AF_FRAME,
    DSG_AF_T,
    DSG_AF_PHASE,
    DSG_AF_Q1,
    DSG_AF_Q2,
    DSG_AF_U1,
    DSG_AF_U2,
    DSG_AF_PHI1,
    DSG_AF_PHI2,
    DSG_AF_KX1, /* leg 1: the rigid part ends at k, the foot is at f */
    DSG_AF_KY1,
    DSG_AF_FX1,
    DSG_AF_FY1,
    DSG_AF_KX2,
    DSG_AF_KY2,
    DSG_AF_FX2,
    DSG_AF_FY2,
    DSG_AF_ARROW1, /* force arrows and torque bars, m */
    DSG_AF_ARROW2,
    DSG_AF_BAR1,
    DSG_AF_BAR2,
    DSG_AF_CYCLE,
    DSG_AF_COLS
};

/* The torque bar at the largest torque, and the force arrow at the largest force, in
 * leg lengths. */
#define DSG_ANIM_BAR 0.45
#define DSG_ANIM_ARROW 0.35

typedef struct {
    const char *title;
    double leg_length, eps; /* the ground is at -leg_length (1 - eps) */
    int track;              /* the controller's start scenario: its clock shows the cycle */
    int actuators;          /* torque bars drawn: 2 (u1, u2) or 1 (u1, as "u") */
} dsg_anim_style;

/* Draws n frames (rows) into DIR/FILE as an animated GIF (DSG_ANIM_WIDTH x DSG_ANIM_HEIGHT,
 * DSG_ANIM_FPS frames per second, looping), written whole or not at all. Returns 0, or -1
 * with a message. */
int dsg_anim_gif(const char *dir, const char *file, const double *rows, int n,
                 const dsg_anim_style *s, char *err, size_t errlen);

#endif
