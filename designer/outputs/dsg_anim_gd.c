/* The animations drawn with libgd: one palette image per frame, the static parts (ground,
 * titles) drawn once and copied, each frame encoded against the previous one (only the
 * changed rectangle), into a temporary file renamed into place. */
#include "dsg_anim.h"

#include <gd.h>
#include <gdfontmb.h>
#include <gdfonts.h>
#include <gdfontt.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "dsg_io.h"
#include "dsg_outputs.h"

enum { WHITE, GROUND, GROUND_LINE, LEG1, LEG2, SPRING, FREE, BLACK, FORCE, AXIS, N_COLOURS };
static const int RGB[N_COLOURS] = {0xffffff, 0xece3cf, 0x7a6a4f, 0x1f5fa8, 0xc0392b,
                                   0xe67e22, 0x777777, 0x000000, 0x2e8b57, 0x999999};

/* World (m) to pixels: y from 0.45 l (top) down to -1.3 l, to scale in x, hip centred. */
typedef struct {
    double s, l;
} view;

static int px(const view *v, double x)
{
    return (int)lround(0.5 * DSG_ANIM_WIDTH + x * v->s);
}

static int py(const view *v, double y)
{
    return (int)lround((0.45 * v->l - y) * v->s);
}

/* A palette image with the colours in RGB's order (every frame shares one colour table). */
static gdImagePtr new_image(int w, int h)
{
    gdImagePtr im = gdImageCreate(w, h);
    for (int k = 0; im && k < N_COLOURS; k++)
        gdImageColorAllocate(im, RGB[k] >> 16, (RGB[k] >> 8) & 0xff, RGB[k] & 0xff);
    return im;
}

static void line(gdImagePtr im, int x0, int y0, int x1, int y1, int width, int colour)
{
    gdImageSetThickness(im, width);
    gdImageLine(im, x0, y0, x1, y1, colour);
    gdImageSetThickness(im, 1);
}

/* Text with its left end at x (align 0) or its right end at x (align 1), centred on y. */
static void text(gdImagePtr im, gdFontPtr font, int x, int y, int align, const char *s, int c)
{
    int w = (int)strlen(s) * font->w;
    int x0 = align ? x - w : x;
    gdImageString(im, font, x0 < 2 ? 2 : x0, y - font->h / 2, (unsigned char *)s, c);
}

static void draw_static(gdImagePtr im, const view *v, const dsg_anim_style *st)
{
    double l = v->l, yg = -l * (1.0 - st->eps);
    gdImageFilledRectangle(im, 0, 0, DSG_ANIM_WIDTH - 1, DSG_ANIM_HEIGHT - 1, WHITE);
    gdImageFilledRectangle(im, 0, py(v, yg), DSG_ANIM_WIDTH - 1, DSG_ANIM_HEIGHT - 1, GROUND);
    line(im, 0, py(v, yg), DSG_ANIM_WIDTH - 1, py(v, yg), 2, GROUND_LINE);
    text(im, gdFontGetMediumBold(), 6, 10, 0, st->title, BLACK);
    char rate[64];
    snprintf(rate, sizeof rate, "real time, %d frames/s", DSG_ANIM_FPS);
    text(im, gdFontGetSmall(), DSG_ANIM_WIDTH - 6, DSG_ANIM_HEIGHT - 10, 1, rate, GROUND_LINE);
    /* The torque bars' zero: the hip's vertical, over the bars' rows. */
    double top = 0.24 * l, bottom = (0.16 - 0.09 * (st->actuators - 1)) * l;
    line(im, px(v, 0.0), py(v, top), px(v, 0.0), py(v, bottom), 1, AXIS);
}

/* A spring free of the ground: dashed from k to f. */
static void dashed(gdImagePtr im, int x0, int y0, int x1, int y1)
{
    double len = hypot(x1 - x0, y1 - y0);
    int n = (int)(len / 9.0) + 1;
    for (int k = 0; k < n; k++) {
        double a = 9.0 * k / len, b = fmin(1.0, (9.0 * k + 5.0) / len);
        line(im, (int)lround(x0 + a * (x1 - x0)), (int)lround(y0 + a * (y1 - y0)),
             (int)lround(x0 + b * (x1 - x0)), (int)lround(y0 + b * (y1 - y0)), 2, FREE);
    }
}

