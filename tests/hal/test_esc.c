/* ESC decode: pulse protocols, signal loss, arming, DShot values and frames (hal/esc.h). */
#include "hal/esc.h"

#include "qs_test.h"

#define TIMEOUT_US 100000u
#define ARMING_US 500000u

static hal_esc start(hal_esc_protocol p, bool arming, uint32_t now_us)
{
    hal_esc_config cfg;
    hal_esc_config_default(&cfg, p);
    cfg.require_arming = arming;
    hal_esc esc;
    QS_CHECK_INT(hal_esc_init(&esc, &cfg, now_us), QS_OK);
    return esc;
}

static void test_names(void)
{
    static const char *const want[HAL_ESC_PROTOCOL_COUNT] = {
        "pwm", "oneshot125", "oneshot42", "multishot",
        "dshot150", "dshot300", "dshot600", "dshot1200",
    };
    for (int i = 0; i < HAL_ESC_PROTOCOL_COUNT; i++) {
        hal_esc_protocol p = HAL_ESC_PROTOCOL_COUNT;
        QS_CHECK_STREQ(hal_esc_protocol_names[i], want[i]);
        QS_CHECK_INT(hal_esc_protocol_by_name(want[i], &p), QS_OK);
        QS_CHECK_INT(p, i);
        QS_CHECK(hal_esc_protocol_is_pulse((hal_esc_protocol)i) == (i <= HAL_ESC_MULTISHOT));
    }
    hal_esc_protocol p = HAL_ESC_DSHOT300;
    QS_CHECK_INT(hal_esc_protocol_by_name("dshot", &p), QS_ERR_UNKNOWN_NAME);
    QS_CHECK_INT(hal_esc_protocol_by_name("PWM", &p), QS_ERR_UNKNOWN_NAME);
    QS_CHECK_INT(p, HAL_ESC_DSHOT300); /* untouched */
    QS_CHECK_INT(hal_esc_protocol_by_name(NULL, &p), QS_ERR_ARG);
    QS_CHECK_INT(hal_esc_protocol_by_name("pwm", NULL), QS_ERR_ARG);
    QS_CHECK(!hal_esc_protocol_is_pulse(HAL_ESC_PROTOCOL_COUNT));
}

static void test_init_errors(void)
{
    hal_esc esc;
    hal_esc_config cfg, bad;
    hal_esc_config_default(&cfg, HAL_ESC_PWM);
    QS_CHECK_INT(hal_esc_init(NULL, &cfg, 0), QS_ERR_ARG);
    QS_CHECK_INT(hal_esc_init(&esc, NULL, 0), QS_ERR_ARG);
    bad = cfg;
    bad.protocol = HAL_ESC_PROTOCOL_COUNT;
    QS_CHECK_INT(hal_esc_init(&esc, &bad, 0), QS_ERR_ARG);
    bad = cfg;
    bad.max_pulse_us = bad.min_pulse_us; /* min < max required */
    QS_CHECK_INT(hal_esc_init(&esc, &bad, 0), QS_ERR_ARG);
    bad = cfg;
    bad.min_pulse_us = QS_K(2100.0);
    QS_CHECK_INT(hal_esc_init(&esc, &bad, 0), QS_ERR_ARG);
    bad = cfg;
    bad.reject_below_us = QS_K(1001.0);
    QS_CHECK_INT(hal_esc_init(&esc, &bad, 0), QS_ERR_ARG);
    bad = cfg;
    bad.reject_above_us = QS_K(1999.0);
    QS_CHECK_INT(hal_esc_init(&esc, &bad, 0), QS_ERR_ARG);
    bad = cfg;
    bad.min_pulse_us = (qs_scalar)NAN;
    QS_CHECK_INT(hal_esc_init(&esc, &bad, 0), QS_ERR_ARG);
    bad = cfg;
    bad.reject_above_us = (qs_scalar)INFINITY;
    QS_CHECK_INT(hal_esc_init(&esc, &bad, 0), QS_ERR_ARG);
    /* Endpoints equal to the window edges are allowed (no clamping band). */
    bad = cfg;
    bad.reject_below_us = bad.min_pulse_us;
    bad.reject_above_us = bad.max_pulse_us;
    QS_CHECK_INT(hal_esc_init(&esc, &bad, 0), QS_OK);
    /* DShot ignores the pulse fields. */
    hal_esc_config_default(&cfg, HAL_ESC_DSHOT600);
    QS_CHECK_INT(hal_esc_init(&esc, &cfg, 0), QS_OK);
}

