/* Ipopt's linear solver, MUMPS as Debian builds it (libmumps-seq), is not reentrant: the
 * solves of concurrent runs in one process (threads of an API user) take turns. A leaf, so
 * that both Ipopt bindings share it. */
#ifndef OCP_MUMPS_LOCK_H
#define OCP_MUMPS_LOCK_H

#ifdef __cplusplus
extern "C" {
#endif

/* Around every call into Ipopt that may create, use or free a MUMPS instance. A fork while
 * another thread holds it waits for it (a worker process starts with it free). */
void ocp_mumps_enter(void);
void ocp_mumps_leave(void);

#ifdef __cplusplus
}
#endif

#endif
