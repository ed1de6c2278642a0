#include "dsg_report.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "dsg_answer.h"
#include "dsg_io.h"
#include "dsg_library_outputs.h"
#include "dsg_outputs.h"
#include "dsg_provenance.h"

/* Text in HTML: the five special characters escaped. */
static void esc_n(FILE *f, const char *s, size_t n)
{
    for (size_t i = 0; i < n && s[i]; i++) {
        switch (s[i]) {
        case '&':
            fputs("&amp;", f);
            break;
        case '<':
            fputs("&lt;", f);
            break;
        case '>':
            fputs("&gt;", f);
            break;
        case '"':
            fputs("&quot;", f);
            break;
        case '\'':
            fputs("&#39;", f);
            break;
        default:
            fputc(s[i], f);
        }
    }
}

static void esc(FILE *f, const char *s)
{
    esc_n(f, s, strlen(s));
}

/* A relative link to a file of the directory (gait names are [A-Za-z0-9_.-]). */
static void link_to(FILE *f, const char *file, const char *text)
{
    fputs("<a href=\"", f);
    esc(f, file);
    fputs("\">", f);
    esc(f, text ? text : file);
    fputs("</a>", f);
}

static void image(FILE *f, const char *file, const char *caption)
{
    fputs("<figure><img src=\"", f);
    esc(f, file);
    fputs("\" alt=\"", f);
    esc(f, caption);
    fputs("\"><figcaption>", f);
    esc(f, caption);
    fputs("</figcaption></figure>\n", f);
}

static int failed_row(const dsg_row *r, const int *done, int i)
{
    return !done[i] || r->code != DSG_STATUS_OK;
}

static const char style[] =
    "body{font-family:sans-serif;margin:1.5em;color:#222;max-width:1400px}"
    "h1{margin-bottom:.2em}h2{border-bottom:1px solid #ccc;margin-top:1.6em}"
    ".meta{color:#555}.missing{background:#fff3cd;border:1px solid #e0c36a;padding:.6em}"
    ".scroll{overflow-x:auto;border:1px solid #ddd}"
    "table{border-collapse:collapse;font-size:12px}"
    "th,td{border:1px solid #ddd;padding:2px 6px;white-space:nowrap;text-align:right}"
    "th{background:#f2f2f2;position:sticky;top:0}th .unit{font-weight:normal;color:#666}"
    "td.text{text-align:left}tr.failed td{background:#fde2e1}"
    "tr.failed td.status{color:#a40000;font-weight:bold}"
    ".figs{display:flex;flex-wrap:wrap;gap:1em}"
    "figure{margin:0;max-width:500px}figure img{max-width:100%;height:auto;border:1px solid "
    "#eee}figcaption{font-size:12px;color:#555}"
    "img[data-loaded=no]{min-width:200px;min-height:60px;background:#fde2e1}"
    ".reason{color:#a40000;font-weight:bold}.hint{color:#5a3d00;background:#fff3cd;padding:.3em}"
    ".warning{color:#5a3d00}"
    "pre{background:#f7f7f7;border:1px solid #ddd;padding:.8em;overflow-x:auto}"
    "ul.files{columns:3;font-size:13px}";

/* Marks every image as loaded or not (a file missing from the directory), for the reader,
 * and counts them on the body (data-images, data-images-loaded). */
static const char script[] =
    "window.addEventListener('load',function(){var im=document.images,ok=0;"
    "for(var i=0;i<im.length;i++){var g=im[i].complete&&im[i].naturalWidth>0;"
    "im[i].setAttribute('data-loaded',g?'yes':'no');if(g)ok++;else{var c=document."
    "createElement('p');c.className='reason';c.textContent='missing: '+im[i].getAttribute('src');"
    "im[i].parentNode.insertBefore(c,im[i]);}}"
    "document.body.setAttribute('data-images',im.length);"
    "document.body.setAttribute('data-images-loaded',ok);});";

