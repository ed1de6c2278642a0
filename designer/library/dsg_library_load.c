#include "dsg_library_load.h"

#include "dsg_file_names.h"

static int checked(int status, dsg_config *cfg, char *err, size_t errlen)
{
    if (status)
        return status;
    if (dsg_file_names_check(cfg, err, errlen)) {
        dsg_config_free(cfg);
        return -1;
    }
    return 0;
}

int dsg_library_load_file(const char *path, dsg_config *cfg, char *err, size_t errlen)
{
    return checked(dsg_config_load_file(path, cfg, err, errlen), cfg, err, errlen);
}

int dsg_library_load_file_progress(const char *path, FILE *progress, dsg_config *cfg, char *err,
                                   size_t errlen)
{
    return checked(dsg_config_load_file_progress(path, progress, cfg, err, errlen), cfg, err,
                   errlen);
}

int dsg_library_load_data(const char *yaml, size_t len, const char *source, dsg_config *cfg,
                          char *err, size_t errlen)
{
    return checked(dsg_config_load_data(yaml, len, source, cfg, err, errlen), cfg, err, errlen);
}