/* Leg j (0, 1): rigid part, spring (loaded on the ground, or free), foot, force arrow up to
 * the foot with its value beside it. */
static void draw_leg(gdImagePtr im, const view *v, const double *r, int j)
{
    const int o = j * (DSG_AF_KX2 - DSG_AF_KX1);
    int kx = px(v, r[DSG_AF_KX1 + o]), ky = py(v, r[DSG_AF_KY1 + o]);
    int fx = px(v, r[DSG_AF_FX1 + o]), fy = py(v, r[DSG_AF_FY1 + o]);
    int colour = j ? LEG2 : LEG1, on = r[DSG_AF_PHI1 + j] > 0.0;
    line(im, px(v, 0.0), py(v, 0.0), kx, ky, 7, colour);
    if (on)
        line(im, kx, ky, fx, fy, 4, SPRING);
    else
        dashed(im, kx, ky, fx, fy);
    gdImageFilledEllipse(im, fx, fy, 9, 9, on ? colour : WHITE);
    if (!on) {
        gdImageEllipse(im, fx, fy, 9, 9, colour);
        gdImageEllipse(im, fx, fy, 8, 8, colour);
    }
    double a = r[DSG_AF_ARROW1 + j];
    if (!(a > 0.0))
        return;
    int tail = py(v, r[DSG_AF_FY1 + o] - a), head = fy + 5;
    line(im, fx, tail, fx, head + 8, 3, FORCE);
    gdPoint tip[3] = {{fx, head}, {fx - 5, head + 11}, {fx + 5, head + 11}};
    gdImageFilledPolygon(im, tip, 3, FORCE);
    char s[48];
    snprintf(s, sizeof s, "phi%d %.0f N", j + 1, r[DSG_AF_PHI1 + j]);
    int right = r[DSG_AF_FX1 + o] < 0.0, y = (tail + head) / 2;
    text(im, gdFontGetSmall(), right ? fx - 8 : fx + 8, y, right, s, FORCE);
}

/* The clock and the torque bars, each bar's label ending left of the longest bar. */
static void draw_readout(gdImagePtr im, const view *v, const double *r, const dsg_anim_style *st)
{
    char s[96];
    if (st->track)
        snprintf(s, sizeof s, "t = %5.2f s   cycle %2d   oscillator phase %.2f", r[DSG_AF_T],
                 (int)r[DSG_AF_CYCLE] + 1, r[DSG_AF_PHASE]);
    else
        snprintf(s, sizeof s, "t = %5.2f s   phase %.2f of the cycle", r[DSG_AF_T],
                 r[DSG_AF_PHASE]);
    text(im, gdFontGetSmall(), 6, py(v, 0.30 * v->l), 0, s, BLACK);
    int label_end = px(v, -DSG_ANIM_BAR * v->l) - 8;
    for (int a = 0; a < st->actuators; a++) {
        int y = py(v, (0.20 - 0.09 * a) * v->l), colour = a ? LEG2 : LEG1;
        line(im, px(v, 0.0), y, px(v, r[DSG_AF_BAR1 + a]), y, 8, colour);
        if (st->actuators == 1)
            snprintf(s, sizeof s, "torque u %+.1f N m", r[DSG_AF_U1]);
        else
            snprintf(s, sizeof s, "torque u%d %+.1f N m", a + 1, r[DSG_AF_U1 + a]);
        gdFontPtr font = gdFontGetSmall();
        if ((int)strlen(s) * font->w > label_end - 2) /* a torque of many digits */
            font = gdFontGetTiny();
        text(im, font, label_end, y, 1, s, colour);
    }
}

static void draw_frame(gdImagePtr im, gdImagePtr base, const view *v, const double *r,
                       const dsg_anim_style *st)
{
    /* Both palette images of one size and colour table: a copy of the pixel rows. */
    for (int y = 0; y < DSG_ANIM_HEIGHT; y++)
        memcpy(im->pixels[y], base->pixels[y], DSG_ANIM_WIDTH);
    for (int j = 0; j < 2; j++)
        draw_leg(im, v, r, j);
    gdImageFilledEllipse(im, px(v, 0.0), py(v, 0.0), 13, 13, BLACK);
    draw_readout(im, v, r, st);
}