static void summary_table(FILE *f, const dsg_config *cfg, const dsg_row *rows, const int *done)
{
    fputs("<div class=\"scroll\"><table id=\"summary\">\n<thead><tr>", f);
    for (int k = 0; k < dsg_n_summary_columns; k++) {
        const dsg_summary_column *c = &dsg_summary_columns[k];
        fputs("<th>", f);
        esc(f, c->name);
        if (c->unit[0]) {
            fputs("<br><span class=\"unit\">", f);
            esc(f, c->unit);
            fputs("</span>", f);
        }
        fputs("</th>", f);
    }
    fputs("</tr></thead>\n<tbody>\n", f);
    for (int i = 0; i < cfg->n_gaits; i++) {
        const dsg_row *r = &rows[i];
        int bad = failed_row(r, done, i);
        fputs("<tr class=\"gait-row", f);
        fputs(bad ? " failed\"" : "\"", f);
        fputs(" id=\"row-", f);
        esc(f, r->gait);
        fputs("\"", f);
        if (bad) {
            fputs(" title=\"failed: ", f);
            esc(f, done[i] ? r->status : "not run");
            fputs("\"", f);
        }
        fputs(">", f);
        for (int k = 0; k < dsg_n_summary_columns; k++) {
            const dsg_summary_column *c = &dsg_summary_columns[k];
            const void *p = (const char *)r + c->field;
            int status = strcmp(c->name, "status") == 0;
            fprintf(f, "<td class=\"%s%s\">", c->type == DSG_COL_TEXT ? "text" : "num",
                    status ? " status" : "");
            if (k == 0) {
                fputs("<a href=\"#g-", f);
                esc(f, r->gait);
                fputs("\">", f);
                esc(f, r->gait);
                fputs("</a>", f);
            } else if (status && !done[i]) {
                fputs("not run", f);
            } else if (c->type == DSG_COL_NUM) {
                double v = *(const double *)p;
                if (isnan(v))
                    fputs("nan", f);
                else if (isinf(v))
                    fputs(v > 0 ? "inf" : "-inf", f);
                else
                    fprintf(f, "%.6g", v);
            } else if (c->type == DSG_COL_INT) {
                fprintf(f, "%d", *(const int *)p);
            } else if (c->type == DSG_COL_LONG) {
                fprintf(f, "%ld", *(const long *)p);
            } else {
                esc(f, p);
            }
            fputs("</td>", f);
        }
        fputs("</tr>\n", f);
    }
    fputs("</tbody></table></div>\n", f);
}

/* A number of the headline in a cell named for its column, "-" when there is none. */
static void answer_cell(FILE *f, const char *col, const char *fmt, double v)
{
    fprintf(f, "<td class=\"num\" data-col=\"%s\">", col);
    if (isfinite(v))
        fprintf(f, fmt, v);
    else
        fputs("-", f);
    fputs("</td>", f);
}

/* The answer first (dsg_answer): per gait the shifts, the optimum, the cost of missing it,
 * the tracking and the stability in words. */
static void headline_table(FILE *f, const dsg_config *cfg, const dsg_row *rows, const int *done)
{
    fputs("<div class=\"scroll\"><table id=\"headline\">\n<thead><tr><th>gait</th><th>type</th>"
          "<th>omega_lin<br><span class=\"unit\">rad/s</span></th>"
          "<th>omega_ql<br><span class=\"unit\">rad/s</span></th>"
          "<th>shift<br><span class=\"unit\">%</span></th>"
          "<th>omega_nl<br><span class=\"unit\">rad/s</span></th>"
          "<th>shift<br><span class=\"unit\">%</span></th>"
          "<th>omega_opt<br><span class=\"unit\">rad/s</span></th>"
          "<th>effort<br><span class=\"unit\">N m RMS</span></th>"
          "<th>at omega_lin<br><span class=\"unit\">+% effort</span></th>"
          "<th>tracked period<br><span class=\"unit\">s</span></th>"
          "<th>tracking error<br><span class=\"unit\">% of alpha</span></th>"
          "<th>tracked loop<br><span class=\"unit\">|multiplier|</span></th>"
          "<th>status</th></tr></thead>\n<tbody>\n",
          f);
    char text[sizeof rows->track_status + 8];
    for (int i = 0; i < cfg->n_gaits; i++) {
        const dsg_row *r = &rows[i];
        dsg_answer a;
        dsg_answer_of(r, &a);
        fputs("<tr class=\"answer-row\" id=\"answer-", f);
        esc(f, r->gait);
        fputs("\"><td class=\"text\"><a href=\"#g-", f);
        esc(f, r->gait);
        fputs("\">", f);
        esc(f, r->gait);
        fputs("</a></td><td class=\"text\">", f);
        esc(f, r->type);
        fputs("</td>", f);
        answer_cell(f, "omega_lin", "%.4f", r->omega_lin);
        answer_cell(f, "omega_ql", "%.4f", r->omega_ql);
        answer_cell(f, "shift_ql", "%+.2f", a.shift_ql);
        answer_cell(f, "omega_nl", "%.4f", r->omega_nl);
        answer_cell(f, "shift_nl", "%+.2f", a.shift_nl);
        answer_cell(f, "omega_opt", "%.4f", r->omega_opt);
        answer_cell(f, "effort", "%.3f", r->effort_rms);
        answer_cell(f, "at_lin", "%+.1f", a.excess_lin);
        answer_cell(f, "track_period", "%.4f", r->track_period);
        answer_cell(f, "track_err", "%.4f", a.err_pct);
        fputs("<td class=\"text\" data-col=\"stability\">", f);
        if (isnan(a.multiplier))
            fputs("-", f);
        else
            fprintf(f, "%s (%.2f)", a.stability, a.multiplier);
        fputs("</td><td class=\"text\" data-col=\"status\">", f);
        esc(f, done[i] ? dsg_row_outcome(r, text, sizeof text) : "not run");
        fputs("</td></tr>\n", f);
    }
    fputs("</tbody></table></div>\n<p class=\"meta\">Shifts against omega_lin; at omega_lin: "
          "the effort a gait forced at omega_lin costs above the optimum's. ",
          f);
    esc(f, dsg_stability_meaning);
    fputs(".</p>\n", f);
}

