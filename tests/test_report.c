/* The report page and the animations of a run, checked from outside: the page of the
 * built-in library loaded by a real headless chromium from the file system (every image
 * decoded, every link a file of the directory, one table row per gait, a screenshot in
 * this test's directory), the GIF files parsed block by block (signature, logical screen,
 * frames and their delay) and their first frames decoded by libgd, a failing gait marked in
 * the page with no stale animation left, and a run without gnuplot whose page says the
 * plots are missing, shows the animations (drawn without it) and lists the data; the
 * library's own files (dsg_library_outputs): every one produced by a library with what it
 * needs, absent only for a reason, and shown or listed by the page exactly when there.
 * Usage: test_report GAITDESIGN (the binary); GD_TEST_DIR is where the runs go. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmocka.h>
#include <gd.h>

#include "dsg_anim.h"
#include "dsg_config.h"
#include "dsg_library_outputs.h"
#include "dsg_outputs.h"

static const char *gaitdesign; /* the binary under test */
enum { BUILTIN_CYCLES = 3 };   /* animation.cycles by default */
static char chromium[1024];    /* "" when not installed */

/* ---- helpers ---- */

static int sh(const char *fmt, ...)
{
    char cmd[8192];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(cmd, sizeof cmd, fmt, ap);
    va_end(ap);
    int st = system(cmd);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static int exists(const char *dir, const char *file)
{
    char p[4096];
    struct stat sb;
    snprintf(p, sizeof p, "%s/%s", dir, file);
    return stat(p, &sb) == 0 && S_ISREG(sb.st_mode);
}

/* The whole of a file, NUL-terminated (free it); NULL when it cannot be read. */
static char *read_file(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *s = n >= 0 ? malloc((size_t)n + 1) : NULL;
    if (s && fread(s, 1, (size_t)n, f) != (size_t)n) {
        free(s);
        s = NULL;
    }
    fclose(f);
    if (s) {
        s[n] = '\0';
        if (len)
            *len = (size_t)n;
    }
    return s;
}

static char *slurp(const char *dir, const char *file, size_t *len)
{
    char p[4096];
    snprintf(p, sizeof p, "%s/%s", dir, file);
    return read_file(p, len);
}

static void find_chromium(void)
{
    FILE *p = popen("command -v chromium || command -v chromium-browser", "r");
    chromium[0] = '\0';
    if (p) {
        if (fgets(chromium, sizeof chromium, p))
            chromium[strcspn(chromium, "\n")] = '\0';
        pclose(p);
    }
}

static void need_chromium(void)
{
    if (!chromium[0]) {
        printf("SKIPPED: chromium is not installed (CI installs it: .ci/setup)\n");
        skip();
    }
}

/* Runs gaitdesign on config (NULL: built-in) into dir, with PATH as given (NULL: as is).
 * Returns its exit status. */
static int run_gaitdesign(const char *config, const char *dir, const char *path)
{
    return sh("rm -rf '%s' && %s%s%s '%s' run %s%s%s --out '%s' --quiet >'%s.log' 2>&1", dir,
              path ? "env PATH='" : "", path ? path : "", path ? "'" : "", gaitdesign,
              config ? "'" : "", config ? config : "", config ? "'" : "", dir, dir);
}

/* The page as chromium has it after loading (its script has run), in a fresh profile. */
static char *dump_dom(const char *dir, const char *screenshot)
{
    char prof[4096], out[4096];
    snprintf(prof, sizeof prof, "%s.chromium-profile", dir);
    snprintf(out, sizeof out, "%s.dom.html", dir);
    const char *flags = "--headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
                        "--disable-background-networking --disable-component-update "
                        "--disable-sync --virtual-time-budget=15000";
    int st = sh("rm -rf '%s' && mkdir '%s' && '%s' %s --user-data-dir='%s' --dump-dom "
                "'file://%s/index.html' >'%s' 2>'%s.log'",
                prof, prof, chromium, flags, prof, dir, out, out);
    if (st == 0 && screenshot)
        st = sh("rm -rf '%s' && mkdir '%s' && '%s' %s --user-data-dir='%s' --window-size=1280,2400 "
                "--hide-scrollbars --screenshot='%s' 'file://%s/index.html' >/dev/null 2>&1",
                prof, prof, chromium, flags, prof, screenshot, dir);
    sh("rm -rf '%s'", prof);
    if (st != 0)
        return NULL;
    return read_file(out, NULL);
}

static int count(const char *s, const char *what)
{
    int n = 0;
    for (const char *p = strstr(s, what); p; p = strstr(p + 1, what))
        n++;
    return n;
}

/* The number in attr="N" (-1 when absent). */
static long attr_number(const char *s, const char *attr)
{
    char key[128];
    snprintf(key, sizeof key, " %s=\"", attr);
    const char *p = strstr(s, key);
    return p ? strtol(p + strlen(key), NULL, 10) : -1;
}

/* Every src="..." and href="..." of the page: relative (no scheme, no leading slash) and,
 * but for in-page anchors, a file of dir. Returns how many files it checked. */
static int check_links(const char *html, const char *dir)
{
    int n = 0;
    static const char *const attrs[] = {" src=\"", " href=\""};
    for (int a = 0; a < 2; a++)
        for (const char *p = strstr(html, attrs[a]); p; p = strstr(p + 1, attrs[a])) {
            const char *v = p + strlen(attrs[a]);
            size_t len = strcspn(v, "\"");
            char file[1024];
            snprintf(file, sizeof file, "%.*s", (int)len, v);
            if (file[0] == '#')
                continue;
            if (strchr(file, ':') || file[0] == '/' || strstr(file, "..")) {
                printf("not a relative link: %s\n", file);
                fail();
            }
            if (!exists(dir, file)) {
                printf("link to a missing file: %s\n", file);
                fail();
            }
            n++;
        }
    return n;
}

/* PNG and GIF files in dir. */
static int images_in(const char *dir)
{
    char cmd[4200];
    snprintf(cmd, sizeof cmd, "ls '%s' | grep -c -E '[.](png|gif)$'", dir);
    FILE *p = popen(cmd, "r");
    int n = -1;
    if (p) {
        if (fscanf(p, "%d", &n) != 1)
            n = -1;
        pclose(p);
    }
    return n;
}

/* The gaits of summary.csv with their T_opt (s) and status. */
typedef struct {
    char name[DSG_NAME_MAX];
    double T_opt;
    char status[96];
} gait_line;

/* Field k of a CSV line (no quoting in our files) into out. */
static void field(const char *line, int k, char *out, size_t len)
{
    for (; k > 0 && *line && *line != '\n'; line++)
        if (*line == ',')
            k--;
    size_t n = strcspn(line, ",\n");
    snprintf(out, len, "%.*s", (int)n, line);
}

static int column(const char *header, const char *name)
{
    char f[128];
    for (int k = 0;; k++) {
        field(header, k, f, sizeof f);
        if (!f[0])
            return -1;
        if (strcmp(f, name) == 0)
            return k;
    }
}

static int read_summary(const char *dir, gait_line *g, int max)
{
    char *s = slurp(dir, "summary.csv", NULL);
    assert_non_null(s);
    int cT = column(s, "T_opt"), cs = column(s, "status"), n = 0;
    assert_true(cT > 0 && cs > 0);
    for (char *line = strchr(s, '\n'); line && line[1] && n < max; line = strchr(line + 1, '\n')) {
        char v[128];
        field(line + 1, 0, g[n].name, sizeof g[n].name);
        field(line + 1, cT, v, sizeof v);
        g[n].T_opt = strtod(v, NULL);
        field(line + 1, cs, g[n].status, sizeof g[n].status);
        n++;
    }
    free(s);
    return n;
}

/* ---- GIF (GIF89a: header, logical screen, colour table, then extension and image blocks
 * up to the trailer) ---- */

typedef struct {
    int width, height;        /* logical screen, pixels */
    int frames;               /* image descriptors */
    int delay_min, delay_max; /* of the graphic control extensions, 1/100 s */
} gif_facts;

static int skip_sub_blocks(const unsigned char *d, size_t n, size_t *i)
{
    while (*i < n) {
        unsigned len = d[(*i)++];
        if (len == 0)
            return 0;
        *i += len;
    }
    return -1;
}

static int gif_read(const char *dir, const char *file, gif_facts *g)
{
    size_t n = 0;
    unsigned char *d = (unsigned char *)slurp(dir, file, &n);
    *g = (gif_facts){.delay_min = 1 << 30, .delay_max = -1};
    if (!d || n < 13 || memcmp(d, "GIF89a", 6) != 0) {
        free(d);
        return -1;
    }
    g->width = d[6] | d[7] << 8;
    g->height = d[8] | d[9] << 8;
    size_t i = 13;
    if (d[10] & 0x80)
        i += 3u * (1u << ((d[10] & 7) + 1));
    int st = -1;
    while (i < n) {
        unsigned char b = d[i++];
        if (b == 0x3B) {
            st = 0;
            break;
        }
        if (b == 0x21 && i < n) {
            unsigned char label = d[i++];
            if (label == 0xF9 && i + 5 < n && d[i] == 4) {
                int delay = d[i + 2] | d[i + 3] << 8;
                g->delay_min = delay < g->delay_min ? delay : g->delay_min;
                g->delay_max = delay > g->delay_max ? delay : g->delay_max;
            }
            if (skip_sub_blocks(d, n, &i))
                break;
        } else if (b == 0x2C && i + 9 <= n) {
            unsigned char packed = d[i + 8];
            i += 9;
            if (packed & 0x80)
                i += 3u * (1u << ((packed & 7) + 1));
            i++; /* LZW minimum code size */
            if (skip_sub_blocks(d, n, &i))
                break;
            g->frames++;
        } else {
            break;
        }
    }
    free(d);
    return st;
}

static int csv_rows(const char *dir, const char *file)
{
    char *s = slurp(dir, file, NULL);
    assert_non_null(s);
    int n = count(s, "\n") - 1;
    free(s);
    return n;
}

/* ---- the built-in library, run once for the tests that read it ---- */

static char builtin[2048];

static int run_builtin(void **state)
{
    (void)state;
    snprintf(builtin, sizeof builtin, "%s/builtin", GD_TEST_DIR);
    return run_gaitdesign(NULL, builtin, NULL) == 0 ? 0 : -1;
}

/* The page of the built-in library in chromium: every image decoded (naturalWidth > 0, as
 * the page's own script records on the body), every link a file of the directory, one
 * summary row per gait; a screenshot goes to GD_TEST_DIR/report.png. */
static void test_builtin_page_loads_in_chromium(void **state)
{
    (void)state;
    need_chromium();
    char shot[2048];
    snprintf(shot, sizeof shot, "%s/report.png", GD_TEST_DIR);
    unlink(shot);
    char *dom = dump_dom(builtin, shot);
    assert_non_null(dom);
    gait_line g[16] = {0};
    int n_gaits = read_summary(builtin, g, 16);
    long images = attr_number(dom, "data-images"), loaded = attr_number(dom, "data-images-loaded");
    int links = check_links(dom, builtin);
    int rows = count(dom, "<tr class=\"gait-row");
    printf("chromium: %ld images, %ld decoded; %d links to files, all present; %d summary rows "
           "for %d gaits; screenshot %s\n",
           images, loaded, links, rows, n_gaits, shot);
    /* Every image the run drew is on the page, each gait's two animations among them. */
    assert_int_equal(images, images_in(builtin));
    for (int i = 0; i < n_gaits; i++) {
        char a[DSG_NAME_MAX + 32];
        snprintf(a, sizeof a, "src=\"%s.gif\"", g[i].name);
        assert_non_null(strstr(dom, a));
        snprintf(a, sizeof a, "src=\"%s_track.gif\"", g[i].name);
        assert_non_null(strstr(dom, a));
    }
    assert_int_equal(loaded, images);
    assert_int_equal(count(dom, "<img "), images);
    assert_int_equal(rows, n_gaits);
    assert_int_equal(count(dom, "<tr class=\"gait-row failed"), 0);
    assert_true(links >= 5 * n_gaits);
    free(dom);
    char head[8] = {0};
    FILE *f = fopen(shot, "rb");
    assert_non_null(f);
    assert_int_equal(fread(head, 1, 8, f), 8);
    fclose(f);
    assert_memory_equal(head, "\x89PNG\r\n\x1a\n", 8);
}

/* The text of the cell data-col="col" in the row that starts at marker (id="..."), "" when
 * there is none. */
static void cell(const char *dom, const char *marker, const char *col, char *out, size_t len)
{
    out[0] = '\0';
    const char *row = strstr(dom, marker);
    const char *end = row ? strstr(row, "</tr>") : NULL;
    char key[128];
    snprintf(key, sizeof key, "data-col=\"%s\">", col);
    const char *c = row ? strstr(row, key) : NULL;
    if (!c || c > end)
        return;
    c += strlen(key);
    snprintf(out, len, "%.*s", (int)strcspn(c, "<"), c);
}

/* A column of summary.csv for gait `name`, as a number (NaN when absent). */
static double summary_value(const char *dir, const char *name, const char *col)
{
    char *s = slurp(dir, "summary.csv", NULL);
    assert_non_null(s);
    int k = column(s, col);
    double v = NAN;
    for (char *line = strchr(s, '\n'); k >= 0 && line && line[1]; line = strchr(line + 1, '\n')) {
        char g[DSG_NAME_MAX], t[128];
        field(line + 1, 0, g, sizeof g);
        if (strcmp(g, name) != 0)
            continue;
        field(line + 1, k, t, sizeof t);
        v = strtod(t, NULL);
    }
    free(s);
    return v;
}

/* The page leads with the answer: its headline table comes before the summary, one row per
 * gait, whose omega_opt and shift are summary.csv's to the digits shown and whose tracked
 * loop reads "stable" with its multiplier below 1. */
static void test_headline_leads_the_page(void **state)
{
    (void)state;
    need_chromium();
    char *dom = dump_dom(builtin, NULL);
    assert_non_null(dom);
    const char *answer = strstr(dom, "id=\"headline\""), *summary = strstr(dom, "id=\"summary\"");
    assert_non_null(answer);
    assert_non_null(summary);
    assert_true(answer < summary);
    gait_line g[16] = {0};
    int n = read_summary(builtin, g, 16);
    assert_int_equal(count(dom, "<tr class=\"answer-row\""), n);
    for (int i = 0; i < n; i++) {
        char marker[DSG_NAME_MAX + 16], got[64], want[64], opt[64], shift[64];
        snprintf(marker, sizeof marker, "id=\"answer-%s\"", g[i].name);
        cell(dom, marker, "omega_opt", opt, sizeof opt);
        snprintf(want, sizeof want, "%.4f", summary_value(builtin, g[i].name, "omega_opt"));
        assert_string_equal(opt, want);
        double lin = summary_value(builtin, g[i].name, "omega_lin");
        double ql = summary_value(builtin, g[i].name, "omega_ql");
        cell(dom, marker, "shift_ql", shift, sizeof shift);
        snprintf(want, sizeof want, "%+.2f", 100.0 * (ql - lin) / lin);
        assert_string_equal(shift, want);
        cell(dom, marker, "stability", got, sizeof got);
        double mu = summary_value(builtin, g[i].name, "floquet_track_max");
        printf("%-10s omega_opt %s, shift %s %%, tracked loop %s\n", g[i].name, opt, shift, got);
        snprintf(want, sizeof want, "stable (%.2f)", mu);
        assert_true(mu < 1.0);
        assert_string_equal(got, want);
    }
    free(dom);
}

/* A design run's page has a Design section: per designed gait and free key the value of
 * summary.csv, its bounds from the config, whether it ended on one, and the saving. A
 * screenshot goes to GD_TEST_DIR/report_codesign.png. */
static void test_design_section(void **state)
{
    (void)state;
    need_chromium();
    char dir[2048], shot[2100];
    snprintf(dir, sizeof dir, "%s/codesign", GD_TEST_DIR);
    snprintf(shot, sizeof shot, "%s/report_codesign.png", GD_TEST_DIR);
    assert_int_equal(run_gaitdesign(GD_SOURCE_DIR "/configs/codesign.yaml", dir, NULL), 0);
    char *dom = dump_dom(dir, shot);
    assert_non_null(dom);
    assert_non_null(strstr(dom, "<h2 id=\"design-h\">Design</h2>"));
    assert_int_equal(count(dom, "<tr class=\"design-row\""), 4);
    static const char *const gaits[] = {"walk_F100", "jog_F100"};
    static const char *const keys[] = {"leg_stiffness", "hip_stiffness"};
    static const double lo[] = {20, 0}, hi[] = {400, 400}; /* configs/codesign.yaml */
    for (int i = 0; i < 2; i++)
        for (int k = 0; k < 2; k++) {
            char marker[128], col[64], got[64], want[64];
            snprintf(marker, sizeof marker, "data-gait=\"%s\" data-key=\"%s\"", gaits[i], keys[k]);
            snprintf(col, sizeof col, "design_%s", keys[k]);
            double v = summary_value(dir, gaits[i], col);
            cell(dom, marker, "value", got, sizeof got);
            snprintf(want, sizeof want, "%.4g", v);
            printf("%s %s: %s (summary.csv %.10g)\n", gaits[i], keys[k], got, v);
            assert_string_equal(got, want);
            cell(dom, marker, "lower", got, sizeof got);
            snprintf(want, sizeof want, "%g", lo[k]);
            assert_string_equal(got, want);
            cell(dom, marker, "upper", got, sizeof got);
            snprintf(want, sizeof want, "%g", hi[k]);
            assert_string_equal(got, want);
            cell(dom, marker, "on_bound", got, sizeof got);
            int on = fabs(v - lo[k]) < 1e-6 * (hi[k] - lo[k]) ||
                     fabs(v - hi[k]) < 1e-6 * (hi[k] - lo[k]);
            assert_string_equal(got, on ? "yes" : "no");
            cell(dom, marker, "saving", got, sizeof got);
            snprintf(want, sizeof want, "%.1f", summary_value(dir, gaits[i], "design_saving"));
            assert_string_equal(got, want);
        }
    free(dom);
}

/* Each gait's animation: a GIF89a of the configured size with cycles x 25 x T_opt frames
 * (rounded), each shown 4/100 s (real time at 25 frames/s); the start scenario's with one
 * frame per row of its frame file, also at 25 frames/s. */
static void test_gifs_valid(void **state)
{
    (void)state;
    gait_line g[16] = {0};
    int n = read_summary(builtin, g, 16);
    assert_true(n > 0);
    for (int i = 0; i < n; i++) {
        char file[DSG_NAME_MAX + 32];
        gif_facts a, t;
        snprintf(file, sizeof file, "%s.gif", g[i].name);
        assert_int_equal(gif_read(builtin, file, &a), 0);
        snprintf(file, sizeof file, "%s_track.gif", g[i].name);
        assert_int_equal(gif_read(builtin, file, &t), 0);
        snprintf(file, sizeof file, "%s_track_frames.csv", g[i].name);
        int track_rows = csv_rows(builtin, file);
        int want = (int)lround(BUILTIN_CYCLES * 25.0 * g[i].T_opt);
        printf("%-10s %dx%d %3d frames (want %3d = %d x 25 x %.6f s), delay %d-%d; track %3d "
               "frames (%d rows)\n",
               g[i].name, a.width, a.height, a.frames, want, BUILTIN_CYCLES, g[i].T_opt,
               a.delay_min, a.delay_max, t.frames, track_rows);
        assert_int_equal(a.width, DSG_ANIM_WIDTH);
        assert_int_equal(a.height, DSG_ANIM_HEIGHT);
        assert_int_equal(a.frames, want);
        assert_int_equal(a.delay_min, 4);
        assert_int_equal(a.delay_max, 4);
        assert_int_equal(t.width, DSG_ANIM_WIDTH);
        assert_int_equal(t.height, DSG_ANIM_HEIGHT);
        assert_int_equal(t.frames, track_rows);
        assert_true(t.frames >= (int)lround(4 * 25.0 * g[i].T_opt) - 1);
        assert_int_equal(t.delay_min, 4);
        assert_int_equal(t.delay_max, 4);
    }
}

static int rgb_at(gdImagePtr im, int x, int y)
{
    int c = gdImageGetPixel(im, x, y);
    return gdImageRed(im, c) << 16 | gdImageGreen(im, c) << 8 | gdImageBlue(im, c);
}

/* The first frame of each animation as libgd decodes it: the configured size, the hip black
 * at the centre, the ground's colour at the bottom, and beside each torque bar's row the
 * five columns just short of the longest bar (0.45 leg lengths) clear: its label ends
 * before any bar can reach it. The built-in library's legs are 1 m: 360 / 1.75 px per m,
 * the hip at (240, 0.45 x 360 / 1.75). */
static void test_gif_first_frames_decode(void **state)
{
    (void)state;
    gait_line g[16] = {0};
    int n = read_summary(builtin, g, 16);
    assert_true(n > 0);
    const double s = DSG_ANIM_HEIGHT / 1.75;
    const int hx = DSG_ANIM_WIDTH / 2, hy = (int)lround(0.45 * s);
    const int bar_left = (int)lround(hx - DSG_ANIM_BAR * s);
    for (int i = 0; i < 2 * n; i++) {
        char file[DSG_NAME_MAX + 32], path[4200];
        snprintf(file, sizeof file, "%s%s", g[i / 2].name, i % 2 ? "_track.gif" : ".gif");
        snprintf(path, sizeof path, "%s/%s", builtin, file);
        FILE *f = fopen(path, "rb");
        assert_non_null(f);
        gdImagePtr im = gdImageCreateFromGif(f);
        fclose(f);
        assert_non_null(im);
        int clear = 1;
        for (int bar = 0; bar < 2; bar++) {
            int y = (int)lround((0.45 - (0.20 - 0.09 * bar)) * s);
            for (int yy = y - 6; yy <= y + 6; yy++)
                for (int x = bar_left - 5; x < bar_left; x++)
                    clear &= rgb_at(im, x, yy) == 0xffffff;
        }
        printf("%-16s %dx%d, hip #%06x, ground #%06x, gap left of the bars %s\n", file,
               gdImageSX(im), gdImageSY(im), rgb_at(im, hx, hy), rgb_at(im, 2, DSG_ANIM_HEIGHT - 2),
               clear ? "clear" : "NOT clear");
        assert_int_equal(gdImageSX(im), DSG_ANIM_WIDTH);
        assert_int_equal(gdImageSY(im), DSG_ANIM_HEIGHT);
        assert_int_equal(rgb_at(im, hx, hy), 0x000000);
        assert_int_equal(rgb_at(im, 2, DSG_ANIM_HEIGHT - 2), 0xece3cf);
        assert_true(clear);
        gdImageDestroy(im);
    }
}

/* The run in which the gait fails: a short resonance curve, no Floquet multipliers (neither
 * is looked at here; the multipliers cost most of a run). */
static const char two_gaits[] = "library: report-test\n"
                                "analysis: { resonance: { points: 5 }, floquet: false }\n"
                                "animation: { cycles: 2 }\n"
                                "gaits:\n"
                                "  - { name: free, type: free, alpha: 0.4 }\n"
                                "  - { name: short, type: walking, alpha: 0.4, F_w: 100, "
                                "max_iter: 1 }\n";

static void write_config(const char *path)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(two_gaits, f);
    fclose(f);
}

