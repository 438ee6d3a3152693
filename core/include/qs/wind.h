/*
 * The air the rigid model flies in: a constant mean wind plus Dryden turbulence
 * (MIL-F-8785C), seeded and bit-portable. The wind is the air's velocity in the world
 * frame (x, y horizontal, z up); the model's drag terms act on v - wind.
 *
 * Turbulence, MIL-F-8785C's Dryden form, one-sided power spectral densities in temporal
 * frequency w (rad/s) for an airspeed V through a frozen field (variance = integral of
 * Phi over w from 0 to infinity):
 *
 *   Phi_u(w) = sigma_u^2 (2 L_u / (pi V)) / (1 + (L_u w / V)^2)
 *   Phi_v(w) = sigma_v^2 (L_v / (pi V)) (1 + 3 (L_v w / V)^2) / (1 + (L_v w / V)^2)^2
 *   Phi_w(w) = the same with sigma_w, L_w
 *
 * u lies along the mean wind's horizontal direction (world x when it has none), v is
 * horizontal to its left (z x u), w is vertical (world z). Scale lengths for altitude h
 * below 1000 ft (MIL-F-8785C low altitude, h in feet): L_w = h, L_u = L_v =
 * h / (0.177 + 0.000823 h)^1.2; h = turb_alt_m. V = max(|mean wind|, 1 m/s): the field is
 * carried past a hovering vehicle by the mean wind (Taylor's hypothesis); 1 m/s in still
 * air, as RotorPy's DrydenWind.
 *
 * Shaping filters, driven by white noise of unit one-sided PSD, T = L / V:
 *   u: sigma_u sqrt(2 L_u / (pi V)) / (1 + T_u s)                      first order
 *   v: sigma_v sqrt(L_v / (pi V)) (1 + sqrt(3) T_v s) / (1 + T_v s)^2  = sqrt(3) z1 + (1 - sqrt(3)) z2,
 *      z1 = K n / (1 + T s), z2 = z1 / (1 + T s)                      two cascaded lags
 * discretised exactly for the step dt (the sampled process has the Dryden autocorrelation
 * at the sample instants: u's a^k, a = exp(-dt / T); the (z1, z2) pair by its transition
 * matrix and the Cholesky factor of its process-noise covariance), and started from the
 * stationary distribution (no transient at t = 0).
 *
 * Numbers: double whatever qs_scalar is (like the sensors), exp of qs/explog.h, normal
 * numbers of qs/rng.h on stream QS_RNG_STREAM_TURBULENCE: value k of a run depends on the
 * seed and k alone.
 */
#ifndef QS_WIND_H
#define QS_WIND_H

#include <stdbool.h>
#include <stdint.h>

#include "qs/error.h"
#include "qs/params.h"
#include "qs/scalar.h"

/* Exact discretisation of one second-order (v or w) shaping filter. */
typedef struct qs_dryden2 {
    double a, b;        /* transition: z1' = a z1, z2' = b z1 + a z2 (b = a dt / T) */
    double l11, l21, l22; /* Cholesky factor of the process noise covariance */
    double z1, z2;      /* state */
} qs_dryden2;

typedef struct qs_wind {
    double mean_w_m_s[3];      /* mean wind, world */
    bool turbulent;            /* any sigma > 0 */
    uint64_t stream;           /* qs_rng_stream(seed, QS_RNG_STREAM_TURBULENCE) */
    uint64_t samples;          /* normal pairs drawn so far */
    double u_dir[2];           /* horizontal unit vector of u (world x, y) */
    double airspeed_m_s;       /* V */
    double length_m[3];        /* L_u, L_v, L_w */
    double u_a, u_b, u_z;      /* u: z' = a z + b n, b = sigma_u sqrt(1 - a^2); z = gust u */
    qs_dryden2 v, w;
    qs_scalar wind_w_m_s[3];   /* mean + gust now, world: what the model flies in */
} qs_wind;

/*
 * From validated p (wind_*, turb_*), the step dt_s (> 0) and the run's seed. Still air
 * (all zero) and no turbulence is the default: then turbulent is false, wind_w_m_s is the
 * mean and no numbers are drawn. With turbulence the gust starts from its stationary
 * distribution (pairs 0..2 of the stream; step k then draws pairs 3k+3..3k+5).
 * QS_ERR_ARG for NULL, dt_s not finite or <= 0, and (what qs_params_validate refuses
 * anyway) a mean or sigma not finite, a sigma < 0, or turb_alt_m not finite or <= 0 with
 * some sigma > 0; *w is left untouched then.
 */
qs_err qs_wind_init(qs_wind *w, const qs_params *p, qs_scalar dt_s, uint64_t seed);

/* Advance the turbulence by one step (nothing without turbulence): wind_w_m_s is then
   the wind of the next step. w from a successful qs_wind_init. Fixed work: three normal
   pairs (qs/rng.h) and a few multiply-adds. */
void qs_wind_step(qs_wind *w);

/* MIL-F-8785C low-altitude scale lengths L_u, L_v, L_w (m) at altitude alt_m (m), the
   formula as it stands for alt_m in (0, 304.8] (turb_alt_m's range; 1000 ft is where the
   low-altitude model ends and L_u = L_v = h). */
void qs_dryden_lengths(double alt_m, double length_m[3]);

/* The Dryden PSD of axis (0 u, 1 v, 2 w) at w_rad_s for sigma, L and V as above
   ((m/s)^2 per rad/s, one-sided); length_m, airspeed_m_s > 0. NaN for another axis. For
   the tests and the README. */
double qs_dryden_psd(int axis, double w_rad_s, double sigma_m_s, double length_m,
                     double airspeed_m_s);

#endif /* QS_WIND_H */