/* Endpoints from the protocol table; window = endpoints -+ span / 4, worked out by hand. */
typedef struct {
    hal_esc_protocol p;
    double min_us, max_us, lo_us, hi_us, mid_us, quarter_us;
} pulse_case;

static const pulse_case pulse_cases[] = {
    /* span 1000, margin 250 */
    { HAL_ESC_PWM, 1000.0, 2000.0, 750.0, 2250.0, 1500.0, 1250.0 },
    /* span 125, margin 31.25 */
    { HAL_ESC_ONESHOT125, 125.0, 250.0, 93.75, 281.25, 187.5, 156.25 },
    /* span 42, margin 10.5 */
    { HAL_ESC_ONESHOT42, 42.0, 84.0, 31.5, 94.5, 63.0, 52.5 },
    /* span 20, margin 5 */
    { HAL_ESC_MULTISHOT, 5.0, 25.0, 0.0, 30.0, 15.0, 10.0 },
};

static void test_pulse_protocol(const pulse_case *k)
{
    hal_esc_config cfg;
    hal_esc_config_default(&cfg, k->p);
    QS_CHECK(cfg.min_pulse_us == QS_K(k->min_us));
    QS_CHECK(cfg.max_pulse_us == QS_K(k->max_us));
    QS_CHECK(cfg.reject_below_us == QS_K(k->lo_us));
    QS_CHECK(cfg.reject_above_us == QS_K(k->hi_us));
    QS_CHECK_INT(cfg.signal_timeout_us, TIMEOUT_US);
    QS_CHECK_INT(cfg.arming_time_us, ARMING_US);
    QS_CHECK(!cfg.require_arming);

    hal_esc esc;
    QS_CHECK_INT(hal_esc_init(&esc, &cfg, 0), QS_OK);
    QS_CHECK_INT(hal_esc_poll(&esc, 0), HAL_ESC_NO_SIGNAL);
    QS_CHECK(hal_esc_command(&esc) == QS_K(0.0));

    const double span = k->max_us - k->min_us;
    uint32_t t = 1000;
    QS_CHECK_INT(hal_esc_decode_pulse(&esc, QS_K(k->max_us), t++), HAL_ESC_RUNNING);
    QS_CHECK(hal_esc_command(&esc) == QS_K(1.0));
    QS_CHECK_INT(hal_esc_decode_pulse(&esc, QS_K(k->min_us), t++), HAL_ESC_RUNNING);
    QS_CHECK(hal_esc_command(&esc) == QS_K(0.0));
    /* These spans satisfy span * (1 / span) == 1 in both types, and span / 2, span / 4 are
       exact, so the midpoint and quarter point are exact too. */
    QS_CHECK_INT(hal_esc_decode_pulse(&esc, QS_K(k->mid_us), t++), HAL_ESC_RUNNING);
    QS_CHECK(hal_esc_command(&esc) == QS_K(0.5));
    QS_CHECK_INT(hal_esc_decode_pulse(&esc, QS_K(k->quarter_us), t++), HAL_ESC_RUNNING);
    QS_CHECK(hal_esc_command(&esc) == QS_K(0.25));
    /* A tenth of the span: 0.1 within rounding. */
    QS_CHECK_INT(hal_esc_decode_pulse(&esc, QS_K(k->min_us + 0.1 * span), t++), HAL_ESC_RUNNING);
    QS_CHECK_NEAR(hal_esc_command(&esc), 0.1, 8 * QS_SCALAR_EPSILON);
    QS_CHECK_INT(esc.count.clamped, 0);
    QS_CHECK_INT(esc.count.valid, 5);

    /* Inside the window, outside the endpoints: clamped, counted, valid. The window edges
       themselves still belong to it. */
    QS_CHECK_INT(hal_esc_decode_pulse(&esc, QS_K(k->max_us + 0.1 * span), t++), HAL_ESC_RUNNING);
    QS_CHECK(hal_esc_command(&esc) == QS_K(1.0));
    QS_CHECK_INT(esc.count.clamped, 1);
    QS_CHECK_INT(hal_esc_decode_pulse(&esc, QS_K(k->min_us - 0.1 * span), t++), HAL_ESC_RUNNING);
    QS_CHECK(hal_esc_command(&esc) == QS_K(0.0));
    QS_CHECK_INT(esc.count.clamped, 2);
    QS_CHECK_INT(hal_esc_decode_pulse(&esc, QS_K(k->hi_us), t++), HAL_ESC_RUNNING);
    QS_CHECK(hal_esc_command(&esc) == QS_K(1.0));
    QS_CHECK_INT(hal_esc_decode_pulse(&esc, QS_K(k->lo_us), t++), HAL_ESC_RUNNING);
    QS_CHECK(hal_esc_command(&esc) == QS_K(0.0));
    QS_CHECK_INT(esc.count.clamped, 4);
    QS_CHECK_INT(esc.count.valid, 9);
    QS_CHECK_INT(esc.count.invalid, 0);

    /* Outside the window, and non-finite: rejected, counted, command unchanged. */
    QS_CHECK_INT(hal_esc_decode_pulse(&esc, QS_K(k->mid_us), t++), HAL_ESC_RUNNING);
    const qs_scalar bad[] = {
        QS_K(k->hi_us + 0.01 * span), QS_K(k->lo_us - 0.01 * span), QS_K(1e9), QS_K(-1e9),
        (qs_scalar)NAN, (qs_scalar)INFINITY, -(qs_scalar)INFINITY,
    };
    for (int i = 0; i < (int)(sizeof bad / sizeof bad[0]); i++) {
        QS_CHECK_INT(hal_esc_decode_pulse(&esc, bad[i], t++), HAL_ESC_REJECTED);
        QS_CHECK(hal_esc_command(&esc) == QS_K(0.5));
        QS_CHECK_INT(esc.count.invalid, i + 1);
    }
    QS_CHECK_INT(esc.count.valid, 10);
    QS_CHECK_INT(esc.count.clamped, 4);
    QS_CHECK_INT(hal_esc_poll(&esc, t), HAL_ESC_RUNNING);
}

