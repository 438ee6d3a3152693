/*
 * The paper model in fixed point (CMSIS-DSP style: its own _q code beside the floating-point
 * one in model_paper.c), for flight controllers without an FPU. The same equations, eq. (6),
 * (10), (11) with the motor lag of qs/rotor_lag.h, integrated by the same RK4, in 32-bit
 * integers with 64-bit products; every value saturates (a sticky flag, qs/fixed.h) and none
 * wraps, but the angles, which wrap as angles do.
 *
 * Number formats (Qm.n: n fractional bits; LSB = 2^-n):
 *
 *   quantity                     format            range              LSB
 *   position x, y, z             Q10.21  m         +-1024 m           4.8e-7 m
 *   velocity                     Q8.23   m/s       +-256 m/s          1.2e-7 m/s
 *   angles phi, theta, psi       binary angle      any (2^32 = 2 pi)  1.5e-9 rad
 *   angle rates                  Q6.25   rad/s     +-64 rad/s         3.0e-8 rad/s
 *   rotor speeds                 Q12.19  rad/s     +-4096 rad/s       1.9e-6 rad/s
 *   derivatives (the stages' k), int32:
 *   acceleration (dv)            Q11.20  m/s^2     +-2048 m/s^2       9.5e-7 m/s^2
 *   angular acceleration         Q15.16  rad/s^2   +-32768 rad/s^2    1.5e-5 rad/s^2
 *   rotor acceleration           Q20.11  rad/s^2   +-1.05e6 rad/s^2   4.9e-4 rad/s^2
 *   (dpos, dangle: the velocity's and the rates' own formats, exact)
 *   intermediates:
 *   sin, cos                     Q1.30             +-1                9.3e-10
 *   U1 / M; U2/Ix, U3/Iy, U4/Iz  Q11.20; Q15.16    as the derivatives (error feedback)
 *   (U1/M) sin(theta)            Q11.20  m/s^2     as dv
 *   w (signed rotor-speed sum)   Q14.17  rad/s     +-16384 rad/s
 *   (omega / 4096)^2             Q0.31             [0, 1)
 *   products of two rates        Q12.19  rad^2/s^2 +-4096 rad^2/s^2
 *   constants (b/M, b l/I, ...)  m 2^-s, m in [2^28, 2^29): 28 significant bits
 *
 * Why these cannot overflow inside the envelope (rates up to 64 rad/s, 2000 deg/s with room,
 * rotor speeds up to 4095 rad/s, |position| < 1024 m, |speed| < 256 m/s): the states are
 * int32 and saturate at their ends (the sticky flag); every derivative is a sum of
 * products of two states (below 2^62 as int64) by a 28-bit constant, taken in 32-bit halves
 * (no 128-bit arithmetic), bounded by 2^54 there; RK4's stage sums below 6 x 2^54 before
 * their step constants, again in halves. The derivatives are 64-bit because a derivative
 * that holds still (a constant torque) is rounded the same way at every stage: in 32 bits,
 * a bias of half its last place, which the chaotic paper-table1 tumble (paper-esc-pwm)
 * amplified to 0.1 rad in 10 s; at 2^-40 it is below the double model's own rounding. A
 * state beyond its range saturates to the range's end and sets the flag; the run goes on
 * from there (and is no longer exact).
 */
#ifndef QS_MODEL_PAPER_Q_H
#define QS_MODEL_PAPER_Q_H

#include <stdint.h>

#include "qs/error.h"
#include "qs/fixed.h"
#include "qs/mixer.h"
#include "qs/model_paper.h"
#include "qs/params.h"

/* Fractional bits of each state group (the table above). */
#define QS_PQ_POS_FRAC 21
#define QS_PQ_VEL_FRAC 23
#define QS_PQ_RATE_FRAC 25
#define QS_PQ_OMEGA_FRAC 19
#define QS_PQ_DV_FRAC 20     /* the derivatives: of velocity (Q11.20 m/s^2) */
#define QS_PQ_DRATE_FRAC 16  /* of the rates as qs_paper_q_deriv gives them (Q15.16 rad/s^2) */
#define QS_PQ_K_FRAC 40      /* ... and as the step keeps them (int64, Q23.40 rad/s^2) */
#define QS_PQ_DOMEGA_FRAC 11 /* of the rotor speeds (Q20.11 rad/s^2) */