/* A gait that fails: its row is marked with the reason, the page still loads with every
 * image, and no animation (or other file) of an earlier run of that gait remains. */
static void test_failed_gait_marked(void **state)
{
    (void)state;
    char dir[2048], cfg[2200];
    snprintf(dir, sizeof dir, "%s/failing", GD_TEST_DIR);
    snprintf(cfg, sizeof cfg, "%s/failing.yaml", GD_TEST_DIR);
    write_config(cfg);
    /* A first run with max_iter big enough, so that the gait has files to go stale. */
    char cfg_ok[2200];
    snprintf(cfg_ok, sizeof cfg_ok, "%s/failing_ok.yaml", GD_TEST_DIR);
    FILE *f = fopen(cfg_ok, "w");
    assert_non_null(f);
    fputs("library: report-test\nanalysis: { resonance: { points: 5 } }\ngaits:\n"
          "  - { name: free, type: free, alpha: 0.4 }\n"
          "  - { name: short, type: walking, alpha: 0.4, F_w: 100 }\n",
          f);
    fclose(f);
    assert_int_equal(run_gaitdesign(cfg_ok, dir, NULL), 0);
    assert_true(exists(dir, "short.gif") && exists(dir, "short_frames.csv"));
    assert_int_equal(sh("'%s' run '%s' --out '%s' --quiet >/dev/null 2>&1", gaitdesign, cfg, dir),
                     1);
    for (int k = 0; k < dsg_n_gait_outputs; k++) {
        char file[DSG_NAME_MAX + 64];
        dsg_output_file(file, sizeof file, "short", k);
        if (exists(dir, file))
            printf("stale: %s\n", file);
        assert_false(exists(dir, file));
    }
    char *page = slurp(dir, "index.html", NULL);
    assert_non_null(page);
    assert_non_null(strstr(page, "<tr class=\"gait-row failed\" id=\"row-short\" title=\"failed: "
                                 "ipopt:Maximum_Iterations_Exceeded\""));
    assert_non_null(strstr(page, "<p class=\"reason\">failed: ipopt:Maximum_Iterations_Exceeded"));
    assert_null(strstr(page, "src=\"short"));
    free(page);
    /* The good gait's animation has the configured two cycles. */
    gait_line g[2] = {0};
    assert_int_equal(read_summary(dir, g, 2), 2);
    gif_facts a;
    assert_int_equal(gif_read(dir, "free.gif", &a), 0);
    printf("free.gif: %d frames for animation.cycles 2, T_opt %.6f s\n", a.frames, g[0].T_opt);
    assert_int_equal(a.frames, (int)lround(2 * 25.0 * g[0].T_opt));
    if (!chromium[0]) {
        printf("SKIPPED (browser part): chromium is not installed\n");
        return;
    }
    char *dom = dump_dom(dir, NULL);
    assert_non_null(dom);
    long images = attr_number(dom, "data-images"), loaded = attr_number(dom, "data-images-loaded");
    printf("failing gait: %ld images, %ld decoded, %d failed rows\n", images, loaded,
           count(dom, "<tr class=\"gait-row failed"));
    assert_true(images > 0);
    assert_int_equal(loaded, images);
    assert_int_equal(count(dom, "<tr class=\"gait-row failed"), 1);
    check_links(dom, dir);
    free(dom);
}