static void test_wrong_family(void)
{
    hal_esc esc = start(HAL_ESC_DSHOT600, false, 0);
    QS_CHECK_INT(hal_esc_decode_pulse(&esc, QS_K(1500.0), 10), HAL_ESC_REJECTED);
    QS_CHECK_INT(esc.count.invalid, 1);
    QS_CHECK_INT(esc.count.valid, 0);
    QS_CHECK_INT(hal_esc_poll(&esc, 10), HAL_ESC_NO_SIGNAL);

    esc = start(HAL_ESC_PWM, false, 0);
    QS_CHECK_INT(hal_esc_decode_dshot(&esc, 1047, 10), HAL_ESC_REJECTED);
    /* A frame on a pulse ESC is the wrong input kind, not a checksum error. */
    QS_CHECK_INT(hal_esc_decode_dshot_frame(&esc, hal_dshot_frame(1047, false, false), 11),
                 HAL_ESC_REJECTED);
    QS_CHECK_INT(esc.count.invalid, 2);
    QS_CHECK_INT(esc.count.bad_checksum, 0);
    QS_CHECK_INT(esc.count.valid, 0);
    QS_CHECK(hal_esc_command(&esc) == QS_K(0.0));
    QS_CHECK_INT(hal_esc_poll(&esc, 11), HAL_ESC_NO_SIGNAL);
}

