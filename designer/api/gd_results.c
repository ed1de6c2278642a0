/* Results of the public API: the summary's cells and each gait's tables, from the rows and
 * the gaits' data files (in memory, or read back from a published run). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dsg_outputs.h"
#include "gd_api_impl.h"

/* The cells of every row as summary.csv (or analysis.csv) writes them. */
static int make_text(gd_results *r)
{
    size_t n = (size_t)(r->n_gaits ? r->n_gaits : 1) * (size_t)(r->n_cols ? r->n_cols : 1);
    r->text = calloc(n, sizeof(char *));
    if (!r->text)
        return -1;
    for (int i = 0; i < r->n_gaits; i++)
        for (int j = 0; j < r->n_cols; j++) {
            char *buf = NULL;
            size_t len = 0;
            FILE *f = open_memstream(&buf, &len);
            if (!f)
                return -1;
            dsg_put_column(f, &dsg_summary_columns[r->col[j]], &r->rows[i]);
            if (fclose(f) != 0) {
                free(buf);
                return -1;
            }
            r->text[(size_t)i * r->n_cols + j] = buf;
        }
    return 0;
}

int gd_results_make(int n_gaits, int analysis, dsg_row *rows, int *ran, dsg_sink *sinks,
                    gd_results **res, char *err, size_t errlen)
{
    gd_results *r = calloc(1, sizeof *r);
    if (r) {
        *r = (gd_results){
            .n_gaits = n_gaits, .analysis = analysis, .rows = rows, .ran = ran, .sinks = sinks};
        r->col = malloc((size_t)dsg_n_summary_columns * sizeof *r->col);
        r->parsed = calloc((size_t)(n_gaits ? n_gaits : 1), sizeof(gd_parsed *));
    }
    if (r && r->col && r->parsed) {
        for (int c = 0; c < dsg_n_summary_columns; c++)
            if (!analysis || dsg_summary_columns[c].analysis)
                r->col[r->n_cols++] = c;
        if (make_text(r) == 0 && gd_results_name_tables(r) == 0) {
            *res = r;
            return GD_OK;
        }
    }
    if (r) {
        gd_results_free(r);
    } else {
        for (int i = 0; sinks && i < n_gaits; i++)
            dsg_sink_free(&sinks[i]);
        free(rows);
        free(ran);
        free(sinks);
    }
    *res = NULL;
    return gd_fail(GD_ENOMEM, err, errlen, "out of memory for the results");
}

static void parsed_free(gd_parsed *p)
{
    free(p->name);
    if (p->columns)
        for (int j = 0; j < p->n_cols; j++)
            free(p->columns[j]);
    if (p->cells)
        for (size_t k = 0; k < (size_t)p->n_rows * p->n_cols; k++)
            free(p->cells[k]);
    free(p->columns);
    free(p->cells);
    free(p->data);
}

void gd_results_free(gd_results *r)
{
    if (!r)
        return;
    for (int i = 0; i < r->n_gaits; i++) {
        if (r->parsed && r->parsed[i] && r->sinks)
            for (int k = 0; k < r->sinks[i].n; k++)
                parsed_free(&r->parsed[i][k]);
        if (r->parsed)
            free(r->parsed[i]);
        if (r->sinks)
            dsg_sink_free(&r->sinks[i]);
        if (r->text)
            for (int j = 0; j < r->n_cols; j++)
                free(r->text[(size_t)i * r->n_cols + j]);
    }
    free(r->parsed);
    free(r->sinks);
    free(r->text);
    free(r->col);
    free(r->rows);
    free(r->ran);
    free(r);
}

int gd_results_n_gaits(const gd_results *r)
{
    return r ? r->n_gaits : 0;
}

int gd_results_ran(const gd_results *r, int gait)
{
    return r && gait >= 0 && gait < r->n_gaits && r->ran[gait];
}

int gd_results_n_columns(const gd_results *r)
{
    return r ? r->n_cols : 0;
}

static const dsg_summary_column *column(const gd_results *r, int col)
{
    return r && col >= 0 && col < r->n_cols ? &dsg_summary_columns[r->col[col]] : NULL;
}

const char *gd_results_column_name(const gd_results *r, int col)
{
    const dsg_summary_column *c = column(r, col);
    return c ? c->name : NULL;
}

const char *gd_results_column_unit(const gd_results *r, int col)
{
    const dsg_summary_column *c = column(r, col);
    return c ? c->unit : NULL;
}

int gd_results_column_is_number(const gd_results *r, int col)
{
    const dsg_summary_column *c = column(r, col);
    return c && c->type != DSG_COL_TEXT;
}

int gd_results_column_index(const gd_results *r, const char *name)
{
    for (int j = 0; r && name && j < r->n_cols; j++)
        if (strcmp(dsg_summary_columns[r->col[j]].name, name) == 0)
            return j;
    return -1;
}

double gd_results_number(const gd_results *r, int gait, int col)
{
    const dsg_summary_column *c = column(r, col);
    if (!c || gait < 0 || gait >= r->n_gaits)
        return NAN;
    const char *p = (const char *)&r->rows[gait] + c->field;
    switch (c->type) {
    case DSG_COL_NUM: {
        double v;
        memcpy(&v, p, sizeof v);
        return v;
    }
    case DSG_COL_INT: {
        int v;
        memcpy(&v, p, sizeof v);
        return v;
    }
    case DSG_COL_LONG: {
        long v;
        memcpy(&v, p, sizeof v);
        return (double)v;
    }
    default:
        return NAN;
    }
}

const char *gd_results_text(const gd_results *r, int gait, int col)
{
    if (!column(r, col) || gait < 0 || gait >= r->n_gaits)
        return NULL;
    return r->text[(size_t)gait * r->n_cols + col];
}
