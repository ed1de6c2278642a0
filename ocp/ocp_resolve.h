/* A gait's fixed-period problem solved at period after period (a resonance curve): laid out
 * once and re-solved by one Ipopt application (ocp_reopt_impl.h), which keeps its set-up and
 * MUMPS' symbolic analysis. Each solve is the last stage of ocp_solve with fixed_period T
 * from a warm start, without the set-up of a new solver at every period. */
#ifndef OCP_RESOLVE_H
#define OCP_RESOLVE_H

#include <stddef.h>

#include "ocp_solve.h"

typedef struct ocp_resolver ocp_resolver;

/* The resolver of prob (and its model and contact, which must outlive it) on opt's mesh;
 * NULL with a message when it cannot be set up, or for a problem with its own period or
 * free parameters (ocp_solve then). */
ocp_resolver *ocp_resolver_new(const ocp_problem *prob, const ocp_options *opt, char *err,
                               size_t errlen);

/* Solves at period T (s) from warm, which must be of the problem's size, with at most
 * max_iter iterations, into res (as ocp_solve: its status, iterations, time, solution and
 * warm start). Returns 0 when the solve ran, -1 on a failure to set it up (a message). */
int ocp_resolver_solve(ocp_resolver *r, double T, const ocp_warm *warm, int max_iter,
                       ocp_result *res, char *err, size_t errlen);

void ocp_resolver_free(ocp_resolver *r);

#endif