/* Without gnuplot on the PATH: the run succeeds, draws no plot, and its page says the plots
 * are missing while it still links every data file; the animations (libgd) are there and
 * are the page's only images. */
static void test_without_gnuplot(void **state)
{
    (void)state;
    char dir[2048], cfg[2200], empty[2200];
    snprintf(dir, sizeof dir, "%s/nognuplot", GD_TEST_DIR);
    snprintf(cfg, sizeof cfg, "%s/nognuplot.yaml", GD_TEST_DIR);
    snprintf(empty, sizeof empty, "%s/empty-bin", GD_TEST_DIR);
    FILE *f = fopen(cfg, "w");
    assert_non_null(f);
    fputs("library: report-test\nanalysis: { resonance: { points: 0 }, floquet: false }\n"
          "gaits:\n  - { name: free, type: free, alpha: 0.4 }\n",
          f);
    fclose(f);
    assert_int_equal(sh("mkdir -p '%s'", empty), 0);
    assert_int_equal(run_gaitdesign(cfg, dir, empty), 0);
    assert_false(exists(dir, "free_cycle.png") || exists(dir, "fig1b_force.png"));
    gif_facts a;
    assert_int_equal(gif_read(dir, "free.gif", &a), 0);
    assert_true(exists(dir, "free_track.gif"));
    char *page = slurp(dir, "index.html", NULL);
    assert_non_null(page);
    assert_non_null(strstr(page, "id=\"plots-missing\""));
    assert_non_null(strstr(page, "gnuplot was not installed"));
    assert_int_equal(count(page, "<img "), 2);
    assert_non_null(strstr(page, "src=\"free.gif\""));
    assert_non_null(strstr(page, "src=\"free_track.gif\""));
    int links = check_links(page, dir);
    printf("without gnuplot: %d links to files, all present, %d frames in free.gif, the two "
           "animations the only images\n",
           links, a.frames);
    static const char *const data[] = {
        "summary.csv",     "analysis.csv",         "plots.gp", "free.csv", "free_track.csv",
        "free_frames.csv", "free_track_frames.csv"};
    for (size_t k = 0; k < sizeof data / sizeof data[0]; k++) {
        char a[256];
        snprintf(a, sizeof a, "href=\"%s\"", data[k]);
        if (!strstr(page, a))
            printf("not linked: %s\n", data[k]);
        assert_non_null(strstr(page, a));
    }
    free(page);
}

