/* libFuzzer target: the config loader and validator (SPEC 7) on arbitrary bytes. Every
 * input must load, or fail with a message that names the source, never crash, leak or
 * read out of bounds (built with ASan and UBSan). */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "dsg_config.h"
#include "dsg_library_load.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    dsg_config cfg;
    char err[1024];
    err[0] = '\0';
    if (dsg_library_load_data((const char *)data, size, "fuzz.yaml", &cfg, err, sizeof err) == 0) {
        if (cfg.n_gaits < 1)
            abort(); /* a valid config has at least one gait */
        dsg_config_free(&cfg);
    } else if (strncmp(err, "fuzz.yaml", 9) != 0) {
        abort(); /* every error names its file */
    }
    return 0;
}