/* Signal loss with the last valid input at t0, for any t0 (the clock may wrap). */
static void signal_loss_from(uint32_t t0)
{
    hal_esc esc = start(HAL_ESC_PWM, false, t0 - 500u);
    QS_CHECK_INT(hal_esc_poll(&esc, t0), HAL_ESC_NO_SIGNAL);
    QS_CHECK_INT(hal_esc_decode_pulse(&esc, QS_K(1500.0), t0), HAL_ESC_RUNNING);
    QS_CHECK_INT(hal_esc_poll(&esc, t0 + TIMEOUT_US), HAL_ESC_RUNNING);
    QS_CHECK(hal_esc_command(&esc) == QS_K(0.5));
    QS_CHECK_INT(esc.count.signal_losses, 0);
    QS_CHECK_INT(hal_esc_poll(&esc, t0 + TIMEOUT_US + 1u), HAL_ESC_NO_SIGNAL);
    QS_CHECK(hal_esc_command(&esc) == QS_K(0.0));
    QS_CHECK_INT(esc.count.signal_losses, 1);
    QS_CHECK_INT(hal_esc_poll(&esc, t0 + 3u * TIMEOUT_US), HAL_ESC_NO_SIGNAL);
    QS_CHECK_INT(esc.count.signal_losses, 1); /* once per loss */

    /* Recovery on the next valid input (no arming required). */
    uint32_t t = t0 + 4u * TIMEOUT_US;
    QS_CHECK_INT(hal_esc_decode_pulse(&esc, QS_K(1500.0), t), HAL_ESC_RUNNING);
    QS_CHECK(hal_esc_command(&esc) == QS_K(0.5));

    /* A rejected pulse is not signal: the timeout still runs from the last valid one. */
    QS_CHECK_INT(hal_esc_decode_pulse(&esc, QS_K(3000.0), t + TIMEOUT_US / 2u), HAL_ESC_REJECTED);
    QS_CHECK_INT(hal_esc_poll(&esc, t + TIMEOUT_US + 1u), HAL_ESC_NO_SIGNAL);
    QS_CHECK_INT(esc.count.signal_losses, 2);

    /* A gap with no poll in between is still a loss, counted when the next input arrives. */
    t += 2u * TIMEOUT_US;
    QS_CHECK_INT(hal_esc_decode_pulse(&esc, QS_K(2000.0), t), HAL_ESC_RUNNING);
    QS_CHECK_INT(hal_esc_decode_pulse(&esc, QS_K(1500.0), t + TIMEOUT_US + 1u), HAL_ESC_RUNNING);
    QS_CHECK_INT(esc.count.signal_losses, 3);
    QS_CHECK(hal_esc_command(&esc) == QS_K(0.5));
}

static void test_signal_loss(void)
{
    signal_loss_from(1000u);
    /* Last input at 0xFFFFFF00: the timeout ends at 0xFFFFFF00 + 100000 - 2^32 = 99744. */
    signal_loss_from(0xFFFFFF00u);
    hal_esc esc = start(HAL_ESC_PWM, false, 0);
    QS_CHECK_INT(hal_esc_decode_pulse(&esc, QS_K(2000.0), 0xFFFFFF00u), HAL_ESC_RUNNING);
    QS_CHECK_INT(hal_esc_poll(&esc, 99744u), HAL_ESC_RUNNING);
    QS_CHECK_INT(hal_esc_poll(&esc, 99745u), HAL_ESC_NO_SIGNAL);
}

/* Zero-throttle pulses every 10 ms (inside the timeout) from `from`, the last one exactly at
   `to` (to after from); returns the status of the last one. */
static hal_esc_status zeros(hal_esc *esc, uint32_t from, uint32_t to)
{
    uint32_t t = from;
    for (; (uint32_t)(to - t) >= 10000u; t += 10000u)
        QS_CHECK_INT(hal_esc_decode_pulse(esc, QS_K(1000.0), t), HAL_ESC_DISARMED);
    return hal_esc_decode_pulse(esc, QS_K(1000.0), to);
}