static int has_design(const dsg_config *cfg)
{
    for (int i = 0; i < cfg->n_gaits; i++)
        if (cfg->gaits[i].design.active)
            return 1;
    return 0;
}

/* Co-design (SPEC 9.1): per designed gait and free key the value, its bounds, whether it
 * ended on one, and the saving against the config's robot. */
static void design_section(FILE *f, const dsg_config *cfg, const dsg_row *rows, const int *done)
{
    fputs("<h2 id=\"design-h\">Design</h2>\n<p>The robot parameters the optimiser chose for "
          "each designed gait at its demanded period, within their bounds, and the effort "
          "saved against the config's robot at that period (full precision in ",
          f);
    link_to(f, dsg_lib_summary_csv.name, NULL);
    fputs(").</p>\n<table id=\"design\">\n<thead><tr><th>gait</th><th>period<br><span "
          "class=\"unit\">s</span></th><th>parameter</th><th>value</th><th>unit</th>"
          "<th>lower</th><th>upper</th><th>on a bound</th><th>effort<br><span class=\"unit\">N "
          "m RMS</span></th><th>config's robot<br><span class=\"unit\">N m RMS</span></th>"
          "<th>saved<br><span class=\"unit\">%</span></th></tr></thead>\n<tbody>\n",
          f);
    for (int i = 0; i < cfg->n_gaits; i++) {
        const dsg_design *d = &cfg->gaits[i].design;
        const dsg_row *r = &rows[i];
        for (int k = 0; d->active && k < d->n_free; k++) {
            const ocp_free *fr = &d->free[k];
            const char *name = ocp_key_name(fr->key);
            int on = done[i] && strstr(r->design_at_bound, name) != NULL;
            fputs("<tr class=\"design-row\" data-gait=\"", f);
            esc(f, r->gait);
            fprintf(f, "\" data-key=\"%s\"><td class=\"text\">", name);
            esc(f, r->gait);
            fputs("</td>", f);
            answer_cell(f, "period", "%.4g", r->design_period);
            fprintf(f, "<td class=\"text\">%s</td>", name);
            answer_cell(f, "value", "%.4g", r->design_value[fr->key]);
            fprintf(f, "<td class=\"text\">%s</td>",
                    fr->key == OCP_KEY_F_W     ? "N"
                    : fr->key == OCP_KEY_GAMMA ? "N/m"
                    : fr->key == OCP_KEY_DELTA ? ""
                                               : "N m/rad");
            answer_cell(f, "lower", "%g", fr->lo);
            answer_cell(f, "upper", "%g", fr->hi);
            fprintf(f, "<td class=\"text\" data-col=\"on_bound\">%s</td>", on ? "yes" : "no");
            answer_cell(f, "effort", "%.4g", r->effort_rms);
            answer_cell(f, "effort_config", "%.4g", r->effort_config);
            answer_cell(f, "saving", "%.1f", r->design_saving);
            fputs("</tr>\n", f);
        }
    }
    fputs("</tbody></table>\n", f);
}

