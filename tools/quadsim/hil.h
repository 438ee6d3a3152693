/*
 * quadsim hil's protocols (cmd_hil.c parses the command line; each protocol's loop is in
 * its own cmd_hil_*.c): what every loop is given, and the pieces they share.
 */
#ifndef QUADSIM_HIL_H
#define QUADSIM_HIL_H

#include <signal.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

#include "hal/esc.h"
#include "hal/loop.h"
#include "posix/out_file.h"
#include "qs/params.h"
#include "qs/sensors.h"
#include "qs/vehicle.h"

#define HIL_CMD "hil"

typedef struct hil_setup {
    qs_params p;
    qs_frame frame;
    hal_esc_config esc;
    uint64_t seed;
    double duration_s;          /* simulated time to run; 0: until stopped */
    double failsafe_s;          /* lockstep: wall-clock silence before running on alone
                                   (0: never) */
    const char *addr;           /* bind address */
    uint16_t port;              /* the protocol's port (its default unless --port) */
    const char *log_path;       /* --log, or NULL */
    const char *serial, *baud;  /* px4: --serial DEVICE --baud N */
    uint64_t rate_hz;           /* --rate (px4: the physics rate; betaflight: its rate) */
    double home[3];             /* GPS home: lat deg, lon deg, alt m (= baro_alt0_m) */
    qs_scalar ic[QS_IC_COUNT];  /* --ic: the start (else at rest on the ground) */
    bool ic_set[QS_IC_COUNT];
} hil_setup;

/* Set by SIGINT / SIGTERM: every loop ends at the next step and commits its log. */
extern volatile sig_atomic_t hil_stop_requested;

/*
 * A vehicle of the rigid model with s's parameters at step dt_s, started from --ic (at rest
 * on the ground unless it gives z), and its sensors seeded with s->seed. 0, or the exit status with the message printed.
 */
int hil_vehicle_start(const hil_setup *s, double dt_s, qs_vehicle *v, qs_sensors *sensors);

/* The log: open it with its header (the rigid run's columns, then esc1_us..esc4_us);
   f is NULL without --log. 0, or the exit status with the message printed. */
int hil_log_open(const hil_setup *s, posix_out *out, FILE **f);

/* Commit it (when open): 0, or the exit status with the message printed. */
int hil_log_commit(const hil_setup *s, posix_out *out);

/* One log row of v (sensors as sampled) with the four ESC inputs as received. */
void hil_log_row(FILE *f, const qs_vehicle *v, const qs_sensors *sensors, double dt_s,
                 const double esc_us[4]);

/* The notes of ESCs that lost their signal (stderr), for the end of a run. */
void hil_note_signal_losses(const hal_esc esc[QS_ROTOR_COUNT], const hal_esc_config *cfg);

/* true when a motor is commanded to turn: only then has silence a vehicle to fail safe
   (a stack waiting at its start, motors off, is left waiting). */
bool hil_motors_running(const hal_loop *loop);

int hil_run_ardupilot(const hil_setup *s);
int hil_run_px4(const hil_setup *s);

#endif /* QUADSIM_HIL_H */
