/*
 * hal_platform (hal/platform.h) for a Cortex-M board run by cm_loop: the clock is the
 * loop's tick count (t_k = k dt, microseconds, the time tick k was due), the pulse inputs
 * come from the board's capture driver, and publish hands each new state to the board.
 */
#ifndef CM_PLATFORM_H
#define CM_PLATFORM_H

#include <stdbool.h>
#include <stdint.h>

#include "cm_loop.h"
#include "hal/platform.h"

typedef struct cm_platform {
    hal_platform platform;    /* filled by cm_platform_init; context = this struct */
    const cm_loop *loop;      /* its served count is the clock */
    uint32_t dt_us;           /* step, whole microseconds */
    /* Board capture driver: latest input of channel 0..3, as hal_platform.read_input. */
    bool (*read_input)(void *board, unsigned channel, hal_input *out);
    /* Board output, as hal_platform.publish; NULL: states are only counted. */
    int (*publish)(void *board, const struct qs_vehicle *v);
    void *board;
    uint32_t published;       /* states published */
} cm_platform;

/* Set up p; it must not move afterwards (platform.context points to it). */
void cm_platform_init(cm_platform *p, const cm_loop *loop, uint32_t dt_us,
                      bool (*read_input)(void *board, unsigned channel, hal_input *out),
                      int (*publish)(void *board, const struct qs_vehicle *v), void *board);

#endif /* CM_PLATFORM_H */
