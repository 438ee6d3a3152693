#include "posix/sim_platform.h"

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
    const posix_sim *sim = context;
    if (!sim->has_input || channel >= QS_ROTOR_COUNT)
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

void posix_csv_header(FILE *f, qs_model_id id)
{
    (void)id; /* one model so far */
    fputs("t_s,x_m,vx_m_s,y_m,vy_m_s,z_m,vz_m_s,phi_rad,dphi_rad_s,theta_rad,dtheta_rad_s,"
          "psi_rad,dpsi_rad_s,omega1_rad_s,omega2_rad_s,omega3_rad_s,omega4_rad_s\n",
          f);
}

void posix_csv_row(FILE *f, const qs_vehicle *v, double dt_s)
{
    fprintf(f, "%.17g", (double)v->steps * dt_s);
    const size_t n = qs_model_state_size(v->model);
    for (size_t i = 0; i < n; i++)
        fprintf(f, ",%.17g", (double)v->x[i]);
    fputc('\n', f);
}

int posix_sim_publish(void *context, const qs_vehicle *v)
{
    posix_sim *sim = context;
    if (sim->out == NULL)
        return 0;
    if (v->steps % sim->every == 0 || v->steps == sim->total_steps) {
        posix_csv_row(sim->out, v, sim->dt_s);
        sim->rows++;
    }
    return 0;
}
