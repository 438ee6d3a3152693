/*
 * Board image (link-only here: STM32F405, STM32H743, STM32F103, STM32G071): the rigid
 * model at 1 kHz on the SysTick loop, its four ESC inputs through the HAL.
 *
 * The pulse input is a stub, honestly so: a fixed command table (rest, spin up, hover at
 * the hover pulse of the paper-table1 vehicle) stands in for the capture driver. On a real
 * board the flight controller's four motor outputs are wired to timer input-capture
 * channels (e.g. STM32F405 TIM2 CH1..CH4 at a 1 MHz timebase, rising/falling edge pair per
 * pulse, or DMA burst capture for DShot), and read_input returns each channel's latest
 * width; publish would feed the flight controller's sensor inputs (an emulated IMU on
 * SPI, or a serial link). The processor runs on its reset clock (CM_CPU_HZ: the internal
 * RC oscillator); bringing up the PLL is board code outside this project. No semihosting.
 */
#include <stdint.h>

#include "cm_loop.h"
#include "cm_platform.h"
#include "hal/esc.h"
#include "hal/loop.h"
#include "qs/params.h"
#include "qs/vehicle.h"

#ifndef CM_CPU_HZ
#error "CM_CPU_HZ: the board's processor clock after reset (set by platform/cortex-m/CMakeLists.txt)"
#endif

#define RATE_HZ 1000u
#define DT_US (1000000u / RATE_HZ)

/* The stub's command table: from tick `from`, every motor gets pulse_us. */
static const struct {
    uint32_t from;
    float pulse_us;
} hover_table[] = {
    { 0, 1000.0f },    /* armed, motors stopped, on the ground */
    { 500, 1650.0f },  /* spin up and climb */
    { 1500, 1600.0f }, /* about hover for paper-table1 through the default motor map */
};

static bool stub_read_input(void *board, unsigned channel, hal_input *out)
{
    const cm_loop *loop = board;
    (void)channel;
    unsigned j = 0;
    while (j + 1 < sizeof hover_table / sizeof hover_table[0] &&
           hover_table[j + 1].from <= loop->served)
        j++;
    out->kind = HAL_INPUT_PULSE_US;
    out->pulse_us = (qs_scalar)hover_table[j].pulse_us;
    out->dshot = 0;
    return true;
}

/* One vehicle instance, statically allocated (its size is the RAM figure of the README). */
qs_vehicle cm_vehicle;
hal_loop cm_hal_loop;
static cm_loop loop;
static cm_platform platform;

static int tick(void *context)
{
    return hal_loop_tick(context);
}

int main(void)
{
    qs_params p;
    qs_frame frame;
#if QS_FIXED
    /* A fixed-point build: the paper model in integers (the rigid model's integer step is
       not there yet), the paper's vehicle and numbering. */
    p = qs_preset_paper_table1;
    if (qs_frame_preset(QS_FRAME_PAPER, &p, &frame) != QS_OK ||
        qs_vehicle_init_class(&cm_vehicle, &qs_model_paper_q, &p, &frame, QS_K(0.001), NULL) !=
            QS_OK)
        return 1;
#else
    /* The rigid model's default vehicle, in its own (PX4's) motor numbering. */
    p = qs_preset_x500;
    if (qs_frame_from_params(&p, &frame) != QS_OK ||
        /* By class: the image links the rigid model only. */
        qs_vehicle_init_class(&cm_vehicle, &qs_model_rigid, &p, &frame, QS_K(0.001), NULL) != QS_OK)
        return 1;
#endif
    cm_platform_init(&platform, &loop, DT_US, stub_read_input, NULL, &loop);
    hal_esc_config cfg;
    hal_esc_config_default(&cfg, HAL_ESC_PWM);
    if (hal_loop_init(&cm_hal_loop, &platform.platform, &cm_vehicle, &p, &cfg) != QS_OK)
        return 1;
    cm_loop_start(&loop, CM_CPU_HZ, RATE_HZ);
    for (;;)
        (void)cm_loop_run(&loop, UINT32_MAX, tick, &cm_hal_loop);
}
