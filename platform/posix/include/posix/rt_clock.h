/*
 * The real-time pacing of a host loop: steps on absolute deadlines t_k = t_0 + k T
 * (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME)), so the schedule never drifts: a step
 * that starts late runs late, and the next one is still due at its own deadline. Every wake
 * is measured against its deadline (the period jitter), and a step that starts a whole
 * period or more after its deadline is an overrun, counted. When the process may, the loop
 * runs under SCHED_FIFO (priority 10) with its memory locked (mlockall); when it may not, a
 * note says so and it runs on.
 */
#ifndef POSIX_RT_CLOCK_H
#define POSIX_RT_CLOCK_H

#include <stdbool.h>
#include <stdint.h>
#include <time.h>

#include "posix/text_file.h"

/* Lateness histogram: 1 us bins up to 20 ms, the last bin holds everything later. */
#define POSIX_RT_BINS 20001

typedef struct posix_rt {
    int64_t period_ns;
    struct timespec t0;     /* deadline of step 0 */
    uint64_t k;             /* the next step's index */
    uint64_t overruns;      /* steps started a period or more after their deadline */
    uint64_t samples;
    int64_t max_late_ns;
    bool fifo, locked;      /* SCHED_FIFO and mlockall granted */
    uint32_t hist[POSIX_RT_BINS];
} posix_rt;

/*
 * Start the schedule at rate_hz (> 0) from now; realtime: try SCHED_FIFO and mlockall.
 * note gets a line for what was refused (empty when nothing was), for the caller to print.
 */
void posix_rt_init(posix_rt *rt, double rate_hz, bool realtime, char note[POSIX_MSG_MAX]);

/* Sleep until step k's deadline (at once if it has passed), record the lateness, k++. */
void posix_rt_wait(posix_rt *rt);

/* Seconds since step 0's deadline, on CLOCK_MONOTONIC: the wall clock of the run. */
double posix_rt_elapsed_s(const posix_rt *rt);

/* The lateness's median, 99th percentile and maximum, in us (0 without samples). */
void posix_rt_stats(const posix_rt *rt, double *p50_us, double *p99_us, double *max_us);

#endif /* POSIX_RT_CLOCK_H */