/* ---- the library's own files, as its outputs table (dsg_library_outputs) lists them ---- */

/* A library with what every file of the table needs: a swept walking gait (the sweep's
 * files), its equal-area jogging partner and a free gait (Figure 1), resonance curves
 * (resonance.png) and a shared design of two gaits (design.csv, design_gaits.csv). */
static const char rich_library[] = "library: outputs-test\n"
                                   "analysis: { resonance: { points: 3 }, floquet: false }\n"
                                   "animation: { cycles: 0 }\n"
                                   "gaits:\n"
                                   "  - { name: walk, type: walking, alpha: 0.4, F_w: 100, "
                                   "sweep: { F_w: [90, 110] } }\n"
                                   "  - { name: jog, type: jogging, alpha: 0.4, delta: 0.3, "
                                   "match_area: walk_F_w90 }\n"
                                   "  - { name: free, type: free, alpha: 0.4 }\n"
                                   "design:\n"
                                   "  free: { hip_stiffness: [0, 400] }\n"
                                   "  gaits:\n"
                                   "    - { gait: jog, period: 0.625 }\n"
                                   "    - { gait: free, period: 1.0 }\n";

/* A library without them: one free gait, no resonance curve, no sweep, no design. */
static const char lean_library[] = "library: outputs-lean\n"
                                   "analysis: { resonance: { points: 0 }, floquet: false }\n"
                                   "animation: { cycles: 0 }\n"
                                   "gaits:\n"
                                   "  - { name: free, type: free, alpha: 0.4 }\n";

