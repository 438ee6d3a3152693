#include "posix/sim_platform.h"

#include "qs/quat.h"

#include <inttypes.h>
#include <math.h>
#include <string.h>

/* The simulated clock follows the vehicle's step count: t_k = k dt, in whole microseconds. */
static uint32_t sim_micros(void *context)
{
    const posix_sim *sim = context;
    double t_us = (double)sim->vehicle->steps * sim->dt_s * 1e6;
    return (uint32_t)(uint64_t)llround(t_us);
}

static bool sim_read_input(void *context, unsigned channel, hal_input *out)
{
    posix_sim *sim = context;
    if (channel >= QS_ROTOR_COUNT)
        return false;
    if (sim->script != NULL) {
        const hal_script_cmd *c = hal_script_at(sim->script, &sim->script_cursor, sim->vehicle->steps);
        if (c == NULL)
            return false; /* before the first command: no signal */
        hal_script_input(sim->script, c, channel, &out->kind, &out->pulse_us, &out->dshot);
        return true;
    }
    if (!sim->has_input)
        return false;
    *out = sim->input[channel];
    return true;
}

void posix_sim_init(posix_sim *sim, const qs_vehicle *v, double dt_s, uint64_t total_steps,
                    uint64_t every, FILE *out)
{
    memset(sim, 0, sizeof *sim);
    sim->dt_s = dt_s;
    sim->total_steps = total_steps;
    sim->every = every > 0 ? every : 1;
    sim->vehicle = v;
    sim->out = out;
    sim->platform.context = sim;
    sim->platform.micros = sim_micros;
    sim->platform.read_input = sim_read_input;
    sim->platform.publish = posix_sim_publish;
}

void posix_csv_header(FILE *f, qs_model_id id, bool with_faults)
{
    posix_csv_header_extra(f, id, with_faults, NULL);
}

void posix_csv_header_extra(FILE *f, qs_model_id id, bool with_faults, const char *extra)
{
    if (id == QS_MODEL_RIGID)
        fputs("t_s,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,qw,qx,qy,qz,phi_rad,theta_rad,psi_rad,"
              "p_rad_s,q_rad_s,r_rad_s,omega1_rad_s,omega2_rad_s,omega3_rad_s,omega4_rad_s,"
              "acc_x_m_s2,acc_y_m_s2,acc_z_m_s2,gyro_x_rad_s,gyro_y_rad_s,gyro_z_rad_s,baro_pa,"
              "mag_x_t,mag_y_t,mag_z_t,gps_x_m,gps_y_m,gps_z_m,gps_vx_m_s,gps_vy_m_s,gps_vz_m_s,"
              "wind_x_m_s,wind_y_m_s,wind_z_m_s,battery_v,battery_a",
              f);
    else
        fputs("t_s,x_m,vx_m_s,y_m,vy_m_s,z_m,vz_m_s,phi_rad,dphi_rad_s,theta_rad,dtheta_rad_s,"
              "psi_rad,dpsi_rad_s,omega1_rad_s,omega2_rad_s,omega3_rad_s,omega4_rad_s",
              f);
    if (with_faults)
        fputs(",faults", f);
    if (extra != NULL)
        fprintf(f, ",%s", extra);
    fputc('\n', f);
}

static void put_values(FILE *f, const qs_scalar *x, size_t n)
{
    for (size_t i = 0; i < n; i++)
        fprintf(f, ",%.17g", (double)x[i]);
}

/* The row's end: the fault mask when there are faults, then the extra values. */
static void end_row(FILE *f, const hal_faults *faults, const double *extra, size_t n_extra)
{
    if (faults != NULL)
        fprintf(f, ",%" PRIu32, faults->active);
    for (size_t i = 0; i < n_extra; i++)
        fprintf(f, ",%.17g", extra[i]);
    fputc('\n', f);
}

void posix_csv_row(FILE *f, const qs_vehicle *v, const qs_sensors *s, const hal_faults *faults,
                   double dt_s)
{
    posix_csv_row_extra(f, v, s, faults, dt_s, NULL, 0);
}

void posix_csv_row_extra(FILE *f, const qs_vehicle *v, const qs_sensors *s,
                         const hal_faults *faults, double dt_s, const double *extra,
                         size_t n_extra)
{
    fprintf(f, "%.17g", (double)v->steps * dt_s);
    if (v->model != QS_MODEL_RIGID) {
        put_values(f, v->x, qs_model_state_size(v->model));
        end_row(f, faults, extra, n_extra);
        return;
    }
    qs_scalar euler[3];
    qs_quat_to_euler(&v->x[QS_RIGID_QW], &euler[0], &euler[1], &euler[2]);
    qs_sensors ideal;
    if (s == NULL) {
        memset(&ideal, 0, sizeof ideal);
        s = &ideal;
    }
    qs_sensor_sample smp;
    (void)qs_vehicle_sense(v, s, &smp);
    if (faults != NULL)
        hal_faults_sensors(faults, &smp);
    put_values(f, v->x, QS_RIGID_P);                /* position, velocity, quaternion */
    put_values(f, euler, 3);
    put_values(f, &v->x[QS_RIGID_P], QS_RIGID_NX - QS_RIGID_P); /* rates, rotors */
    put_values(f, smp.accel_m_s2, 3);
    put_values(f, smp.gyro_rad_s, 3);
    put_values(f, &smp.baro_pa, 1);
    put_values(f, smp.mag_t, 3);
    put_values(f, smp.gps_pos_m, 3);
    put_values(f, smp.gps_vel_m_s, 3);
    put_values(f, v->m.rigid.wind_w_m_s, 3);
    qs_scalar supply[2];
    qs_vehicle_supply(v, &supply[0], &supply[1]);
    put_values(f, supply, 2);
    end_row(f, faults, extra, n_extra);
}

int posix_sim_publish(void *context, const qs_vehicle *v)
{
    posix_sim *sim = context;
    if (sim->sensors != NULL && sim->sensors->realism) {
        qs_sensor_truth t;
        if (qs_vehicle_truth(v, &t) == QS_OK)
            qs_sensors_update(sim->sensors, &t);
    }
    if (sim->out == NULL)
        return 0;
    if (v->steps % sim->every == 0 || v->steps == sim->total_steps) {
        posix_csv_row(sim->out, v, sim->sensors, sim->faults, sim->dt_s);
        sim->rows++;
        sim->last_row_step = v->steps;
    }
    return 0;
}

void posix_sim_final_row(posix_sim *sim, const qs_vehicle *v)
{
    if (sim->out == NULL || (sim->rows > 0 && sim->last_row_step == v->steps))
        return;
    posix_csv_row(sim->out, v, sim->sensors, sim->faults, sim->dt_s);
    sim->rows++;
    sim->last_row_step = v->steps;
}
