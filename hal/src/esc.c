#include "hal/esc.h"
#include "qs/names.h"

#include <stddef.h>
#include <string.h>

const char *const hal_esc_protocol_names[HAL_ESC_PROTOCOL_COUNT] = {
    "pwm",      "oneshot125", "oneshot42", "multishot",
    "dshot150", "dshot300",   "dshot600",  "dshot1200",
};

/* Calibrated endpoints of the pulse family, us, in hal_esc_protocol order. */
typedef struct {
    qs_scalar min_us, max_us;
} pulse_endpoints;

static const pulse_endpoints pulse_table[HAL_ESC_MULTISHOT + 1] = {
    { QS_K(1000.0), QS_K(2000.0) },
    { QS_K(125.0), QS_K(250.0) },
    { QS_K(42.0), QS_K(84.0) },
    { QS_K(5.0), QS_K(25.0) },
};

/* Share of the span by which the reject window extends beyond each endpoint. */
#define REJECT_MARGIN QS_K(0.25)

#define DSHOT_VALUE_MAX 2047u
#define DSHOT_THROTTLE_MIN 48u
/* c = (value - 47) / 2000, as a multiply (no division per input). 1/2000 rounds the same
   way in both scalar types, and 2000 * it is exactly 1, so 2047 gives c = 1 exactly. */
#define DSHOT_INV_STEPS QS_K(0.0005)

qs_err hal_esc_protocol_by_name(const char *name, hal_esc_protocol *out)
{
    if (name == NULL || out == NULL)
        return QS_ERR_ARG;
    const int i = qs_name_index(hal_esc_protocol_names, HAL_ESC_PROTOCOL_COUNT, name);
    if (i < 0)
        return QS_ERR_UNKNOWN_NAME;
    *out = (hal_esc_protocol)i;
    return QS_OK;
}

bool hal_esc_protocol_is_pulse(hal_esc_protocol p)
{
    return p >= HAL_ESC_PWM && p <= HAL_ESC_MULTISHOT;
}

static bool protocol_known(hal_esc_protocol p)
{
    return p >= HAL_ESC_PWM && p < HAL_ESC_PROTOCOL_COUNT;
}

void hal_esc_config_default(hal_esc_config *cfg, hal_esc_protocol p)
{
    if (cfg == NULL)
        return;
    /* DShot (and an unknown p) leaves the pulse fields 0: unused by DShot, and an unknown
       protocol is refused by hal_esc_init anyway. */
    *cfg = (hal_esc_config){
        .protocol = p,
        .signal_timeout_us = 100000u,
        .require_arming = false,
        .arming_time_us = 500000u,
        .dshot_bidirectional = false,
    };
    if (hal_esc_protocol_is_pulse(p)) {
        const pulse_endpoints *e = &pulse_table[p];
        const qs_scalar margin = REJECT_MARGIN * (e->max_us - e->min_us);
        cfg->min_pulse_us = e->min_us;
        cfg->max_pulse_us = e->max_us;
        cfg->reject_below_us = e->min_us - margin;
        cfg->reject_above_us = e->max_us + margin;
    }
}

qs_err hal_esc_init(hal_esc *esc, const hal_esc_config *cfg, uint32_t now_us)
{
    if (esc == NULL || cfg == NULL || !protocol_known(cfg->protocol))
        return QS_ERR_ARG;
    qs_scalar inv_span = QS_K(0.0);
    if (hal_esc_protocol_is_pulse(cfg->protocol)) {
        /* Written so NaN fails every comparison; infinities fail the span checks. */
        if (!qs_isfinite(cfg->reject_below_us) || !qs_isfinite(cfg->reject_above_us) ||
            !(cfg->reject_below_us <= cfg->min_pulse_us && cfg->min_pulse_us < cfg->max_pulse_us &&
              cfg->max_pulse_us <= cfg->reject_above_us))
            return QS_ERR_ARG;
        const qs_scalar span = cfg->max_pulse_us - cfg->min_pulse_us;
        if (!qs_isfinite(span))
            return QS_ERR_ARG;
        inv_span = QS_K(1.0) / span;
        /* A subnormal span would make the reciprocal infinite. */
        if (!qs_isfinite(inv_span))
            return QS_ERR_ARG;
    }
    *esc = (hal_esc){
        .cfg = *cfg,
        .inv_span_1_us = inv_span,
        .command = QS_K(0.0),
        .has_signal = false,
        .armed = !cfg->require_arming,
        .zero_seen = false,
        .last_valid_us = now_us,
        .zero_since_us = now_us,
    };
    return QS_OK;
}

static hal_esc_status status_of(const hal_esc *esc)
{
    if (!esc->has_signal)
        return HAL_ESC_NO_SIGNAL;
    return esc->armed ? HAL_ESC_RUNNING : HAL_ESC_DISARMED;
}

/* Signal-loss check, run by every entry point so a gap counts even when poll was not
   called in between (an arming ESC must then re-arm before the new input takes effect). */
static void failsafe(hal_esc *esc, uint32_t now_us)
{
    if (!esc->has_signal || (uint32_t)(now_us - esc->last_valid_us) <= esc->cfg.signal_timeout_us)
        return;
    esc->command = QS_K(0.0);
    esc->has_signal = false;
    esc->count.signal_losses++;
    if (esc->cfg.require_arming)
        esc->armed = false;
    esc->zero_seen = false;
}