/* Runs the library `yaml` (written to DIR.yaml) into dir, PATH as given (NULL: as is), and
 * loads its config into cfg. */
static void run_library(const char *yaml, const char *dir, const char *path, dsg_config *cfg)
{
    char file[2200], err[1024];
    snprintf(file, sizeof file, "%s.yaml", dir);
    FILE *f = fopen(file, "w");
    assert_non_null(f);
    fputs(yaml, f);
    fclose(f);
    assert_int_equal(run_gaitdesign(file, dir, path), 0);
    if (dsg_config_load_data(yaml, strlen(yaml), file, cfg, err, sizeof err)) {
        printf("%s\n", err);
        fail();
    }
}

typedef struct {
    char name[64][DSG_NAME_MAX + 64];
    int image[64]; /* name[j] is an image */
    int n, absent;
} table_files;

/* The table's files of cfg's run that are in dir (but for the page itself), and how many
 * are absent; an absent one must have a reason: what it needs, or for an image that gnuplot
 * was not there (drawn 0). */
static void present_files(const dsg_config *cfg, const char *dir, int drawn, table_files *t)
{
    t->n = t->absent = 0;
    for (int k = 0; k < dsg_n_library_outputs; k++) {
        const dsg_library_output *o = dsg_library_outputs[k];
        for (int h = dsg_library_first(cfg, k); h != DSG_LIB_END; h = dsg_library_next(cfg, k, h)) {
            char file[DSG_NAME_MAX + 64];
            dsg_library_file(file, sizeof file, cfg, k, h);
            if (exists(dir, file)) {
                assert_true(t->n < 64);
                if (strcmp(file, dsg_lib_index_html.name) == 0)
                    continue;
                t->image[t->n] = o->stage == DSG_LIB_IMAGE;
                snprintf(t->name[t->n++], sizeof t->name[0], "%s", file);
                continue;
            }
            t->absent++;
            if (o->stage == DSG_LIB_IMAGE && !drawn)
                printf("absent: %s (an image: gnuplot was not installed)\n", file);
            else if (o->needs)
                printf("absent: %s (needs %s)\n", file, o->needs);
            else
                printf("absent without a reason: %s\n", file);
            assert_true(o->needs || (o->stage == DSG_LIB_IMAGE && !drawn));
        }
    }
}

