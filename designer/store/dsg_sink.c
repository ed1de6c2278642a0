#include "dsg_sink.h"

#include <stdlib.h>
#include <string.h>

static int find(const dsg_sink *s, const char *name)
{
    for (int k = 0; k < s->n; k++)
        if (strcmp(s->blobs[k].name, name) == 0)
            return k;
    return -1;
}

int dsg_sink_take(dsg_sink *s, const char *name, char *data, size_t len)
{
    dsg_sink_drop(s, name);
    if (s->n == s->cap) {
        int cap = s->cap ? 2 * s->cap : 8;
        dsg_blob *b = realloc(s->blobs, (size_t)cap * sizeof *b);
        if (!b) {
            free(data);
            return -1;
        }
        s->blobs = b;
        s->cap = cap;
    }
    char *n = strdup(name);
    if (!n) {
        free(data);
        return -1;
    }
    s->blobs[s->n++] = (dsg_blob){.name = n, .data = data, .len = len};
    return 0;
}

const dsg_blob *dsg_sink_find(const dsg_sink *s, const char *name)
{
    int k = find(s, name);
    return k < 0 ? NULL : &s->blobs[k];
}

void dsg_sink_drop(dsg_sink *s, const char *name)
{
    int k = find(s, name);
    if (k < 0)
        return;
    free(s->blobs[k].name);
    free(s->blobs[k].data);
    memmove(s->blobs + k, s->blobs + k + 1, (size_t)(s->n - k - 1) * sizeof *s->blobs);
    s->n--;
}

void dsg_sink_free(dsg_sink *s)
{
    for (int k = 0; k < s->n; k++) {
        free(s->blobs[k].name);
        free(s->blobs[k].data);
    }
    free(s->blobs);
    *s = (dsg_sink){0};
}
