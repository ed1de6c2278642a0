/* The paper's Figure 1 for the library's data: (a) the leg angle over one cycle of each
 * gait, (b) the normal contact force against the leg angle, drawn from contact_forces.csv,
 * and (c) the four natural frequencies of each gait, drawn from frequencies.csv. */
#include <math.h>
#include <string.h>

#include "dsg_io.h"
#include "dsg_lib_figures_impl.h"

/* Figure 1(b) data: the exact normal force phi(q) of every gait with contact. */
static int write_forces(const dsg_library_result *r, int head, const char *dir, const char *file,
                        char *err, size_t errlen)
{
    (void)head;
    const dsg_config *cfg = r->cfg;
    dsg_afile af = {0};
    if (dsg_afile_open(&af, dir, file, err, errlen))
        return -1;
    double amax = 0.0;
    fputs("q", af.f);
    for (int i = 0; i < cfg->n_gaits; i++) {
        fprintf(af.f, ",%s", cfg->gaits[i].name);
        amax = fmax(amax, cfg->gaits[i].contact.alpha);
    }
    fputc('\n', af.f);
    enum { N = 800 };
    for (int k = 0; k <= N; k++) {
        double q = -amax + 2.0 * amax * k / N;
        dsg_put_num(af.f, q);
        for (int i = 0; i < cfg->n_gaits; i++) {
            const dyn_contact *c = &cfg->gaits[i].contact;
            fputc(',', af.f);
            dsg_put_num(af.f, fabs(q) <= c->alpha ? dyn_contact_force(c, q) : NAN);
        }
        fputc('\n', af.f);
    }
    return dsg_afile_commit(&af, err, errlen);
}

const dsg_library_output dsg_lib_forces_csv = {
    .name = "contact_forces.csv", .stage = DSG_LIB_PLOT_DATA, .write = write_forces};

/* Figure 1(c) data: the four frequencies of every gait. */
static int write_frequencies(const dsg_library_result *r, int head, const char *dir,
                             const char *file, char *err, size_t errlen)
{
    (void)head;
    const dsg_config *cfg = r->cfg;
    dsg_afile af = {0};
    if (dsg_afile_open(&af, dir, file, err, errlen))
        return -1;
    fputs("gait,omega_lin,omega_ql,omega_nl,omega_opt\n", af.f);
    for (int i = 0; i < cfg->n_gaits; i++) {
        const dsg_row *w = &r->rows[i];
        fprintf(af.f, "%s", cfg->gaits[i].name);
        const double v[] = {w->omega_lin, w->omega_ql, w->omega_nl, w->omega_opt};
        for (int k = 0; k < 4; k++) {
            fputc(',', af.f);
            dsg_put_num(af.f, v[k]);
        }
        fputc('\n', af.f);
    }
    return dsg_afile_commit(&af, err, errlen);
}

const dsg_library_output dsg_lib_frequencies_csv = {
    .name = "frequencies.csv", .stage = DSG_LIB_PLOT_DATA, .write = write_frequencies};

static int any_solved(const dsg_library_result *r, int head)
{
    (void)head;
    int any = 0;
    for (int i = 0; i < r->cfg->n_gaits; i++)
        any |= dsg_lib_plotted(r, i);
    return any;
}

/* 1(a): walking (solid) against jogging (dashed), a gait's cycle from its <gait>.csv. */
static void plot_angle(dsg_gp_script *l, const dsg_library_result *r, int head, const char *file)
{
    (void)head;
    const dsg_config *cfg = r->cfg;
    FILE *f = l->f;
    fputs("\n# Figure 1(a): leg angle over one cycle, walking (solid) against jogging "
          "(dashed): the walking cycles last longer\n",
          f);
    dsg_gp_output(l, file);
    int n_solved = 0;
    for (int i = 0; i < cfg->n_gaits; i++)
        n_solved += dsg_lib_plotted(r, i);
    int stride = dsg_lib_stride(n_solved);
    dsg_lib_title(f, "Leg angle over one cycle of the optimal gait", stride, n_solved);
    fputs("set xlabel 't (s)'\nset ylabel 'q1 (rad)'\nset key outside right\nplot ", f);
    int first = 1;
    for (int i = 0, j = 0; i < cfg->n_gaits; i++) {
        if (!dsg_lib_plotted(r, i) || j++ % stride != 0)
            continue;
        char csv[DSG_NAME_MAX + 8];
        snprintf(csv, sizeof csv, "%s.csv", cfg->gaits[i].name);
        dsg_lib_next_curve(f, &first);
        dsg_gp_quoted(f, csv);
        fprintf(f, " using 1:2 with lines lw 2 lc %d dt %d title ", dsg_lib_colour(cfg, i),
                cfg->gaits[i].contact.type == DYN_GAIT_JOGGING ? 2 : 1);
        dsg_gp_quoted(f, cfg->gaits[i].name);
    }
    fputs("\nunset title\n", f);
}

const dsg_library_output dsg_lib_fig1a_png = {
    .name = "fig1a_angle.png",
    .caption = "Figure 1(a): leg angle over one cycle of the optimal gait, walking (solid) "
               "against jogging (dashed)",
    .stage = DSG_LIB_IMAGE,
    .has = any_solved,
    .needs = "a solved gait",
    .plot = plot_angle};