/* 1 when file is one of a gait's (dsg_gait_outputs). */
static int gait_file(const dsg_config *cfg, const char *file)
{
    for (int i = 0; i < cfg->n_gaits; i++)
        for (int k = 0; k < dsg_n_gait_outputs; k++) {
            char name[DSG_NAME_MAX + 64];
            dsg_output_file(name, sizeof name, cfg->gaits[i].name, k);
            if (strcmp(name, file) == 0)
                return 1;
        }
    return 0;
}

/* The links `attr` ("src" or "href") in page[from, to) that are not in-page anchors or a
 * gait's files: each must be one of t's files of that kind (images: src), and when
 * `complete`, each of t's of that kind must be among them. Returns how many are wrong. */
static int check_table_links(const char *from, const char *to, const char *attr, int complete,
                             const dsg_config *cfg, const table_files *t)
{
    char key[16];
    snprintf(key, sizeof key, " %s=\"", attr);
    int images = strcmp(attr, "src") == 0, linked[64] = {0}, wrong = 0;
    for (const char *p = strstr(from, key); p && p < to; p = strstr(p + 1, key)) {
        const char *v = p + strlen(key);
        char file[1024];
        snprintf(file, sizeof file, "%.*s", (int)strcspn(v, "\""), v);
        if (file[0] == '#' || gait_file(cfg, file))
            continue;
        int j = 0;
        while (j < t->n && (strcmp(t->name[j], file) != 0 || t->image[j] != images))
            j++;
        if (j == t->n) {
            printf("%s=\"%s\": not a file of the table that is there\n", attr, file);
            wrong++;
        } else {
            linked[j] = 1;
        }
    }
    for (int j = 0; complete && j < t->n; j++)
        if (t->image[j] == images && !linked[j]) {
            printf("there, not %s: %s\n", images ? "shown" : "in the Files list", t->name[j]);
            wrong++;
        }
    return wrong;
}

