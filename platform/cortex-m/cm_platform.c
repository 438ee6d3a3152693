#include "cm_platform.h"

static uint32_t cm_micros(void *context)
{
    const cm_platform *p = context;
    return p->loop->served * p->dt_us; /* wraps modulo 2^32 like the HAL expects */
}

static bool cm_read_input(void *context, unsigned channel, hal_input *out)
{
    cm_platform *p = context;
    return p->read_input(p->board, channel, out);
}

static int cm_publish(void *context, const struct qs_vehicle *v)
{
    cm_platform *p = context;
    p->published++;
    return p->publish != NULL ? p->publish(p->board, v) : 0;
}

void cm_platform_init(cm_platform *p, const cm_loop *loop, uint32_t dt_us,
                      bool (*read_input)(void *board, unsigned channel, hal_input *out),
                      int (*publish)(void *board, const struct qs_vehicle *v), void *board)
{
    p->loop = loop;
    p->dt_us = dt_us;
    p->read_input = read_input;
    p->publish = publish;
    p->board = board;
    p->published = 0;
    p->platform.context = p;
    p->platform.micros = cm_micros;
    p->platform.read_input = cm_read_input;
    p->platform.publish = cm_publish;
}
