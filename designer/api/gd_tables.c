/* A gait's tables in the public API: its CSV data files, parsed on first use. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dsg_io.h"
#include "dsg_outputs.h"
#include "gd_api_impl.h"

/* The cells of one line, split at commas (no CSV file of a run quotes a cell). */
static int split(const char *line, size_t len, char **cells, int n_max)
{
    int n = 0;
    const char *p = line, *end = line + len;
    while (n < n_max) {
        const char *c = memchr(p, ',', (size_t)(end - p));
        const char *stop = c ? c : end;
        cells[n] = strndup(p, (size_t)(stop - p));
        if (!cells[n])
            return -1;
        n++;
        if (!c)
            break;
        p = c + 1;
    }
    return n;
}

static int count_lines(const char *s, size_t len)
{
    int n = 0;
    for (size_t k = 0; k < len; k++)
        n += s[k] == '\n';
    return n + (len && s[len - 1] != '\n');
}

static double cell_number(const char *t)
{
    char *end;
    double v = strtod(t, &end);
    return *t && !*end ? v : NAN;
}

/* The rows after the header; -1 when a row has not as many cells as the header. */
static int parse_rows(gd_parsed *p, const char *s, const char *end)
{
    for (int i = 0; i < p->n_rows; i++) {
        const char *nl = memchr(s, '\n', (size_t)(end - s));
        size_t len = (size_t)((nl ? nl : end) - s);
        char **row = p->cells + (size_t)i * p->n_cols;
        if (split(s, len, row, p->n_cols) != p->n_cols)
            return -1;
        for (int j = 0; j < p->n_cols; j++)
            p->data[(size_t)i * p->n_cols + j] = cell_number(row[j]);
        s = nl ? nl + 1 : end;
    }
    return 0;
}

static int parse(gd_parsed *p, const dsg_blob *b)
{
    const char *nl = memchr(b->data, '\n', b->len);
    size_t head = nl ? (size_t)(nl - b->data) : b->len;
    p->n_cols = 1;
    for (size_t k = 0; k < head; k++)
        p->n_cols += b->data[k] == ',';
    p->n_rows = count_lines(b->data, b->len) - 1;
    if (p->n_rows < 0)
        p->n_rows = 0;
    p->columns = calloc((size_t)p->n_cols, sizeof *p->columns);
    p->cells = calloc((size_t)(p->n_rows ? p->n_rows : 1) * p->n_cols, sizeof *p->cells);
    p->data = malloc((size_t)(p->n_rows ? p->n_rows : 1) * p->n_cols * sizeof *p->data);
    if (!p->columns || !p->cells || !p->data ||
        split(b->data, head, p->columns, p->n_cols) != p->n_cols)
        return -1;
    return nl ? parse_rows(p, nl + 1, b->data + b->len) : 0;
}

/* The table's name of a gait's data file: "cycle" for <gait>.csv, else the suffix between
 * "_" and ".csv"; NULL for a file that is not a table. */
static const char *table_name(const char *file, const char *gait, char *buf, size_t len)
{
    size_t g = strlen(gait), n = strlen(file);
    if (n < g + 4 || strncmp(file, gait, g) != 0 || strcmp(file + n - 4, ".csv") != 0)
        return NULL;
    if (n == g + 4)
        return "cycle";
    if (file[g] != '_')
        return NULL;
    snprintf(buf, len, "%.*s", (int)(n - g - 5), file + g + 1);
    return buf;
}

static int find_table(const gd_results *r, int gait, const char *name)
{
    for (int k = 0; k < r->sinks[gait].n; k++)
        if (r->parsed[gait][k].name && strcmp(r->parsed[gait][k].name, name) == 0)
            return k;
    return -1;
}

int gd_results_table(const gd_results *r, int gait, const char *name, gd_table *t, char *err,
                     size_t errlen)
{
    if (!r || !name || !t || gait < 0 || gait >= r->n_gaits)
        return gd_fail(GD_EMISUSE, err, errlen, "gd_results_table: NULL argument or no such gait");
    int k = r->sinks ? find_table(r, gait, name) : -1;
    if (k < 0) {
        if (err && errlen)
            snprintf(err, errlen, "%s has no table '%s' (%s)", r->rows[gait].gait, name,
                     r->rows[gait].code != DSG_STATUS_OK ? r->rows[gait].status
                                                         : "the stage did not run");
        return GD_EINPUT;
    }
    gd_parsed *p = &r->parsed[gait][k];
    if (p->parsed == 0)
        p->parsed = parse(p, &r->sinks[gait].blobs[k]) == 0 ? 1 : -1;
    if (p->parsed < 0)
        return gd_fail(GD_EIO, err, errlen, "a table of the gait is not a CSV table");
    *t = (gd_table){.n_rows = p->n_rows,
                    .n_cols = p->n_cols,
                    .columns = (const char *const *)p->columns,
                    .data = p->data,
                    .cells = (const char *const *)p->cells};
    return GD_OK;
}

int gd_results_name_tables(gd_results *r)
{
    for (int i = 0; r->sinks && i < r->n_gaits; i++) {
        const dsg_sink *s = &r->sinks[i];
        r->parsed[i] = calloc((size_t)(s->n ? s->n : 1), sizeof **r->parsed);
        if (!r->parsed[i])
            return -1;
        for (int k = 0; k < s->n; k++) {
            char buf[DSG_NAME_MAX + 64];
            const char *t = table_name(s->blobs[k].name, r->rows[i].gait, buf, sizeof buf);
            if (t && !(r->parsed[i][k].name = strdup(t)))
                return -1;
        }
    }
    return 0;
}

const char *gd_results_table_name(const gd_results *r, int gait, int k)
{
    if (!r || !r->sinks || gait < 0 || gait >= r->n_gaits || k < 0)
        return NULL;
    for (int j = 0; j < r->sinks[gait].n; j++)
        if (r->parsed[gait][j].name && k-- == 0)
            return r->parsed[gait][j].name;
    return NULL;
}

const char *gd_results_controller(const gd_results *r, int gait)
{
    if (!r || !r->sinks || gait < 0 || gait >= r->n_gaits)
        return NULL;
    char file[DSG_NAME_MAX + 16];
    snprintf(file, sizeof file, "%s_ctl.h", r->rows[gait].gait);
    const dsg_blob *b = dsg_sink_find(&r->sinks[gait], file);
    return b ? b->data : NULL;
}

int gd_results_read_files(const char *dir, const dsg_row *row, dsg_sink *sink, char *err,
                          size_t errlen)
{
    for (int k = 0; k < dsg_n_gait_outputs; k++) {
        if (!dsg_gait_outputs[k]->write || dsg_output_is_image(k) || !((row->outputs >> k) & 1u))
            continue;
        char file[DSG_NAME_MAX + 64], path[2048];
        dsg_output_file(file, sizeof file, row->gait, k);
        snprintf(path, sizeof path, "%s/%s", dir, file);
        char *text;
        size_t len;
        /* A data file of a gait is at most a few MB: a GB is not one of ours. */
        if (dsg_read_file(path, (size_t)1 << 30, &text, &len) ||
            dsg_sink_take(sink, file, text, len)) {
            snprintf(err, errlen, "cannot read %s back", path);
            return -1;
        }
    }
    return 0;
}