/* The page in dir shows exactly the table's images that are there, lists exactly its other
 * files that are there under Files, and links nothing else but a gait's files. */
static void expect_links_exactly(const char *dir, const dsg_config *cfg, const table_files *t)
{
    char *page = slurp(dir, "index.html", NULL);
    assert_non_null(page);
    const char *end = page + strlen(page), *files = strstr(page, "<h2 id=\"files\">");
    assert_non_null(files);
    const char *files_end = strstr(files, "</ul>");
    assert_non_null(files_end);
    int wrong = check_table_links(page, end, "src", 1, cfg, t) +
                check_table_links(files, files_end, "href", 1, cfg, t) +
                check_table_links(page, end, "href", 0, cfg, t);
    printf("%s: %d files of the library's table besides the page, %d absent, %d links wrong\n", dir,
           t->n, t->absent, wrong);
    free(page);
    assert_int_equal(wrong, 0);
}

static char rich[2048];

/* A library with every feature: each entry of the table has a file (one per sweep for a
 * sweep's), and every one is in the directory. */
static void test_library_outputs_all_produced(void **state)
{
    (void)state;
    dsg_config cfg;
    snprintf(rich, sizeof rich, "%s/rich", GD_TEST_DIR);
    run_library(rich_library, rich, NULL, &cfg);
    for (int k = 0; k < dsg_n_library_outputs; k++) {
        int n = 0;
        for (int h = dsg_library_first(&cfg, k); h != DSG_LIB_END; h = dsg_library_next(&cfg, k, h))
            n++;
        if (n == 0)
            printf("no file of %s in this library\n", dsg_library_outputs[k]->name);
        assert_true(n > 0);
    }
    table_files t;
    present_files(&cfg, rich, 1, &t);
    dsg_config_free(&cfg);
    printf("%s: %d files of the library's table besides the page, %d absent\n", rich, t.n,
           t.absent);
    assert_int_equal(t.absent, 0);
}

