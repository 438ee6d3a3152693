/*
 * The platform interface: the few things a platform provides to the HAL's fixed-step loop
 * (hal/loop.h). A platform is a directory under platform/ that fills this struct
 * (littlefs style: callbacks plus a context pointer); platform/posix does it for the host
 * simulation, platform/cortex-m for boards.
 */
#ifndef HAL_PLATFORM_H
#define HAL_PLATFORM_H

#include <stdbool.h>
#include <stdint.h>

#include "qs/scalar.h"

struct qs_vehicle;

typedef enum hal_input_kind {
    HAL_INPUT_PULSE_US = 0, /* pulse width, for the pulse family */
    HAL_INPUT_DSHOT_VALUE,  /* decoded 11-bit DShot value */
    HAL_INPUT_DSHOT_FRAME   /* raw 16-bit DShot frame (checksum not yet checked) */
} hal_input_kind;

typedef struct hal_input {
    hal_input_kind kind;
    qs_scalar pulse_us; /* HAL_INPUT_PULSE_US */
    uint16_t dshot;     /* HAL_INPUT_DSHOT_VALUE / _FRAME */
} hal_input;

typedef struct hal_platform {
    void *context; /* passed back to every callback */
    /* Free-running microsecond clock (simulated or real), wraps modulo 2^32. */
    uint32_t (*micros)(void *context);
    /* Latest input of channel 0..3 since the last call: true and *out filled, or false
       when nothing new arrived (the ESC then keeps its command until its timeout). */
    bool (*read_input)(void *context, unsigned channel, hal_input *out);
    /* Output sink, called after every step: 0 to go on, negative to stop the loop. */
    int (*publish)(void *context, const struct qs_vehicle *v);
} hal_platform;

#endif /* HAL_PLATFORM_H */