/* What to do about a failed gait, and its warnings. */
static void notes(FILE *f, const dsg_row *r, int done)
{
    if (done && r->hint[0]) {
        fputs("<p class=\"hint\">What to do: ", f);
        esc(f, r->hint);
        fputs("</p>\n", f);
    }
    if (done && r->warnings[0]) {
        fputs("<p class=\"warning\">Warning: ", f);
        esc(f, r->warnings);
        fputs("</p>\n", f);
    }
}

/* One gait: its images and files in the order of the outputs table. */
static void gait_section(FILE *f, const dsg_row *r, int done, int drawn)
{
    int bad = !done || r->code != DSG_STATUS_OK;
    fputs("<section class=\"gait\" id=\"g-", f);
    esc(f, r->gait);
    fputs("\"><h3>", f);
    esc(f, r->gait);
    fputs(" <small>(", f);
    esc(f, r->type);
    fputs(")</small></h3>\n", f);
    if (bad) {
        fputs("<p class=\"reason\">failed: ", f);
        esc(f, done ? r->status : "not run");
        fputs("</p>\n", f);
    }
    notes(f, r, done);
    if (isfinite(r->T_opt))
        fprintf(f,
                "<p>omega_opt %.6g rad/s (T_opt %.6g s), omega_ql %.6g rad/s, omega_nl %.6g "
                "rad/s, effort %.6g N m RMS, %d iterations</p>\n",
                r->omega_opt, r->T_opt, r->omega_ql, r->omega_nl, r->effort_rms, r->iterations);
    fputs("<div class=\"figs\">\n", f);
    for (int k = 0; k < dsg_n_gait_outputs; k++) {
        const dsg_gait_output *o = dsg_gait_outputs[k];
        if (!dsg_output_is_image(k) || !done || !dsg_output_present(r, k, drawn))
            continue;
        char file[DSG_NAME_MAX + 64];
        dsg_output_file(file, sizeof file, r->gait, k);
        image(f, file, o->caption);
    }
    fputs("</div>\n<ul>", f);
    for (int k = 0; k < dsg_n_gait_outputs; k++) {
        const dsg_gait_output *o = dsg_gait_outputs[k];
        if (dsg_output_is_image(k) || !done || !dsg_output_present(r, k, drawn))
            continue;
        char file[DSG_NAME_MAX + 64];
        dsg_output_file(file, sizeof file, r->gait, k);
        fputs("<li>", f);
        link_to(f, file, NULL);
        fputs(": ", f);
        esc(f, o->caption);
        fputs("</li>", f);
    }
    fputs("</ul></section>\n", f);
}

/* 1 when entry k's file (of sweep head) is in dir to be linked: the records (config.yaml,
 * run.yaml) are written once the page is, the rest as the run got that far. */
static int linked_present(const char *dir, const dsg_config *cfg, int k, int head)
{
    dsg_library_stage stage = dsg_library_outputs[k]->stage;
    if (stage == DSG_LIB_IMAGE || stage == DSG_LIB_PAGE)
        return 0;
    if (stage == DSG_LIB_RECORD)
        return 1;
    char file[DSG_NAME_MAX + 64], p[2048];
    struct stat sb;
    dsg_library_file(file, sizeof file, cfg, k, head);
    snprintf(p, sizeof p, "%s/%s", dir, file);
    return stat(p, &sb) == 0;
}

/* The page's head, title and what it is of. */
static void page_head(FILE *f, const dsg_config *cfg, int n_bad)
{
    char date[64];
    time_t now = time(NULL);
    struct tm tm;
    gmtime_r(&now, &tm);
    strftime(date, sizeof date, "%Y-%m-%d %H:%M:%S UTC", &tm);
    fputs("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>", f);
    esc(f, cfg->library);
    fprintf(f,
            ": gait library report</title>\n<style>%s</style>\n<script>%s</script>\n"
            "</head>\n<body>\n<h1>Gait library ",
            style, script);
    esc(f, cfg->library);
    fputs("</h1>\n<p class=\"meta\">From ", f);
    esc(f, cfg->source);
    fprintf(f, ", by gaitdesign %s (commit %s), %s. %d gaits, %d done, %d failed.</p>\n",
            dsg_tool_version, dsg_tool_commit, date, cfg->n_gaits, cfg->n_gaits - n_bad, n_bad);
}