/* The rich library's page shows and lists exactly its files of the table. */
static void test_library_outputs_linked(void **state)
{
    (void)state;
    dsg_config cfg;
    char err[1024], file[2200];
    snprintf(file, sizeof file, "%s.yaml", rich);
    assert_int_equal(
        dsg_config_load_data(rich_library, strlen(rich_library), file, &cfg, err, sizeof err), 0);
    table_files t;
    present_files(&cfg, rich, 1, &t);
    expect_links_exactly(rich, &cfg, &t);
    dsg_config_free(&cfg);
}

/* A library without the features: the files it lacks are absent, each for what it needs,
 * and its page shows and lists exactly the files that are there; without gnuplot, the
 * images are absent too. */
static void test_library_outputs_absent_for_a_reason(void **state)
{
    (void)state;
    char dir[2048], empty[2200];
    snprintf(empty, sizeof empty, "%s/empty-bin", GD_TEST_DIR);
    assert_int_equal(sh("mkdir -p '%s'", empty), 0);
    for (int drawn = 1; drawn >= 0; drawn--) {
        dsg_config cfg;
        snprintf(dir, sizeof dir, "%s/lean%s", GD_TEST_DIR, drawn ? "" : "-nognuplot");
        run_library(lean_library, dir, drawn ? NULL : empty, &cfg);
        table_files t;
        present_files(&cfg, dir, drawn, &t);
        assert_true(t.absent > 0);
        expect_links_exactly(dir, &cfg, &t);
        dsg_config_free(&cfg);
    }
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: test_report GAITDESIGN\n");
        return 2;
    }
    gaitdesign = argv[1];
    find_chromium();
    mkdir(GD_TEST_DIR, 0777);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_builtin_page_loads_in_chromium),
        cmocka_unit_test(test_headline_leads_the_page),
        cmocka_unit_test(test_design_section),
        cmocka_unit_test(test_gifs_valid),
        cmocka_unit_test(test_gif_first_frames_decode),
        cmocka_unit_test(test_failed_gait_marked),
        cmocka_unit_test(test_without_gnuplot),
        cmocka_unit_test(test_library_outputs_all_produced),
        cmocka_unit_test(test_library_outputs_linked),
        cmocka_unit_test(test_library_outputs_absent_for_a_reason),
    };
    return cmocka_run_group_tests(tests, run_builtin, NULL);
}