static void test_arming(void)
{
    hal_esc esc = start(HAL_ESC_PWM, true, 0);
    QS_CHECK_INT(hal_esc_poll(&esc, 0), HAL_ESC_NO_SIGNAL);
    /* Non-zero before arming: dropped, motor stays stopped. */
    QS_CHECK_INT(hal_esc_decode_pulse(&esc, QS_K(1500.0), 1000), HAL_ESC_DISARMED);
    QS_CHECK(hal_esc_command(&esc) == QS_K(0.0));
    QS_CHECK_INT(esc.count.disarmed_drops, 1);
    QS_CHECK_INT(esc.count.valid, 1);
    QS_CHECK_INT(hal_esc_poll(&esc, 1000), HAL_ESC_DISARMED);

    /* Zero from t0: not armed one microsecond before t0 + 500 ms, armed at it. */
    const uint32_t t0 = 10000u;
    QS_CHECK_INT(zeros(&esc, t0, t0 + ARMING_US - 1u), HAL_ESC_DISARMED);
    QS_CHECK_INT(hal_esc_poll(&esc, t0 + ARMING_US - 1u), HAL_ESC_DISARMED);
    QS_CHECK_INT(hal_esc_decode_pulse(&esc, QS_K(1000.0), t0 + ARMING_US), HAL_ESC_RUNNING);
    QS_CHECK(hal_esc_command(&esc) == QS_K(0.0));
    /* Then it follows commands. */
    QS_CHECK_INT(hal_esc_decode_pulse(&esc, QS_K(1500.0), t0 + ARMING_US + 10u), HAL_ESC_RUNNING);
    QS_CHECK(hal_esc_command(&esc) == QS_K(0.5));
    QS_CHECK_INT(hal_esc_decode_pulse(&esc, QS_K(1000.0), t0 + ARMING_US + 20u), HAL_ESC_RUNNING);
    QS_CHECK_INT(hal_esc_decode_pulse(&esc, QS_K(2000.0), t0 + ARMING_US + 30u), HAL_ESC_RUNNING);
    QS_CHECK(hal_esc_command(&esc) == QS_K(1.0));
    QS_CHECK_INT(esc.count.disarmed_drops, 1);

    /* Signal loss disarms: the next non-zero command is dropped until re-armed. */
    uint32_t t = t0 + ARMING_US + 30u + TIMEOUT_US + 1u;
    QS_CHECK_INT(hal_esc_poll(&esc, t), HAL_ESC_NO_SIGNAL);
    QS_CHECK_INT(esc.count.signal_losses, 1);
    t += 1000u;
    QS_CHECK_INT(hal_esc_decode_pulse(&esc, QS_K(1500.0), t), HAL_ESC_DISARMED);
    QS_CHECK(hal_esc_command(&esc) == QS_K(0.0));
    QS_CHECK_INT(esc.count.disarmed_drops, 2);
    t += 1000u;
    QS_CHECK_INT(zeros(&esc, t, t + ARMING_US - 1u), HAL_ESC_DISARMED);
    QS_CHECK_INT(hal_esc_decode_pulse(&esc, QS_K(1000.0), t + ARMING_US), HAL_ESC_RUNNING);
    QS_CHECK_INT(hal_esc_decode_pulse(&esc, QS_K(1500.0), t + ARMING_US + 1u), HAL_ESC_RUNNING);
    QS_CHECK(hal_esc_command(&esc) == QS_K(0.5));
}

