#include "dsg_provenance.h"

#include <stdio.h>
#include <string.h>
#include <unistd.h>
#include <yaml.h>

#include "dsg_io.h"

int dsg_write_config_copy(const char *dir, const dsg_config *cfg, char *err, size_t errlen)
{
    dsg_afile af = {0};
    if (dsg_afile_open(&af, dir, "config.yaml", err, errlen))
        return -1;
    fwrite(cfg->text, 1, cfg->text_len, af.f);
    return dsg_afile_commit(&af, err, errlen);
}

/* The emitter's events, each checked once: a failure sticks in *ok. */
typedef struct {
    yaml_emitter_t e;
    int ok;
} emitter;

static void emit(emitter *m, yaml_event_t *ev)
{
    if (!m->ok)
        yaml_event_delete(ev); /* the emitter takes (and frees) only what it is given */
    else if (!yaml_emitter_emit(&m->e, ev))
        m->ok = 0;
}

static void scalar(emitter *m, const char *text, yaml_scalar_style_t style)
{
    yaml_event_t ev;
    if (yaml_scalar_event_initialize(&ev, NULL, NULL, (yaml_char_t *)text, (int)strlen(text), 1, 1,
                                     style))
        emit(m, &ev);
    else
        m->ok = 0;
}

/* A key and a text value (quoted where YAML would read it as something else). */
static void pair_text(emitter *m, const char *key, const char *value)
{
    scalar(m, key, YAML_PLAIN_SCALAR_STYLE);
    scalar(m, value, YAML_ANY_SCALAR_STYLE);
}

static void pair_int(emitter *m, const char *key, long value)
{
    char buf[32];
    snprintf(buf, sizeof buf, "%ld", value);
    scalar(m, key, YAML_PLAIN_SCALAR_STYLE);
    scalar(m, buf, YAML_PLAIN_SCALAR_STYLE);
}

static void pair_time(emitter *m, const char *key, time_t t)
{
    char buf[32];
    struct tm tm;
    gmtime_r(&t, &tm);
    strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
    scalar(m, key, YAML_PLAIN_SCALAR_STYLE);
    scalar(m, buf, YAML_PLAIN_SCALAR_STYLE);
}

static void start_sequence(emitter *m, const char *key)
{
    yaml_event_t ev;
    scalar(m, key, YAML_PLAIN_SCALAR_STYLE);
    if (yaml_sequence_start_event_initialize(&ev, NULL, NULL, 1, YAML_FLOW_SEQUENCE_STYLE))
        emit(m, &ev);
    else
        m->ok = 0;
}

static void end_sequence(emitter *m)
{
    yaml_event_t ev;
    yaml_sequence_end_event_initialize(&ev);
    emit(m, &ev);
}

static void record(emitter *m, const dsg_config *cfg, const dsg_run_record *r)
{
    yaml_event_t ev;
    yaml_stream_start_event_initialize(&ev, YAML_UTF8_ENCODING);
    emit(m, &ev);
    yaml_document_start_event_initialize(&ev, NULL, NULL, NULL, 0);
    emit(m, &ev);
    yaml_mapping_start_event_initialize(&ev, NULL, NULL, 1, YAML_BLOCK_MAPPING_STYLE);
    emit(m, &ev);
    pair_text(m, "tool", "gaitdesign");
    pair_text(m, "version", dsg_tool_version);
    pair_text(m, "commit", dsg_tool_commit);
    start_sequence(m, "command");
    for (int i = 0; i < r->argc; i++)
        scalar(m, r->argv[i], YAML_DOUBLE_QUOTED_SCALAR_STYLE);
    end_sequence(m);
    pair_text(m, "library", cfg->library);
    pair_text(m, "config", cfg->source);
    char shard[48];
    if (r->merged)
        snprintf(shard, sizeof shard, "merge of %d", r->n_shards);
    else if (r->n_shards > 0)
        snprintf(shard, sizeof shard, "%d/%d", r->shard, r->n_shards);
    else
        snprintf(shard, sizeof shard, "all");
    pair_text(m, "shard", shard);
    if (r->merged) {
        start_sequence(m, "missing_shards");
        for (int i = 0; i < r->n_missing; i++) {
            char k[16];
            snprintf(k, sizeof k, "%d", r->missing[i]);
            scalar(m, k, YAML_PLAIN_SCALAR_STYLE);
        }
        end_sequence(m);
    }
    char host[256] = "unknown";
    if (gethostname(host, sizeof host) != 0)
        snprintf(host, sizeof host, "unknown");
    host[sizeof host - 1] = '\0';
    pair_text(m, "host", host);
    pair_time(m, "start", r->start);
    if (r->end)
        pair_time(m, "end", r->end);
    pair_text(m, "status", r->status);
    pair_int(m, "gaits", r->n_gaits);
    pair_int(m, "failed", r->n_failed);
    yaml_mapping_end_event_initialize(&ev);
    emit(m, &ev);
    yaml_document_end_event_initialize(&ev, 1);
    emit(m, &ev);
    yaml_stream_end_event_initialize(&ev);
    emit(m, &ev);
}

int dsg_write_run_record(const char *dir, const dsg_config *cfg, const dsg_run_record *r, char *err,
                         size_t errlen)
{
    dsg_afile af = {0};
    if (dsg_afile_open(&af, dir, "run.yaml", err, errlen))
        return -1;
    emitter m = {.ok = 1};
    if (!yaml_emitter_initialize(&m.e)) {
        dsg_afile_abort(&af);
        snprintf(err, errlen, "%s/run.yaml: cannot start the YAML emitter", dir);
        return -1;
    }
    yaml_emitter_set_output_file(&m.e, af.f);
    yaml_emitter_set_unicode(&m.e, 1);
    yaml_emitter_set_width(&m.e, -1); /* the command line on one line */
    record(&m, cfg, r);
    if (m.ok && !yaml_emitter_flush(&m.e))
        m.ok = 0;
    yaml_emitter_delete(&m.e);
    if (!m.ok) {
        dsg_afile_abort(&af);
        snprintf(err, errlen, "%s/run.yaml: the YAML emitter failed", dir);
        return -1;
    }
    return dsg_afile_commit(&af, err, errlen);
}
