#include "dsg_plot.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "dsg_io.h"

enum { MAX_PLOTS = 4096 };

/* The PNG files the script draws, to be renamed into place after gnuplot succeeds. */
typedef struct {
    char (*names)[DSG_NAME_MAX + 32];
    int n;
} png_list;

static void png_add(png_list *l, const char *name)
{
    if (l->n < MAX_PLOTS)
        snprintf(l->names[l->n++], sizeof l->names[0], "%s", name);
}

static int solved(const dsg_row *r, const int *done, int i)
{
    return done[i] && isfinite(r[i].T_opt);
}

/* Figure 1(b) data: the exact normal force phi(q) of every gait with contact. */
static int write_forces(const char *dir, const dsg_config *cfg, char *err, size_t errlen)
{
    dsg_afile af = {0};
    if (dsg_afile_open(&af, dir, "contact_forces.csv", err, errlen))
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

/* Figure 1(c) data: the four frequencies of every gait. */
static int write_frequencies(const char *dir, const dsg_config *cfg, const dsg_row *rows, char *err,
                             size_t errlen)
{
    dsg_afile af = {0};
    if (dsg_afile_open(&af, dir, "frequencies.csv", err, errlen))
        return -1;
    fputs("gait,omega_lin,omega_ql,omega_nl,omega_opt\n", af.f);
    for (int i = 0; i < cfg->n_gaits; i++) {
        const dsg_row *r = &rows[i];
        fprintf(af.f, "%s", cfg->gaits[i].name);
        const double v[] = {r->omega_lin, r->omega_ql, r->omega_nl, r->omega_opt};
        for (int k = 0; k < 4; k++) {
            fputc(',', af.f);
            dsg_put_num(af.f, v[k]);
        }
        fputc('\n', af.f);
    }
    return dsg_afile_commit(&af, err, errlen);
}

/* Sweep data: the frequencies against the fastest-varying swept value, per entry. */
static int write_sweep(const char *dir, const dsg_config *cfg, const dsg_row *rows, int first,
                       int last, char *err, size_t errlen)
{
    char file[DSG_NAME_MAX + 32];
    snprintf(file, sizeof file, "sweep_%s.csv", cfg->gaits[first].base);
    dsg_afile af = {0};
    if (dsg_afile_open(&af, dir, file, err, errlen))
        return -1;
    fprintf(af.f, "%s,omega_lin,omega_ql,omega_nl,omega_opt,effort_rms\n",
            cfg->gaits[first].sweep_key);
    for (int i = first; i <= last; i++) {
        const dsg_row *r = &rows[i];
        const double v[] = {cfg->gaits[i].sweep_value,
                            r->omega_lin,
                            r->omega_ql,
                            r->omega_nl,
                            r->omega_opt,
                            r->effort_rms};
        for (int k = 0; k < 6; k++) {
            if (k)
                fputc(',', af.f);
            dsg_put_num(af.f, v[k]);
        }
        fputc('\n', af.f);
    }
    return dsg_afile_commit(&af, err, errlen);
}

/* gnuplot single-quoted string: doubles any quote. */
static void quoted(FILE *f, const char *s)
{
    fputc('\'', f);
    for (; *s; s++) {
        if (*s == '\'')
            fputc('\'', f);
        fputc(*s, f);
    }
    fputc('\'', f);
}

static void set_output(FILE *f, png_list *l, const char *png)
{
    fputs("set output prefix.", f);
    quoted(f, png);
    fputc('\n', f);
    png_add(l, png);
}

/* A page of `rows` panels stacked under one title, keys inside at the top right. */
static void multiplot(FILE *f, png_list *l, const char *png, int rows, const char *title)
{
    set_output(f, l, png);
    fprintf(f, "set multiplot layout %d,1 title ", rows);
    quoted(f, title);
    fputs("\nset key inside right top\n", f);
}

static void script_figure1(FILE *f, png_list *l, const dsg_config *cfg, const dsg_row *rows,
                           const int *done)
{
    int any = 0;
    for (int i = 0; i < cfg->n_gaits; i++)
        any |= solved(rows, done, i);
    if (any) {
        fputs("\n# Figure 1(a): leg angle over one cycle, walking (solid) against jogging "
              "(dashed): the walking cycles last longer\n",
              f);
        set_output(f, l, "fig1a_angle.png");
        fputs("set title 'Leg angle over one cycle of the optimal gait'\n"
              "set xlabel 't (s)'\nset ylabel 'q1 (rad)'\nset key outside right\nplot ",
              f);
        int first = 1;
        for (int i = 0; i < cfg->n_gaits; i++) {
            if (!solved(rows, done, i))
                continue;
            char csv[DSG_NAME_MAX + 8];
            snprintf(csv, sizeof csv, "%s.csv", cfg->gaits[i].name);
            fputs(first ? "" : ", \\\n     ", f);
            quoted(f, csv);
            fprintf(f, " using 1:2 with lines lw 2 dt %d title ",
                    cfg->gaits[i].contact.type == DYN_GAIT_JOGGING ? 2 : 1);
            quoted(f, cfg->gaits[i].name);
            first = 0;
        }
        fputs("\nunset title\n", f);
    }

    /* 1(b): one colour per walking gait and its equal-area partners. */
    fputs("\n# Figure 1(b): normal contact force against leg angle; each walking gait "
          "(solid) with its equal-area jogging partner (dashed)\n",
          f);
    set_output(f, l, "fig1b_force.png");
    fputs("set title 'Normal contact force of the exact model (equal areas per colour)'\n"
          "set xlabel 'q (rad)'\nset ylabel 'phi (N)'\nset key outside right\nplot ",
          f);
    int first = 1, colour = 0;
    for (int i = 0; i < cfg->n_gaits; i++) {
        const dsg_gait *g = &cfg->gaits[i];
        if (g->contact.type != DYN_GAIT_WALKING)
            continue;
        colour++;
        for (int j = 0; j < cfg->n_gaits; j++) {
            const dsg_gait *h = &cfg->gaits[j];
            if (j != i && strcmp(h->match, g->name) != 0)
                continue;
            fputs(first ? "" : ", \\\n     ", f);
            fprintf(f, "'contact_forces.csv' using 1:%d with lines lw 2 lc %d dt %d title ", j + 2,
                    colour, j == i ? 1 : 2);
            quoted(f, h->name);
            first = 0;
        }
    }
    for (int j = 0; j < cfg->n_gaits; j++) {
        /* Jogging gaits with their own gamma, not paired with a walking gait. */
        const dsg_gait *h = &cfg->gaits[j];
        if (h->contact.type != DYN_GAIT_JOGGING || h->match[0])
            continue;
        fputs(first ? "" : ", \\\n     ", f);
        fprintf(f, "'contact_forces.csv' using 1:%d with lines lw 2 dt 3 title ", j + 2);
        quoted(f, h->name);
        first = 0;
    }
    if (first)
        fputs("0 notitle", f);
    fputs("\nunset title\n", f);

    /* 1(c): grouped bars, on a range that shows the differences. */
    double lo = INFINITY, hi = -INFINITY;
    for (int i = 0; i < cfg->n_gaits; i++) {
        const double v[] = {rows[i].omega_lin, rows[i].omega_ql, rows[i].omega_nl,
                            rows[i].omega_opt};
        for (int k = 0; k < 4; k++)
            if (isfinite(v[k])) {
                lo = fmin(lo, v[k]);
                hi = fmax(hi, v[k]);
            }
    }
    if (!isfinite(lo))
        return;
    double pad = 0.15 * (hi - lo) + 1e-3 * hi;
    fputs("\n# Figure 1(c): the four natural frequencies of each gait\n", f);
    set_output(f, l, "fig1c_frequencies.png");
    fprintf(f,
            "set title 'Natural frequency: linear, quasi-linear, simulated, optimal'\n"
            "set style data histograms\nset style histogram clustered gap 1\n"
            "set style fill solid 0.8 border -1\nset boxwidth 0.9\n"
            "set xtics rotate by -30\nset xlabel ''\nset ylabel 'omega (rad/s)'\n"
            "set yrange [%.6g:%.6g]\nset key outside right\nplot ",
            lo - pad, hi + pad);
    /* Only the frequencies some gait has (gnuplot rejects an all-NaN histogram column). */
    static const char *const names[4] = {"omega_lin", "omega_ql", "omega_nl", "omega_opt"};
    int first_col = 1;
    for (int k = 0; k < 4; k++) {
        int any = 0;
        for (int i = 0; i < cfg->n_gaits; i++) {
            const double v[] = {rows[i].omega_lin, rows[i].omega_ql, rows[i].omega_nl,
                                rows[i].omega_opt};
            any |= isfinite(v[k]);
        }
        if (!any)
            continue;
        fprintf(f, "%s'frequencies.csv' using %d%s title '%s'", first_col ? "" : ", ", k + 2,
                first_col ? ":xtic(1)" : "", names[k]);
        first_col = 0;
    }
    fputs("\nunset title\nset style data lines\nset xtics norotate\nset yrange [*:*]\n"
          "set style fill empty\n",
          f);
}

static void script_gait(FILE *f, png_list *l, const dsg_gait *g, const dsg_row *r)
{
    char png[DSG_NAME_MAX + 32], csv[DSG_NAME_MAX + 32];
    snprintf(png, sizeof png, "%s_cycle.png", g->name);
    snprintf(csv, sizeof csv, "%s.csv", g->name);
    fprintf(f, "\n# %s: one cycle of the optimal gait\n", g->name);
    multiplot(f, l, png, 3, g->name);
    /* Angles, velocities, torques: columns 2-3, 4-5, 6-7 of the gait's file. */
    static const struct {
        const char *ylabel, *name;
    } panel[3] = {{"q (rad)", "q"}, {"dq/dt (rad/s)", "dq"}, {"u (N m)", "u"}};
    for (int k = 0; k < 3; k++) {
        fprintf(f, "set xlabel '%s'\nset ylabel '%s'\nplot ", k == 2 ? "t (s)" : "",
                panel[k].ylabel);
        quoted(f, csv);
        fprintf(f,
                " using 1:%d with lines lw 2 title '%s1', '' using 1:%d with lines lw 2 title "
                "'%s2'\n",
                2 + 2 * k, panel[k].name, 3 + 2 * k, panel[k].name);
    }
    fputs("unset multiplot\n", f);
    if (r->track_sim_cycles <= 0)
        return;
    snprintf(png, sizeof png, "%s_track.png", g->name);
    snprintf(csv, sizeof csv, "%s_track_cycles.csv", g->name);
    fprintf(f, "\n# %s: the entrainment controller settling from q = (0.1, -0.1)\n", g->name);
    multiplot(f, l, png, 2, g->name);
    fprintf(
        f,
        "set xlabel ''\nset ylabel 'period (s)'\nplot %.10g with lines dt 2 lw 1 title 'T_opt', ",
        r->T_opt);
    quoted(f, csv);
    fprintf(f,
            " using 1:3 with linespoints lw 2 title 'cycle period'\n"
            "set xlabel 'cycle'\nset ylabel 'RMS |q - q_ref| (rad)'\nset logscale y\n"
            "plot %.10g with lines dt 2 lw 1 title '2%% of alpha', ",
            0.02 * g->contact.alpha);
    quoted(f, csv);
    fputs(" using 1:4 with linespoints lw 2 title 'tracking error'\nunset logscale y\n"
          "unset multiplot\n",
          f);
}

static void script_sweep(FILE *f, png_list *l, const dsg_gait *g)
{
    char png[DSG_NAME_MAX + 32], csv[DSG_NAME_MAX + 32];
    snprintf(png, sizeof png, "sweep_%s.png", g->base);
    snprintf(csv, sizeof csv, "sweep_%s.csv", g->base);
    fprintf(f, "\n# sweep %s: the frequencies against %s\n", g->base, g->sweep_key);
    set_output(f, l, png);
    fputs("set title ", f);
    quoted(f, g->base);
    fputs("\nset xlabel ", f);
    quoted(f, g->sweep_key);
    fputs("\nset ylabel 'omega (rad/s)'\nset key outside right\nplot ", f);
    quoted(f, csv);
    fputs(" using 1:2 with linespoints lw 2 title 'omega_lin', '' using 1:3 with linespoints "
          "lw 2 title 'omega_ql', \\\n     '' using 1:4 with linespoints lw 2 title "
          "'omega_nl', '' using 1:5 with linespoints lw 2 title 'omega_opt'\nunset title\n",
          f);
}

/* 1 when gnuplot is on the PATH. */
static int have_gnuplot(void)
{
    const char *path = getenv("PATH");
    if (!path)
        return 0;
    char buf[4096];
    snprintf(buf, sizeof buf, "%s", path);
    for (char *save = NULL, *d = strtok_r(buf, ":", &save); d; d = strtok_r(NULL, ":", &save)) {
        char p[4200];
        snprintf(p, sizeof p, "%s/gnuplot", *d ? d : ".");
        if (access(p, X_OK) == 0)
            return 1;
    }
    return 0;
}

/* Runs gnuplot on the script in dir with the temporary prefix; its output goes to log. */
static int run_gnuplot(const char *dir, const char *prefix, const char *log)
{
    pid_t pid = fork();
    if (pid < 0)
        return -1;
    if (pid == 0) {
        if (chdir(dir) != 0)
            _exit(126);
        int fd = open(log, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (fd >= 0) {
            dup2(fd, 1);
            dup2(fd, 2);
            close(fd);
        }
        char arg[256];
        snprintf(arg, sizeof arg, "prefix='%s'", prefix);
        execlp("gnuplot", "gnuplot", "-e", arg, "plots.gp", (char *)NULL);
        _exit(127);
    }
    int status;
    while (waitpid(pid, &status, 0) < 0)
        if (errno != EINTR)
            return -1;
    return WIFEXITED(status) && WEXITSTATUS(status) == 0 ? 0 : -1;
}

int dsg_plot_library(const char *dir, const dsg_config *cfg, const dsg_row *rows, const int *done,
                     FILE *msg, char *err, size_t errlen)
{
    if (write_forces(dir, cfg, err, errlen) || write_frequencies(dir, cfg, rows, err, errlen))
        return -1;
    for (int i = 0; i < cfg->n_gaits; i++) {
        const dsg_gait *g = &cfg->gaits[i];
        if (g->sweep_total > 1 && g->sweep_index == 0 && i + g->sweep_total <= cfg->n_gaits &&
            write_sweep(dir, cfg, rows, i, i + g->sweep_total - 1, err, errlen))
            return -1;
    }
    png_list l = {.names = calloc(MAX_PLOTS, sizeof *l.names)};
    /* Plotted: the gaits whose trajectory file this run wrote (a failed solve has none). */
    int *have = calloc((size_t)(cfg->n_gaits ? cfg->n_gaits : 1), sizeof *have);
    if (!l.names || !have) {
        free(l.names);
        free(have);
        snprintf(err, errlen, "out of memory for the plot list");
        return -1;
    }
    for (int i = 0; i < cfg->n_gaits; i++) {
        char p[2048];
        snprintf(p, sizeof p, "%s/%s.csv", dir, cfg->gaits[i].name);
        have[i] = done[i] && access(p, R_OK) == 0;
    }
    done = have;
    dsg_afile af = {0};
    if (dsg_afile_open(&af, dir, "plots.gp", err, errlen)) {
        free(l.names);
        free(have);
        return -1;
    }
    FILE *f = af.f;
    fprintf(f,
            "# Plots of the gait library '%s', written by gaitdesign: run `gnuplot plots.gp`\n"
            "# in this directory to redraw them (it reads the CSV files next to it).\n"
            "if (!exists('prefix')) prefix = ''\n"
            "set terminal pngcairo size 1000,650 noenhanced font 'sans,11'\n"
            "set datafile separator ','\nset grid\nset style data lines\n",
            cfg->library);
    script_figure1(f, &l, cfg, rows, done);
    for (int i = 0; i < cfg->n_gaits; i++)
        if (solved(rows, done, i))
            script_gait(f, &l, &cfg->gaits[i], &rows[i]);
    for (int i = 0; i < cfg->n_gaits; i++)
        if (cfg->gaits[i].sweep_total > 1 && cfg->gaits[i].sweep_index == 0)
            script_sweep(f, &l, &cfg->gaits[i]);
    fputs("set output\n", f);
    free(have);
    if (dsg_afile_commit(&af, err, errlen)) {
        free(l.names);
        return -1;
    }
    if (!have_gnuplot()) {
        if (msg)
            fprintf(msg,
                    "gaitdesign: gnuplot is not installed: wrote the plot data and %s/plots.gp "
                    "(run `gnuplot plots.gp` there to draw them)\n",
                    dir);
        free(l.names);
        return 1;
    }
    char prefix[64], log[96];
    snprintf(prefix, sizeof prefix, ".gd-tmp-%ld-", (long)getpid());
    snprintf(log, sizeof log, "%sgnuplot.log", prefix);
    int st = run_gnuplot(dir, prefix, log);
    char path[2048], tmp[2048];
    for (int k = 0; k < l.n; k++) {
        snprintf(tmp, sizeof tmp, "%s/%s%s", dir, prefix, l.names[k]);
        snprintf(path, sizeof path, "%s/%s", dir, l.names[k]);
        struct stat sb;
        if (st == 0 && stat(tmp, &sb) == 0 && sb.st_size > 0) {
            if (rename(tmp, path) != 0)
                st = -1;
        } else {
            unlink(tmp);
            st = -1;
        }
    }
    snprintf(tmp, sizeof tmp, "%s/%s", dir, log);
    if (st) {
        /* gnuplot's first complaint, for the message. */
        FILE *lf = fopen(tmp, "r");
        char line[200] = "";
        while (lf && fgets(line, sizeof line, lf) && strspn(line, " \t\n^") == strlen(line))
            ;
        if (lf)
            fclose(lf);
        line[strcspn(line, "\n")] = '\0';
        snprintf(err, errlen, "gnuplot failed on %s/plots.gp%s%s", dir, line[0] ? ": " : "", line);
    }
    unlink(tmp);
    free(l.names);
    return st ? -1 : 0;
}