/* The longest step the fixed-point model takes (its step constants' formats, model_paper_q.c);
   the shortest is about 60 us (h/6 keeps 20 significant bits). */
#define QS_PQ_DT_MAX_S 0.01

/* A constant m 2^-s of 28 significant bits (m in [2^28, 2^29) but for 0). */
typedef struct qs_q_k {
    int32_t m;
    int32_t s;
} qs_q_k;

typedef struct qs_paper_q {
    /* Mixer rows: U_k = sum_j a[k][j] (omega_j / 4096)^2, one shift per row. */
    int32_t a_m[4][QS_ROTOR_COUNT];
    int32_t a_s[4];
    int32_t a_t[4];                    /* each row's shift to its derivative format */
    int32_t spin[QS_ROTOR_COUNT];      /* +1 ccw, -1 cw */
    qs_q_k kx, ky, kz, jx, jy;        /* Euler coupling, Jr / I */
    int32_t gravity;                   /* Q11.20 m/s^2 */
    qs_q_k rate_up, rate_down;         /* 1 / tau_up, 1 / tau_down (1/s); m 0: ideal */
    /* RK4: h/2, h and h/6 per state group, from its derivative's format to its own. */
    qs_q_k half[5], full[5], sixth[5];
    int32_t x[QS_PAPER_NX];            /* the state, formats above (angles: their bits) */
    int64_t rem[QS_PAPER_NX];          /* RK4's rounding remainders, carried (qs_paper_q_step) */
    int64_t mix_res[4][4];             /* the mixer's rounding residuals per RK4 stage and
                                          row, fed back (model_paper_q.c, deriv) */
    uint64_t steps;
    qs_q_status status;                /* sticky: any saturation since init */
    uint64_t saturated_step;           /* the first step that saturated (0: none) */
} qs_paper_q;

/*
 * From validated parameters p, rotor table f and step dt_s (the floating-point model's
 * own, qs_vehicle_init checks it): QS_OK, or QS_ERR_RANGE when a constant does not fit its
 * format (a rotor table or inertia far outside every preset's) or dt_s is beyond
 * QS_PQ_DT_MAX_S or below about 60 us, the qs_mixer_init error.
 * The state starts at zero.
 */
qs_err qs_paper_q_init(qs_paper_q *m, const qs_params *p, const qs_frame *f, double dt_s);

/* The state from / to SI values in the floating-point model's order (angles in rad;
   setting one out of range saturates it and sets the flag). */
void qs_paper_q_set_state(qs_paper_q *m, const double x[QS_PAPER_NX]);
void qs_paper_q_get_state(const qs_paper_q *m, double x[QS_PAPER_NX]);

/* A rotor-speed command in Q12.19 from rad/s (saturating; negative and NaN commands are
   0, as the floating-point vehicle takes them). */
int32_t qs_paper_q_omega(double omega_rad_s, qs_q_status *st);

/* dxdt = f(x) in the derivative formats (dpos: velocity's Q8.23, dangle: the rates' Q6.25,
   dv Q11.20, drates Q15.16, domega Q20.11), with the rotors' commands cmd (Q12.19),
   without error feedback (a step's own); for the tests that tie it term by term to
   qs_paper_deriv. */
void qs_paper_q_deriv(const qs_paper_q *m, const int32_t x[QS_PAPER_NX],
                      const int32_t cmd[QS_ROTOR_COUNT], int32_t dxdt[QS_PAPER_NX]);

/* One RK4 step of dt with the rotors' commands cmd (Q12.19). */
void qs_paper_q_step(qs_paper_q *m, const int32_t cmd[QS_ROTOR_COUNT]);

#endif /* QS_MODEL_PAPER_Q_H */