static void test_arming_details(void)
{
    /* A non-zero command restarts the zero run. */
    hal_esc esc = start(HAL_ESC_PWM, true, 0);
    QS_CHECK_INT(zeros(&esc, 0, 250000u), HAL_ESC_DISARMED);
    QS_CHECK_INT(hal_esc_decode_pulse(&esc, QS_K(1100.0), 255000u), HAL_ESC_DISARMED);
    QS_CHECK_INT(esc.count.disarmed_drops, 1);
    QS_CHECK_INT(zeros(&esc, 260000u, 759999u), HAL_ESC_DISARMED);
    QS_CHECK_INT(hal_esc_decode_pulse(&esc, QS_K(1000.0), 760000u), HAL_ESC_RUNNING);

    /* Arming completes at poll too; a pulse clamped below min is a zero. Inputs 100 ms apart
       keep the signal (the gap equals the timeout). */
    esc = start(HAL_ESC_PWM, true, 0);
    for (uint32_t t = 0; t <= 400000u; t += 100000u)
        QS_CHECK_INT(hal_esc_decode_pulse(&esc, QS_K(990.0), t), HAL_ESC_DISARMED);
    QS_CHECK_INT(esc.count.clamped, 5);
    QS_CHECK_INT(hal_esc_poll(&esc, 499999u), HAL_ESC_DISARMED);
    QS_CHECK_INT(hal_esc_poll(&esc, 500000u), HAL_ESC_RUNNING);
    QS_CHECK(hal_esc_command(&esc) == QS_K(0.0));

    /* A signal loss during the zero run restarts it. */
    esc = start(HAL_ESC_PWM, true, 0);
    QS_CHECK_INT(zeros(&esc, 0, 200000u), HAL_ESC_DISARMED);
    QS_CHECK_INT(hal_esc_poll(&esc, 300001u), HAL_ESC_NO_SIGNAL);
    QS_CHECK_INT(zeros(&esc, 310000u, 809999u), HAL_ESC_DISARMED);
    QS_CHECK_INT(hal_esc_poll(&esc, 810000u), HAL_ESC_RUNNING);

    /* DShot: same arming; value 0 is the zero, special commands restart the run. */
    esc = start(HAL_ESC_DSHOT300, true, 0);
    QS_CHECK_INT(hal_esc_decode_dshot(&esc, 2047, 0), HAL_ESC_DISARMED);
    QS_CHECK_INT(esc.count.disarmed_drops, 1);
    for (uint32_t t = 1000u; t <= 401000u; t += 50000u)
        QS_CHECK_INT(hal_esc_decode_dshot(&esc, 0, t), HAL_ESC_DISARMED);
    QS_CHECK_INT(hal_esc_decode_dshot(&esc, 21, 420000u), HAL_ESC_DISARMED);
    QS_CHECK_INT(esc.count.dshot_commands, 1);
    QS_CHECK_INT(esc.count.disarmed_drops, 1); /* a command is not a dropped throttle */
    for (uint32_t t = 430000u; t < 930000u; t += 50000u)
        QS_CHECK_INT(hal_esc_decode_dshot(&esc, 0, t), HAL_ESC_DISARMED);
    QS_CHECK_INT(hal_esc_decode_dshot(&esc, 0, 930000u), HAL_ESC_RUNNING);
    QS_CHECK_INT(hal_esc_decode_dshot(&esc, 1047, 930001u), HAL_ESC_RUNNING);
    QS_CHECK(hal_esc_command(&esc) == QS_K(0.5));

    /* Arming time 0: the first zero arms. */
    hal_esc_config cfg;
    hal_esc_config_default(&cfg, HAL_ESC_PWM);
    cfg.require_arming = true;
    cfg.arming_time_us = 0;
    QS_CHECK_INT(hal_esc_init(&esc, &cfg, 0), QS_OK);
    QS_CHECK_INT(hal_esc_decode_pulse(&esc, QS_K(1500.0), 1), HAL_ESC_DISARMED);
    QS_CHECK_INT(hal_esc_decode_pulse(&esc, QS_K(1000.0), 2), HAL_ESC_RUNNING);
    QS_CHECK_INT(hal_esc_decode_pulse(&esc, QS_K(1500.0), 3), HAL_ESC_RUNNING);
}

static void test_dshot_values(void)
{
    hal_esc esc = start(HAL_ESC_DSHOT600, false, 0);
    QS_CHECK_INT(hal_esc_poll(&esc, 0), HAL_ESC_NO_SIGNAL);
    uint32_t t = 10;
    /* c = (value - 47) / 2000. 1047: 1000 / 2000 = 0.5; 2047: 2000 / 2000 = 1. */
    QS_CHECK_INT(hal_esc_decode_dshot(&esc, 1047, t++), HAL_ESC_RUNNING);
    QS_CHECK(hal_esc_command(&esc) == QS_K(0.5));
    QS_CHECK_INT(hal_esc_decode_dshot(&esc, 0, t++), HAL_ESC_RUNNING);
    QS_CHECK(hal_esc_command(&esc) == QS_K(0.0));
    QS_CHECK_INT(hal_esc_decode_dshot(&esc, 2047, t++), HAL_ESC_RUNNING);
    QS_CHECK(hal_esc_command(&esc) == QS_K(1.0));
    /* 48: 1 / 2000, the smallest running command (nearest scalar to 0.0005). */
    QS_CHECK_INT(hal_esc_decode_dshot(&esc, 48, t++), HAL_ESC_RUNNING);
    QS_CHECK(hal_esc_command(&esc) == QS_K(1.0) / QS_K(2000.0));
    QS_CHECK(hal_esc_command(&esc) > QS_K(0.0));
    /* 1046: 999 / 2000 = 0.4995. */
    QS_CHECK_INT(hal_esc_decode_dshot(&esc, 1046, t++), HAL_ESC_RUNNING);
    QS_CHECK_NEAR(hal_esc_command(&esc), 0.4995, 2 * QS_SCALAR_EPSILON);
    QS_CHECK_INT(esc.count.dshot_commands, 0);

    /* Special commands 1..47 stop the motor and are counted. */
    QS_CHECK_INT(hal_esc_decode_dshot(&esc, 1, t++), HAL_ESC_RUNNING);
    QS_CHECK(hal_esc_command(&esc) == QS_K(0.0));
    QS_CHECK_INT(hal_esc_decode_dshot(&esc, 1047, t++), HAL_ESC_RUNNING);
    QS_CHECK_INT(hal_esc_decode_dshot(&esc, 47, t++), HAL_ESC_RUNNING);
    QS_CHECK(hal_esc_command(&esc) == QS_K(0.0));
    QS_CHECK_INT(esc.count.dshot_commands, 2);
    QS_CHECK_INT(esc.count.valid, 8);

    /* Above 2047: invalid, ignored, not signal. */
    QS_CHECK_INT(hal_esc_decode_dshot(&esc, 1047, t), HAL_ESC_RUNNING);
    QS_CHECK_INT(hal_esc_decode_dshot(&esc, 2048, t + 1u), HAL_ESC_REJECTED);
    QS_CHECK_INT(hal_esc_decode_dshot(&esc, 0xFFFF, t + 2u), HAL_ESC_REJECTED);
    QS_CHECK_INT(esc.count.invalid, 2);
    QS_CHECK_INT(esc.count.valid, 9);
    QS_CHECK(hal_esc_command(&esc) == QS_K(0.5));
    QS_CHECK_INT(hal_esc_poll(&esc, t + TIMEOUT_US), HAL_ESC_RUNNING);
    QS_CHECK_INT(hal_esc_poll(&esc, t + TIMEOUT_US + 1u), HAL_ESC_NO_SIGNAL);
    QS_CHECK_INT(esc.count.signal_losses, 1);
}

