/*
 * The host simulation as a platform (hal/platform.h): simulated time (t = steps * dt, no
 * wall clock, so runs are reproducible), fixed per-channel inputs (what a flight
 * controller sending a constant command would send every loop), and a CSV sink.
 */
#ifndef POSIX_SIM_PLATFORM_H
#define POSIX_SIM_PLATFORM_H

#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

#include "hal/fault.h"
#include "hal/platform.h"
#include "hal/script.h"
#include "qs/sensors.h"
#include "qs/vehicle.h"

typedef struct posix_sim {
    double dt_s;
    uint64_t total_steps;  /* the run's length; the last step is always written */
    uint64_t every;        /* write the t = 0 row, then every N-th step */
    hal_input input[QS_ROTOR_COUNT];
    bool has_input;        /* false: read_input reports nothing new */
    const hal_script *script; /* an ESC script (bound to dt): inputs follow it instead */
    size_t script_cursor;
    qs_sensors *sensors;   /* sensor columns of the rigid model's CSV; with IMU realism
                              updated every step by the publish callback */
    const hal_faults *faults;  /* injected faults: IMU faults on the sensor columns and a last
                                  column `faults` (the active mask); NULL: none */
    const qs_vehicle *vehicle; /* its step count is the clock */
    FILE *out;             /* CSV sink, NULL for none */
    uint64_t rows;         /* rows written */
    uint64_t last_row_step; /* step of the last row written (valid when rows > 0) */
    hal_platform platform; /* filled by posix_sim_init, context = this struct */
} posix_sim;

/* Set up; every >= 1. The struct must not move afterwards (platform.context points to it). */
void posix_sim_init(posix_sim *sim, const qs_vehicle *v, double dt_s, uint64_t total_steps,
                    uint64_t every, FILE *out);

/* CSV header line of model id (column names with units); with_faults adds `faults`. */
void posix_csv_header(FILE *f, qs_model_id id, bool with_faults);

/* The same with extra column names (a comma-separated list, or NULL) at the end. */
void posix_csv_header_extra(FILE *f, qs_model_id id, bool with_faults, const char *extra);

/*
 * One CSV row of v at t = v->steps * dt_s, every value as %.17g. The rigid model's row
 * adds Euler angles, the sensors' readings (s; NULL reads as ideal sensors at sea level)
 * with the IMU faults of faults applied, the wind and the supply; with faults (may be
 * NULL) the active-fault mask last, as a whole number.
 */
void posix_csv_row(FILE *f, const qs_vehicle *v, const qs_sensors *s, const hal_faults *faults,
                   double dt_s);

/* The same with n_extra more values (%.17g) at the end. */
void posix_csv_row_extra(FILE *f, const qs_vehicle *v, const qs_sensors *s,
                         const hal_faults *faults, double dt_s, const double *extra,
                         size_t n_extra);

/* The publish callback: advances the sensors (with IMU realism) and writes the row when the
   step is due. Called at step 0 and after every step. */
int posix_sim_publish(void *context, const qs_vehicle *v);

/* Write v's row unless it was the last one written (a run that stops early ends with it). */
void posix_sim_final_row(posix_sim *sim, const qs_vehicle *v);

#endif /* POSIX_SIM_PLATFORM_H */
