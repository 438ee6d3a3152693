#include "posix/rt_clock.h"

#include <errno.h>
#include <sched.h>
#include <string.h>
#include <sys/mman.h>

#define NS_PER_S 1000000000LL

static int64_t ns_of(const struct timespec *t)
{
    return (int64_t)t->tv_sec * NS_PER_S + t->tv_nsec;
}

static struct timespec ts_of(int64_t ns)
{
    struct timespec t = { .tv_sec = (time_t)(ns / NS_PER_S), .tv_nsec = (long)(ns % NS_PER_S) };
    return t;
}

void posix_rt_init(posix_rt *rt, double rate_hz, bool realtime, char note[POSIX_MSG_MAX])
{
    memset(rt, 0, sizeof *rt);
    note[0] = '\0';
    rt->period_ns = (int64_t)(1e9 / rate_hz + 0.5);
    if (realtime) {
        struct sched_param sp = { .sched_priority = 10 };
        rt->fifo = sched_setscheduler(0, SCHED_FIFO, &sp) == 0;
        const int e1 = errno;
        rt->locked = mlockall(MCL_CURRENT | MCL_FUTURE) == 0;
        if (!rt->fifo || !rt->locked)
            (void)posix_fail(note, "note: %s%s%s (not permitted here: %s); running on with the "
                                   "normal scheduler, expect more jitter",
                             rt->fifo ? "" : "SCHED_FIFO", !rt->fifo && !rt->locked ? " and " : "",
                             rt->locked ? "" : "mlockall", strerror(rt->fifo ? errno : e1));
    }
    (void)clock_gettime(CLOCK_MONOTONIC, &rt->t0);
}

void posix_rt_wait(posix_rt *rt)
{
    const int64_t deadline = ns_of(&rt->t0) + (int64_t)rt->k * rt->period_ns;
    struct timespec now;
    (void)clock_gettime(CLOCK_MONOTONIC, &now);
    if (ns_of(&now) < deadline) {
        const struct timespec d = ts_of(deadline);
        while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &d, NULL) == EINTR) {
        }
        (void)clock_gettime(CLOCK_MONOTONIC, &now);
    }
    const int64_t late = ns_of(&now) - deadline;
    if (late >= rt->period_ns)
        rt->overruns++;
    if (late > rt->max_late_ns)
        rt->max_late_ns = late;
    int64_t bin = late / 1000;
    if (bin < 0)
        bin = 0;
    if (bin >= POSIX_RT_BINS)
        bin = POSIX_RT_BINS - 1;
    rt->hist[bin]++;
    rt->samples++;
    rt->k++;
}

double posix_rt_elapsed_s(const posix_rt *rt)
{
    struct timespec now;
    (void)clock_gettime(CLOCK_MONOTONIC, &now);
    return (double)(ns_of(&now) - ns_of(&rt->t0)) * 1e-9;
}

/* The bin holding the q-th quantile's sample (1 us bins: the bin's upper edge). */
static double quantile_us(const posix_rt *rt, double q)
{
    const uint64_t want = (uint64_t)(q * (double)(rt->samples - 1)) + 1;
    uint64_t seen = 0;
    for (int b = 0; b < POSIX_RT_BINS; b++) {
        seen += rt->hist[b];
        if (seen >= want)
            return (double)(b + 1);
    }
    return (double)POSIX_RT_BINS;
}

void posix_rt_stats(const posix_rt *rt, double *p50_us, double *p99_us, double *max_us)
{
    if (rt->samples == 0) {
        *p50_us = *p99_us = *max_us = 0;
        return;
    }
    *p50_us = quantile_us(rt, 0.50);
    *p99_us = quantile_us(rt, 0.99);
    *max_us = (double)rt->max_late_ns * 1e-3;
}