/* Why the plots are missing, when they are. */
static void plots_missing(FILE *f, const dsg_report_input *in)
{
    if (in->plots == DSG_PLOTS_DRAWN)
        return;
    fputs("<p class=\"missing\" id=\"plots-missing\">The plots are missing: ", f);
    if (in->plots == DSG_PLOTS_NO_GNUPLOT)
        fputs("gnuplot was not installed when this page was written.", f);
    else {
        fputs("gnuplot failed (", f);
        esc(f, in->plots_error ? in->plots_error : "");
        fputs(").", f);
    }
    fputs(" Their data and the script are listed under <a href=\"#files\">Files</a>; "
          "<code>gnuplot plots.gp</code> in this directory draws them.</p>\n",
          f);
}

static void page_nav(FILE *f, int design)
{
    fputs("<p><a href=\"#answer-h\">Answer</a> &middot; ", f);
    if (design)
        fputs("<a href=\"#design-h\">Design</a> &middot; ", f);
    fputs("<a href=\"#summary-h\">Summary</a> &middot; <a href=\"#figure1\">Figure 1</a> "
          "&middot; <a href=\"#gaits\">Gaits</a> &middot; <a href=\"#sweeps\">Sweeps</a> "
          "&middot; <a href=\"#files\">Files</a> &middot; <a href=\"#config\">Config</a></p>\n",
          f);
}

/* The failed gaits under the summary, each with its reason and what to do. */
static void failed_list(FILE *f, const dsg_config *cfg, const dsg_row *rows, const int *done)
{
    fputs("<p class=\"reason\" id=\"failed\">Failed:", f);
    for (int i = 0, first = 1; i < cfg->n_gaits; i++) {
        if (!failed_row(&rows[i], done, i))
            continue;
        fputs(first ? " " : "; ", f);
        esc(f, rows[i].gait);
        fputs(" (", f);
        esc(f, done[i] ? rows[i].status : "not run");
        fputs(")", f);
        if (done[i] && rows[i].hint[0]) {
            fputs(": ", f);
            esc(f, rows[i].hint);
        }
        first = 0;
    }
    fputs("</p>\n", f);
}

static void summary_section(FILE *f, const dsg_config *cfg, const dsg_row *rows, const int *done,
                            int n_bad)
{
    fputs("<h2 id=\"summary-h\">Summary</h2>\n<p>One row per gait, as in ", f);
    link_to(f, dsg_lib_summary_csv.name, NULL);
    fputs(" (full precision there); failed rows are marked and say why in "
          "<code>status</code>.</p>\n",
          f);
    summary_table(f, cfg, rows, done);
    if (n_bad)
        failed_list(f, cfg, rows, done);
}

/* The library's own images (not a sweep's), in the order of its outputs table. */
static void figures_section(FILE *f, const dsg_library_result *r, int drawn)
{
    fputs("<h2 id=\"figure1\">Figure 1 and the library's plots</h2>\n<div class=\"figs\">\n", f);
    for (int k = 0; drawn && k < dsg_n_library_outputs; k++) {
        if (!dsg_library_is_image(k) || dsg_library_first(r->cfg, k) != DSG_LIB_ONCE ||
            !dsg_library_has(r, k, DSG_LIB_ONCE))
            continue;
        const dsg_library_output *o = dsg_library_outputs[k];
        image(f, o->name, o->caption);
    }
    fputs("</div>\n", f);
}

/* 1 when entry k is one file per swept entry. */
static int per_sweep(int k)
{
    return dsg_library_outputs[k]->suffix != NULL;
}

/* One sweep (its first gait head): its images, when drawn, and its data. */
static void sweep_section(FILE *f, const char *dir, const dsg_library_result *r, int head,
                          int drawn)
{
    fputs("<h3>", f);
    esc(f, r->cfg->gaits[head].base);
    fputs("</h3>\n", f);
    char file[DSG_NAME_MAX + 64], cap[2 * DSG_NAME_MAX + 96];
    if (drawn)
        fputs("<div class=\"figs\">", f);
    for (int k = 0; drawn && k < dsg_n_library_outputs; k++)
        if (per_sweep(k) && dsg_library_is_image(k) && dsg_library_has(r, k, head)) {
            dsg_library_file(file, sizeof file, r->cfg, k, head);
            dsg_library_caption(cap, sizeof cap, r->cfg, k, head);
            image(f, file, cap);
        }
    if (drawn)
        fputs("</div>", f);
    fputs("<p>Data: ", f);
    for (int k = 0, first = 1; k < dsg_n_library_outputs; k++)
        if (per_sweep(k) && linked_present(dir, r->cfg, k, head)) {
            dsg_library_file(file, sizeof file, r->cfg, k, head);
            fputs(first ? "" : ", ", f);
            link_to(f, file, NULL);
            first = 0;
        }
    fputs("</p>\n", f);
}

