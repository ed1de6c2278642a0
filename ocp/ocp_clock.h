/* The clock and the halt rule every solve checks: a leaf, so that the solver driver and the
 * Ipopt binding share it without depending on each other. */
#ifndef OCP_CLOCK_H
#define OCP_CLOCK_H

#include <signal.h>

/* Now on the clock of ocp_options.deadline_ms (CLOCK_MONOTONIC, ms). */
double ocp_clock_ms(void);

/* 1 when the stop flag (may be NULL) is set, 2 past the deadline (ms; 0: none), else 0. */
int ocp_halt_code(const volatile sig_atomic_t *stop, double deadline_ms);

#endif