/* The rectangle in which cur differs from prev (the whole image without prev): 0, or 1
 * when nothing changed. */
static int changed(gdImagePtr cur, gdImagePtr prev, int box[4])
{
    int x0 = 0, y0 = 0, x1 = DSG_ANIM_WIDTH - 1, y1 = DSG_ANIM_HEIGHT - 1;
    if (prev) {
        while (y0 <= y1 && memcmp(cur->pixels[y0], prev->pixels[y0], DSG_ANIM_WIDTH) == 0)
            y0++;
        if (y0 > y1)
            return 1;
        while (memcmp(cur->pixels[y1], prev->pixels[y1], DSG_ANIM_WIDTH) == 0)
            y1--;
        x0 = DSG_ANIM_WIDTH;
        x1 = -1;
        for (int y = y0; y <= y1; y++) {
            const unsigned char *a = cur->pixels[y], *b = prev->pixels[y];
            int l = 0, r = DSG_ANIM_WIDTH - 1;
            while (l < x0 && a[l] == b[l])
                l++;
            x0 = l < x0 ? l : x0;
            while (r > x1 && a[r] == b[r])
                r--;
            x1 = r > x1 ? r : x1;
        }
    }
    box[0] = x0;
    box[1] = y0;
    box[2] = x1 - x0 + 1;
    box[3] = y1 - y0 + 1;
    return 0;
}

/* Frame k: only the rectangle that changed, encoded at its offset over the last frame
 * (libgd's own differencing copies the image pixel by pixel, most of a frame's time). */
static int add_frame(gdImagePtr cur, gdImagePtr prev, FILE *f)
{
    int box[4] = {0, 0, 1, 1};
    if (changed(cur, prev, box) && prev) /* a frame like the last: one pixel of it */
        box[0] = box[1] = 0;
    gdImagePtr sub = new_image(box[2], box[3]);
    if (!sub)
        return -1;
    for (int y = 0; y < box[3]; y++)
        memcpy(sub->pixels[y], cur->pixels[box[1] + y] + box[0], (size_t)box[2]);
    gdImageGifAnimAdd(sub, f, 0, box[0], box[1], 100 / DSG_ANIM_FPS, gdDisposalNone, NULL);
    gdImageDestroy(sub);
    return 0;
}

int dsg_anim_gif(const char *dir, const char *file, const double *rows, int n,
                 const dsg_anim_style *st, char *err, size_t errlen)
{
    view v = {.s = DSG_ANIM_HEIGHT / (1.75 * st->leg_length), .l = st->leg_length};
    gdImagePtr base = new_image(DSG_ANIM_WIDTH, DSG_ANIM_HEIGHT);
    gdImagePtr im[2] = {new_image(DSG_ANIM_WIDTH, DSG_ANIM_HEIGHT),
                        new_image(DSG_ANIM_WIDTH, DSG_ANIM_HEIGHT)};
    dsg_afile af = {0};
    int rc = -1;
    if (!base || !im[0] || !im[1]) {
        snprintf(err, errlen, "out of memory for %s", file);
        goto done;
    }
    if (n < 1) {
        snprintf(err, errlen, "no frames for %s", file);
        goto done;
    }
    if (dsg_afile_open(&af, dir, file, err, errlen))
        goto done;
    draw_static(base, &v, st);
    for (int k = 0; k < n; k++) {
        gdImagePtr cur = im[k & 1], prev = k ? im[(k - 1) & 1] : NULL;
        draw_frame(cur, base, &v, rows + (size_t)k * DSG_AF_COLS, st);
        if (k == 0)
            gdImageGifAnimBegin(cur, af.f, 1, 0);
        if (add_frame(cur, prev, af.f)) {
            snprintf(err, errlen, "out of memory for %s", file);
            goto done;
        }
    }
    gdImageGifAnimEnd(af.f);
    rc = dsg_afile_commit(&af, err, errlen);
    af.f = NULL;
done:
    if (rc && af.f)
        dsg_afile_abort(&af);
    for (int k = 0; k < 2; k++)
        if (im[k])
            gdImageDestroy(im[k]);
    if (base)
        gdImageDestroy(base);
    return rc;
}
