/* libFuzzer target: the reader of a shard's part (rows.bin, dsg_shard_parse_part) on
 * arbitrary bytes, as part 0 and as part 1 of the two of parts/part.yaml. Every input is
 * taken or refused with a message naming the part, never a crash, a leak or a read out of
 * bounds (built with ASan and UBSan); a part taken has a row, with a NUL-ended status, for
 * every gait of its part and no other. The seeds (parts/corpus) are the real parts of
 * part.yaml; the build is not checked (commit NULL) so that they stay seeds across
 * commits. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "dsg_config.h"
#include "dsg_run.h"
#include "dsg_shard.h"
#include "dsg_summary.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

typedef struct {
    dsg_config cfg;
    int shard_of[8];
    dsg_row rows[8];
    int done[8], failed[8];
} fuzz_state;

/* Loaded once: the config the seeds ran. */
static fuzz_state *state(void)
{
    static fuzz_state s;
    static int loaded;
    if (loaded)
        return &s;
    char err[1024];
    dsg_run_options ro = dsg_run_options_default();
    if (dsg_config_load_file(GD_FUZZ_DIR "/parts/part.yaml", &s.cfg, err, sizeof err) != 0 ||
        s.cfg.n_gaits > 8 || dsg_shard_of_gaits(&s.cfg, &ro, 2, s.shard_of) != 0)
        abort();
    loaded = 1;
    return &s;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_state *s = state();
    for (int k = 0; k < 2; k++) {
        char err[1024] = "";
        memset(s->done, 0, sizeof s->done);
        int st = dsg_shard_parse_part(data, size, "part.bin", k, 2, &s->cfg, s->shard_of, NULL,
                                      s->rows, s->done, s->failed, err, sizeof err);
        if (st != 0) {
            if (strncmp(err, "part.bin", 8) != 0)
                abort(); /* every refusal names the part */
            continue;
        }
        for (int i = 0; i < s->cfg.n_gaits; i++)
            if (s->done[i] != (s->shard_of[i] == k) ||
                (s->done[i] && !memchr(s->rows[i].status, '\0', sizeof s->rows[i].status)))
                abort();
    }
    return 0;
}