static void try_arm(hal_esc *esc, uint32_t now_us)
{
    if (esc->zero_seen && (uint32_t)(now_us - esc->zero_since_us) >= esc->cfg.arming_time_us)
        esc->armed = true;
}

/*
 * A valid input meaning command c (in [0, 1]). zero_throttle: the input is a zero throttle
 * that counts toward arming (false for DShot special commands: they stop the motor but
 * break the continuous run of zeros).
 */
static hal_esc_status accept(hal_esc *esc, qs_scalar c, bool zero_throttle, uint32_t now_us)
{
    esc->count.valid++;
    esc->has_signal = true;
    esc->last_valid_us = now_us;
    if (!esc->armed) {
        if (!zero_throttle) {
            esc->zero_seen = false;
            if (c > QS_K(0.0))
                esc->count.disarmed_drops++;
            esc->command = QS_K(0.0);
            return HAL_ESC_DISARMED;
        }
        if (!esc->zero_seen) {
            esc->zero_seen = true;
            esc->zero_since_us = now_us;
        }
        try_arm(esc, now_us);
        if (!esc->armed) {
            esc->command = QS_K(0.0);
            return HAL_ESC_DISARMED;
        }
    }
    esc->command = c;
    return HAL_ESC_RUNNING;
}

static hal_esc_status reject_invalid(hal_esc *esc)
{
    esc->count.invalid++;
    return HAL_ESC_REJECTED;
}

hal_esc_status hal_esc_decode_pulse(hal_esc *esc, qs_scalar pulse_us, uint32_t now_us)
{
    failsafe(esc, now_us);
    const hal_esc_config *cfg = &esc->cfg;
    /* The window is finite, so NaN and infinities fail this test too. */
    if (!hal_esc_protocol_is_pulse(cfg->protocol) ||
        !(pulse_us >= cfg->reject_below_us && pulse_us <= cfg->reject_above_us))
        return reject_invalid(esc);
    qs_scalar c;
    /* Endpoints by comparison, not by the multiply, so they give exactly 0 and 1 for any
       calibration (s * (1/s) need not round to 1). */
    if (pulse_us <= cfg->min_pulse_us) {
        if (pulse_us < cfg->min_pulse_us)
            esc->count.clamped++;
        c = QS_K(0.0);
    } else if (pulse_us >= cfg->max_pulse_us) {
        if (pulse_us > cfg->max_pulse_us)
            esc->count.clamped++;
        c = QS_K(1.0);
    } else {
        c = (pulse_us - cfg->min_pulse_us) * esc->inv_span_1_us;
        /* Rounding of the reciprocal could push a pulse just below max past 1. */
        if (c > QS_K(1.0))
            c = QS_K(1.0);
    }
    return accept(esc, c, c == QS_K(0.0), now_us);
}

/* DShot value after the signal-loss check. */
static hal_esc_status dshot_value(hal_esc *esc, unsigned value, uint32_t now_us)
{
    if (hal_esc_protocol_is_pulse(esc->cfg.protocol) || value > DSHOT_VALUE_MAX)
        return reject_invalid(esc);
    if (value == 0u)
        return accept(esc, QS_K(0.0), true, now_us);
    if (value < DSHOT_THROTTLE_MIN) {
        esc->count.dshot_commands++;
        return accept(esc, QS_K(0.0), false, now_us);
    }
    const qs_scalar c = (qs_scalar)(value - (DSHOT_THROTTLE_MIN - 1u)) * DSHOT_INV_STEPS;
    return accept(esc, c, false, now_us);
}

hal_esc_status hal_esc_decode_dshot(hal_esc *esc, uint16_t value, uint32_t now_us)
{
    failsafe(esc, now_us);
    return dshot_value(esc, value, now_us);
}

static unsigned dshot_crc(unsigned v12, bool bidirectional)
{
    const unsigned crc = (v12 ^ (v12 >> 4) ^ (v12 >> 8)) & 0xFu;
    return bidirectional ? (~crc & 0xFu) : crc;
}

hal_esc_status hal_esc_decode_dshot_frame(hal_esc *esc, uint16_t frame, uint32_t now_us)
{
    failsafe(esc, now_us);
    /* A frame on a pulse ESC is the wrong kind of input, not a checksum error. */
    if (hal_esc_protocol_is_pulse(esc->cfg.protocol))
        return reject_invalid(esc);
    const unsigned f = frame;
    if ((f & 0xFu) != dshot_crc(f >> 4, esc->cfg.dshot_bidirectional)) {
        esc->count.bad_checksum++;
        return HAL_ESC_REJECTED;
    }
    /* The telemetry-request bit (f >> 4 & 1) is not modelled. */
    return dshot_value(esc, f >> 5, now_us);
}

uint16_t hal_dshot_frame(uint16_t value, bool telemetry, bool bidirectional)
{
    /* Masked so an out-of-range value still yields a well-formed frame. */
    const unsigned v12 = ((value & DSHOT_VALUE_MAX) << 1) | (telemetry ? 1u : 0u);
    return (uint16_t)((v12 << 4) | dshot_crc(v12, bidirectional));
}

hal_esc_status hal_esc_poll(hal_esc *esc, uint32_t now_us)
{
    failsafe(esc, now_us);
    if (!esc->armed && esc->has_signal)
        try_arm(esc, now_us);
    return status_of(esc);
}
