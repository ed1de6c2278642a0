#include "ocp_mumps_lock.h"

#include <pthread.h>

/* The one lock of the process: it guards a library without reentrancy, no data of ours. */
static pthread_mutex_t mumps = PTHREAD_MUTEX_INITIALIZER;
static pthread_once_t at_fork = PTHREAD_ONCE_INIT;

static void take(void)
{
    pthread_mutex_lock(&mumps);
}

static void give(void)
{
    pthread_mutex_unlock(&mumps);
}

static void register_fork(void)
{
    pthread_atfork(take, give, give);
}

void ocp_mumps_enter(void)
{
    pthread_once(&at_fork, register_fork);
    take();
}

void ocp_mumps_leave(void)
{
    give();
}