static void sweeps_section(FILE *f, const char *dir, const dsg_library_result *r, int drawn)
{
    fputs("<h2 id=\"sweeps\">Sweeps</h2>\n", f);
    int n_sweeps = 0;
    for (int i = 0; i < r->cfg->n_gaits; i++)
        if (dsg_sweep_head(r->cfg, i)) {
            sweep_section(f, dir, r, i, drawn);
            n_sweeps++;
        }
    if (!n_sweeps)
        fputs("<p>This library has no sweeps.</p>\n", f);
}

static void file_item(FILE *f, const char *file)
{
    fputs("<li>", f);
    link_to(f, file, NULL);
    fputs("</li>\n", f);
}

/* Links to every file but the images and this page: the library's as written by now (and
 * config.yaml and run.yaml, which the run writes once it has finished), each sweep's, then
 * each gait's data. */
static void files_section(FILE *f, const char *dir, const dsg_library_result *r)
{
    const dsg_config *cfg = r->cfg;
    char file[DSG_NAME_MAX + 64];
    fputs("<h2 id=\"files\">Files</h2>\n<ul class=\"files\">\n", f);
    for (int k = 0; k < dsg_n_library_outputs; k++)
        if (!per_sweep(k) && linked_present(dir, cfg, k, DSG_LIB_ONCE))
            file_item(f, dsg_library_outputs[k]->name);
    for (int i = 0; i < cfg->n_gaits; i++)
        for (int k = 0; dsg_sweep_head(cfg, i) && k < dsg_n_library_outputs; k++)
            if (per_sweep(k) && linked_present(dir, cfg, k, i)) {
                dsg_library_file(file, sizeof file, cfg, k, i);
                file_item(f, file);
            }
    for (int i = 0; i < cfg->n_gaits; i++)
        for (int k = 0; k < dsg_n_gait_outputs; k++) {
            if (dsg_output_is_image(k) || !r->done[i] || !dsg_output_present(&r->rows[i], k, 0))
                continue;
            dsg_output_file(file, sizeof file, r->rows[i].gait, k);
            file_item(f, file);
        }
    fputs("</ul>\n", f);
}

static void config_section(FILE *f, const dsg_config *cfg, const dsg_report_input *in)
{
    fputs("<h2 id=\"config\">Config</h2>\n<p>", f);
    esc(f, cfg->source);
    fputs(":</p>\n<pre>", f);
    if (in->config_text)
        esc_n(f, in->config_text, in->config_len);
    else
        fputs("(not available)", f);
    fputs("</pre>\n", f);
}

int dsg_write_report(const char *dir, const dsg_config *cfg, const dsg_row *rows, const int *done,
                     const dsg_report_input *in, char *err, size_t errlen)
{
    dsg_afile af = {0};
    if (dsg_afile_open(&af, dir, dsg_lib_index_html.name, err, errlen))
        return -1;
    FILE *f = af.f;
    const dsg_library_result r = {cfg, rows, done};
    int drawn = in->plots == DSG_PLOTS_DRAWN, n_bad = 0, design = has_design(cfg);
    for (int i = 0; i < cfg->n_gaits; i++)
        n_bad += failed_row(&rows[i], done, i);
    page_head(f, cfg, n_bad);
    plots_missing(f, in);
    page_nav(f, design);
    fputs("<h2 id=\"answer-h\">Answer</h2>\n", f);
    headline_table(f, cfg, rows, done);
    if (design)
        design_section(f, cfg, rows, done);
    summary_section(f, cfg, rows, done, n_bad);
    figures_section(f, &r, drawn);
    fputs("<h2 id=\"gaits\">Gaits</h2>\n", f);
    for (int i = 0; i < cfg->n_gaits; i++)
        gait_section(f, &rows[i], done[i], drawn);
    sweeps_section(f, dir, &r, drawn);
    files_section(f, dir, &r);
    config_section(f, cfg, in);
    fputs("</body></html>\n", f);
    return dsg_afile_commit(&af, err, errlen);
}