/*
 * Frames by hand: v12 = value << 1 | telem, crc = (v12 ^ v12 >> 4 ^ v12 >> 8) & 0xF, i.e.
 * the xor of v12's three nibbles; frame = v12 << 4 | crc; bidirectional sends ~crc & 0xF.
 *   1046, no telem: 1046 = 0x416, v12 = 0x82C; nibbles 8, 2, C: 1000 ^ 0010 ^ 1100 = 0110
 *                   = 6 -> 0x82C6 (bidirectional ~6 = 1001 = 9 -> 0x82C9)
 *   48, telem:      v12 = 0x60 | 1 = 0x061; nibbles 0, 6, 1: 0000 ^ 0110 ^ 0001 = 0111 = 7
 *                   -> 0x0617 (bidirectional ~7 = 1000 = 8 -> 0x0618)
 *   2047, no telem: v12 = 0xFFE; nibbles F, F, E: 1111 ^ 1111 ^ 1110 = 1110 = E -> 0xFFEE
 *                   (bidirectional ~E = 0001 -> 0xFFE1)
 *   1, telem:       v12 = 0x003; nibbles 0, 0, 3 -> crc 3 -> 0x0033
 *   0, no telem:    all zero -> 0x0000 (bidirectional 0x000F)
 *   0x82C6 with bit 8 flipped = 0x83C6: v12 = 0x83C; 1000 ^ 0011 ^ 1100 = 0111 = 7 != 6.
 */
