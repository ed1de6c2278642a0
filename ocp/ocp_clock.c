#include "ocp_clock.h"

#include <time.h>

double ocp_clock_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return 1e3 * (double)ts.tv_sec + 1e-6 * (double)ts.tv_nsec;
}

int ocp_halt_code(const volatile sig_atomic_t *stop, double deadline_ms)
{
    if (stop && *stop)
        return 1;
    if (deadline_ms > 0.0 && ocp_clock_ms() > deadline_ms)
        return 2;
    return 0;
}