/* The curve of gait j's force in column j + 2 of contact_forces.csv. */
static void force_curve(FILE *f, const dsg_config *cfg, int j, int colour, int dash, int *first)
{
    dsg_lib_next_curve(f, first);
    fprintf(f, "'%s' using 1:%d with lines lw 2 lc %d dt %d title ", dsg_lib_forces_csv.name, j + 2,
            colour, dash);
    dsg_gp_quoted(f, cfg->gaits[j].name);
}

/* 1(b): one colour per walking gait and its equal-area partners. */
static void plot_force(dsg_gp_script *l, const dsg_library_result *r, int head, const char *file)
{
    (void)head;
    const dsg_config *cfg = r->cfg;
    FILE *f = l->f;
    fputs("\n# Figure 1(b): normal contact force against leg angle; each walking gait "
          "(solid) with its equal-area jogging partner (dashed)\n",
          f);
    dsg_gp_output(l, file);
    /* Every gait with contact is a curve; a walking gait and its partners are drawn or not
     * together, as are the unpaired jogging gaits one by one. */
    int n_contact = 0, group = 0;
    for (int i = 0; i < cfg->n_gaits; i++)
        n_contact += cfg->gaits[i].contact.type != DYN_GAIT_FREE;
    int stride = dsg_lib_stride(n_contact);
    dsg_lib_title(f, "Normal contact force of the exact model (equal areas per colour)", stride,
                  n_contact);
    fputs("set xlabel 'q (rad)'\nset ylabel 'phi (N)'\nset key outside right\nplot ", f);
    int first = 1;
    for (int i = 0; i < cfg->n_gaits; i++) {
        const dsg_gait *g = &cfg->gaits[i];
        if (g->contact.type != DYN_GAIT_WALKING || group++ % stride != 0)
            continue;
        for (int j = 0; j < cfg->n_gaits; j++)
            if (j == i || strcmp(cfg->gaits[j].match, g->name) == 0)
                force_curve(f, cfg, j, dsg_lib_colour(cfg, i), j == i ? 1 : 2, &first);
    }
    for (int j = 0; j < cfg->n_gaits; j++) {
        /* Jogging gaits with their own gamma, not paired with a walking gait. */
        const dsg_gait *h = &cfg->gaits[j];
        if (h->contact.type != DYN_GAIT_JOGGING || h->match[0] || group++ % stride != 0)
            continue;
        force_curve(f, cfg, j, dsg_lib_colour(cfg, j), 3, &first);
    }
    if (first)
        fputs("0 notitle", f);
    fputs("\nunset title\n", f);
}

const dsg_library_output dsg_lib_fig1b_png = {
    .name = "fig1b_force.png",
    .caption = "Figure 1(b): normal contact force of the exact model against leg angle; each "
               "walking gait (solid) with its equal-area jogging partner (dashed)",
    .stage = DSG_LIB_IMAGE,
    .plot = plot_force};

static int any_frequency(const dsg_library_result *r, int head)
{
    (void)head;
    double lo, hi;
    dsg_lib_frequency_range(r, &lo, &hi);
    return isfinite(lo);
}

/* The columns of frequencies.csv some gait has (gnuplot rejects an all-NaN histogram
 * column), as bars. */
static void frequency_bars(FILE *f, const dsg_library_result *r)
{
    static const char *const names[4] = {"omega_lin", "omega_ql", "omega_nl", "omega_opt"};
    int first_col = 1;
    for (int k = 0; k < 4; k++) {
        int any = 0;
        for (int i = 0; i < r->cfg->n_gaits; i++) {
            const dsg_row *w = &r->rows[i];
            const double v[] = {w->omega_lin, w->omega_ql, w->omega_nl, w->omega_opt};
            any |= isfinite(v[k]);
        }
        if (!any)
            continue;
        fprintf(f, "%s'%s' using %d%s title '%s'", first_col ? "" : ", ",
                dsg_lib_frequencies_csv.name, k + 2, first_col ? ":xtic(1)" : "", names[k]);
        first_col = 0;
    }
}

/* 1(c): grouped bars from zero, so that a bar's height is its frequency (a range cut to the
 * differences made a 6 % shift look like 75 %). */
static void plot_frequencies(dsg_gp_script *l, const dsg_library_result *r, int head,
                             const char *file)
{
    (void)head;
    FILE *f = l->f;
    double lo, hi;
    dsg_lib_frequency_range(r, &lo, &hi);
    fputs("\n# Figure 1(c): the four natural frequencies of each gait\n", f);
    dsg_gp_output(l, file);
    fprintf(f,
            "set title 'Natural frequency: linear, quasi-linear, simulated, optimal'\n"
            "set style data histograms\nset style histogram clustered gap 1\n"
            "set style fill solid 0.8 border -1\nset boxwidth 0.9\n"
            "set xtics rotate by -30\nset xlabel ''\nset ylabel 'omega (rad/s)'\n"
            "set yrange [0:%.6g]\nset key outside right\nplot ",
            1.08 * hi);
    frequency_bars(f, r);
    fputs("\nunset title\nset style data lines\nset xtics norotate\nset yrange [*:*]\n"
          "set style fill empty\n",
          f);
}

const dsg_library_output dsg_lib_fig1c_png = {
    .name = "fig1c_frequencies.png",
    .caption = "Figure 1(c): natural frequency of each gait: linear, quasi-linear, simulated "
               "(omega_nl) and optimal",
    .stage = DSG_LIB_IMAGE,
    .has = any_frequency,
    .needs = "a gait with a finite natural frequency",
    .plot = plot_frequencies};