static void test_dshot_frames(void)
{
    QS_CHECK_INT(hal_dshot_frame(1046, false, false), 0x82C6);
    QS_CHECK_INT(hal_dshot_frame(1046, false, true), 0x82C9);
    QS_CHECK_INT(hal_dshot_frame(48, true, false), 0x0617);
    QS_CHECK_INT(hal_dshot_frame(48, true, true), 0x0618);
    QS_CHECK_INT(hal_dshot_frame(2047, false, false), 0xFFEE);
    QS_CHECK_INT(hal_dshot_frame(2047, false, true), 0xFFE1);
    QS_CHECK_INT(hal_dshot_frame(1, true, false), 0x0033);
    QS_CHECK_INT(hal_dshot_frame(0, false, false), 0x0000);
    QS_CHECK_INT(hal_dshot_frame(0, false, true), 0x000F);

    hal_esc esc = start(HAL_ESC_DSHOT150, false, 0);
    uint32_t t = 10;
    QS_CHECK_INT(hal_esc_decode_dshot_frame(&esc, 0xFFEE, t++), HAL_ESC_RUNNING);
    QS_CHECK(hal_esc_command(&esc) == QS_K(1.0));
    QS_CHECK_INT(hal_esc_decode_dshot_frame(&esc, 0x0617, t++), HAL_ESC_RUNNING);
    QS_CHECK(hal_esc_command(&esc) == QS_K(1.0) / QS_K(2000.0));
    QS_CHECK_INT(hal_esc_decode_dshot_frame(&esc, 0x82C6, t++), HAL_ESC_RUNNING);
    QS_CHECK_NEAR(hal_esc_command(&esc), 0.4995, 2 * QS_SCALAR_EPSILON);
    QS_CHECK_INT(hal_esc_decode_dshot_frame(&esc, 0x0033, t++), HAL_ESC_RUNNING);
    QS_CHECK(hal_esc_command(&esc) == QS_K(0.0));
    QS_CHECK_INT(esc.count.dshot_commands, 1);
    QS_CHECK_INT(hal_esc_decode_dshot_frame(&esc, 0x82C6, t++), HAL_ESC_RUNNING);
    QS_CHECK_INT(esc.count.valid, 5);

    /* The hand-worked flip, then every single-bit flip: each data bit feeds exactly one
       checksum bit, so all 16 are caught. Command unchanged, signal not refreshed. */
    QS_CHECK_INT(hal_esc_decode_dshot_frame(&esc, 0x83C6, t++), HAL_ESC_REJECTED);
    QS_CHECK_INT(esc.count.bad_checksum, 1);
    for (unsigned b = 0; b < 16u; b++) {
        const uint16_t bad = (uint16_t)(0x82C6u ^ (1u << b));
        QS_CHECK_INT(hal_esc_decode_dshot_frame(&esc, bad, t++), HAL_ESC_REJECTED);
        QS_CHECK_INT(esc.count.bad_checksum, b + 2u);
    }
    QS_CHECK_NEAR(hal_esc_command(&esc), 0.4995, 2 * QS_SCALAR_EPSILON);
    QS_CHECK_INT(esc.count.valid, 5);
    QS_CHECK_INT(esc.count.invalid, 0);
    QS_CHECK_INT(hal_esc_poll(&esc, 14u + TIMEOUT_US + 1u), HAL_ESC_NO_SIGNAL);

    /* The inverted checksum only in bidirectional mode, the plain one only outside it. */
    esc = start(HAL_ESC_DSHOT600, false, 0);
    QS_CHECK_INT(hal_esc_decode_dshot_frame(&esc, 0x82C9, 10), HAL_ESC_REJECTED);
    QS_CHECK_INT(esc.count.bad_checksum, 1);
    hal_esc_config cfg;
    hal_esc_config_default(&cfg, HAL_ESC_DSHOT600);
    cfg.dshot_bidirectional = true;
    QS_CHECK_INT(hal_esc_init(&esc, &cfg, 0), QS_OK);
    QS_CHECK_INT(hal_esc_decode_dshot_frame(&esc, 0x82C9, 10), HAL_ESC_RUNNING);
    QS_CHECK_NEAR(hal_esc_command(&esc), 0.4995, 2 * QS_SCALAR_EPSILON);
    QS_CHECK_INT(hal_esc_decode_dshot_frame(&esc, 0xFFE1, 11), HAL_ESC_RUNNING);
    QS_CHECK(hal_esc_command(&esc) == QS_K(1.0));
    QS_CHECK_INT(hal_esc_decode_dshot_frame(&esc, 0x82C6, 12), HAL_ESC_REJECTED);
    QS_CHECK_INT(hal_esc_decode_dshot_frame(&esc, 0x0000, 13), HAL_ESC_REJECTED);
    QS_CHECK_INT(hal_esc_decode_dshot_frame(&esc, 0x000F, 14), HAL_ESC_RUNNING);
    QS_CHECK(hal_esc_command(&esc) == QS_K(0.0));
    QS_CHECK_INT(esc.count.bad_checksum, 2);
    QS_CHECK_INT(esc.count.valid, 3);
}

int main(void)
{
    test_names();
    test_init_errors();
    for (int i = 0; i < (int)(sizeof pulse_cases / sizeof pulse_cases[0]); i++)
        test_pulse_protocol(&pulse_cases[i]);
    test_wrong_family();
    test_signal_loss();
    test_arming();
    test_arming_details();
    test_dshot_values();
    test_dshot_frames();
    return qs_test_finish("test_esc");
}
