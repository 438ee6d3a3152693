/*
 * The rigid-body model in fixed point (CMSIS-DSP style: its own _q code beside the
 * floating-point one in model_rigid.c), for flight controllers without an FPU. The same
 * equations as qs/model_rigid.h, integrated by the same RK4, in 32-bit integers with
 * 32 x 32 -> 64-bit products; every value saturates (a sticky flag, qs/fixed.h) and none
 * wraps.
 *
 *   d pos_w/dt = v_w
 *   d v_w/dt   = R(q) (0, 0, U1) / M + F_ground_w / M - g e_z
 *   d q/dt     = q (x) (0, w_b) / 2
 *   dw_b/dt    = I^-1 tau + (kx q r, ky r p, kz p q)       (principal I only)
 *                tau = (U2, U3, U4) - w_b x (h z_b) - (dh/dt) z_b - diag(damp_rot) w_b
 *                      + tau_ground_b,   h = sum s_i J_i Omega_i
 *   d Omega_i/dt = (cmd_i - Omega_i) / tau_up|down          (qs/rotor_lag.h; 0: ideal)
 *
 * with an ideal motor's jump taken as the momentum exchange dr = -(delta h) / Iz, the
 * ground as qs_rigid_contact (spring, ramped damper, Coulomb friction with anchors,
 * updated after the step as model_rigid.c's contact_after_step), and q <- q (3 - |q|^2)/2
 * after each step.
 *
 * Refused at init with QS_ERR_RANGE (the floating-point model has them; this one does
 * not): products of inertia (ixy, ixz, iyz != 0), linear body drag, rotor drag, quadratic
 * drag, ground effect (with the ground on), a mean wind or turbulence, a battery that sags
 * (battery_capacity_ah > 0: the vehicle's sag), and constants outside their formats (a
 * step outside [1e-4, 1e-2] s, a motor faster than tau = omega / 2^20 s, rotor inertia
 * above 1/512 of the body's, ...: none of the presets). The presets x500, iris and
 * crazyflie carry rotor drag: set rotor_drag_n_s2_m = 0 to fly them here.
 *
 * Number formats (Qm.n: n fractional bits, LSB = 2^-n; all int32 unless noted):
 *
 *   quantity                      format           range              LSB
 *   states:
 *   position x, y, z              Q10.21 m         +-1024 m           4.8e-7 m
 *   velocity (world)              Q8.23  m/s       +-256 m/s          1.2e-7 m/s
 *   quaternion qw..qz             Q1.30            +-2                9.3e-10
 *   body rates p, q, r            Q6.25  rad/s     +-64 rad/s         3.0e-8 rad/s
 *   rotor speeds                  Q12.19 rad/s     +-4096 rad/s       1.9e-6 rad/s
 *   derivatives (the stages' k):
 *   dpos                          Q8.23  m/s       the velocity, exact
 *   acceleration (dv)             Q12.19 m/s^2     +-4096 m/s^2       1.9e-6 m/s^2
 *   dq                            Q6.25  1/s       +-64 /s            3.0e-8 /s
 *   angular acceleration          Q15.16 rad/s^2   +-32768 rad/s^2    1.5e-5 rad/s^2
 *   rotor acceleration            Q20.11 rad/s^2   +-1.0e6 rad/s^2    4.9e-4 rad/s^2
 *   intermediates:
 *   R(q) entries                  Q1.30            +-2                9.3e-10
 *   (omega / 4096)^2              Q0.31            [0, 1)
 *   U1/M, ground force / M        Q12.19 m/s^2     (int64 sums, clamped once)
 *   U2/Ix .. U4/Iz, torques / I   Q15.16 rad/s^2   (int64 sums, clamped once)
 *   h/Ix, h/Iy (s_i J_i Om_i/I)   Q7.24  rad/s     +-128 rad/s
 *   products of two rates         Q12.19 rad^2/s^2 +-4096
 *   gear points (body)            Q1.30  m         +-2 m (init: < 1)  9.3e-10 m
 *   gear point heights, depths,   Q30 (int64)      (depth, stretch:   9.3e-10 m
 *     x, y, spring stretch          m              int32, < 2 m)
 *   anchors                       Q10.21 m         as the position    4.8e-7 m
 *   (M / I_axis) gear_ij          Q8.24  1/m       +-128 1/m (init)   6.0e-8 /m
 *   gear point velocities         Q8.23  m/s       as the velocity
 *   contact damper c(delta)/M     Q12.19 1/s       +-4096 1/s
 *   friction ratio mu N / |F_t|   Q1.30            (0, 1]
 *   1/tau                         Q9.22  1/s       up to 512 1/s
 *   RK4 stage constants h/2, h,   m 2^-S with S fixed per state group (init: m < 2^31;
 *     h/6 (derivative -> state)   h/6: m < 2^28), so every shift in the step is a constant
 *   other constants (mixer rows,  m 2^-s, m in [2^28, 2^29): 28 significant bits
 *     kx.., damp/I, k/M, mu, M/I)
 *   RK4 remainders (carried)      int64, |rem| <= 2^(S-1)
 *
 * Why nothing overflows inside the envelope (any attitude, |rates| < 64 rad/s, rotor speeds
 * and commands in [0, 4096) rad/s, |position| < 1024 m, |speed| < 256 m/s, every preset's
 * parameters, and on the ground gear points at most 2 cm deep moving at most 2 m/s, a
 * landing at 2 m/s): every product is of two int32 (< 2^62, exact in int64); sums of up
 * to four such products stay below 2^63 by their factors' ranges (|q_i| <= 2^30, the
 * mixer's m < 2^29 by squares < 2^31, ...; the quaternion's |q|^2 is summed unsigned).
 * |dq| <= |q||w|/2 <= 55.5 /s for |w| < 64 sqrt 3: inside Q6.25 without a clamp. The
 * mixer's rows at 4096 rad/s on every rotor, |h/I| <= 4 (J/I) 4096 < 128 rad/s and
 * (dh/dt)/Iz are checked at init against their formats (no clamp in the step). Thrust / M
 * <= 80 m/s^2 (quad-5inch). The contact: every preset's derived spring and damper are
 * k/M = 4903 /s^2 and c/M = 49 /s, so a point 2 cm deep at 2 m/s pushes with at most 200
 * m/s^2 (its friction at most mu of that), and the largest lever (M/I) g, the
 * crazyflie's 53 1/m, makes that 16,000 rad/s^2 per point, two points on one side 32,000:
 * inside Q15.16. Euler's k q r <= 4096 |k| exceeds it only for paper-table1 (|kx| = 90,
 * its 3.086 kg m^2 yaw inertia) past 19 rad/s: its envelope is 12 rad/s, as in the paper
 * model's tests. Each derivative is summed in int64 and clamped once (the flag), so one
 * out of range saturates rather than wraps; the RK4 increments are formed in int64 and
 * every state is added with a clamp.
 *
 * Why 32-bit derivatives (the paper model's are 64-bit): speed, one 32 x 32 -> 64 product
 * per term (the Cortex-M0 has no long multiply: every int64 product is a call). What cost
 * the paper model its 32-bit derivatives was a constant derivative rounded the same way at
 * every stage (a bias of 1/2 LSB); here each derivative is rounded once from its int64
 * sum, and the LSBs are small enough for that bias to stay inside the accuracy bounds
 * over 10 s (half an LSB of Q15.16 held for 10 s is 3.8e-4 rad, of Q12.19 4.8e-5 m; the
 * measured worst errors of tests/core/test_model_rigid_q.c are 4.2e-4 rad and 0.4 mm, in
 * the contact and a tumble, and the format was taken from Q14.17 to Q15.16 for the
 * contact's torques, which saturated the crazyflie's landing), while the state increments, which are fractions of a state's LSB,
 * carry their rounding remainder from step to step (qs_rigid_q_step) and are unbiased.
 *
 * Cost (instructions per RK4 step, qemu -icount of platform/cortex-m's bench loop on
 * paper-table1 tilted and rotating 10 m up, commands swapping every 50 ms; GCC 12 -Os):
 *                          Cortex-M3             Cortex-M0 (ARMv6-M code)
 *   steady rotors          3,044                 8,659
 *   with the lag           4,296                 11,527
 *   ideal motors, jumps    3,046                 8,656
 *   on the ground, held    16,610 (lag 17,857)   49,588 (lag 52,452)
 * (the M0 figures: this file compiled for cortex-m0 linked into the M3 bench, which runs
 * ARMv6-M code instruction for instruction; no __aeabi_lmul in it. Code: 28.7 KiB on the
 * M3, 45.6 KiB on the M0, most of it the step's unrolled stages.) The contact is
 * the expensive part: four points, each ~50 products per stage.
 *
 * Portability: integer only in the step (no float, no division, no libm), right shifts of
 * negative values taken as arithmetic (GCC and Clang define them so on every target here),
 * so x86-64, Cortex-M3 and Cortex-M0 give the same bits. The one 32 x 32 -> 64 product is
 * qs_rq_smul64: the compiler's (one smull on the M3) or, on ARMv6-M (Cortex-M0/M0+, no long
 * multiply; GCC would call __aeabi_lmul), qs_rq_smul64_16 from four 16 x 16 -> 32
 * products, bit for bit the same (tested on the host on random and edge inputs).
 */
#ifndef QS_MODEL_RIGID_Q_H
#define QS_MODEL_RIGID_Q_H

#include <stdbool.h>
#include <stdint.h>

#include "qs/error.h"
#include "qs/scalar.h"
#include "qs/fixed.h"
#include "qs/mixer.h"
#include "qs/model_paper_q.h"
#include "qs/model_rigid.h"
#include "qs/params.h"

/* Fractional bits (the table above). */
#define QS_RQ_POS_FRAC 21
#define QS_RQ_VEL_FRAC 23
#define QS_RQ_QUAT_FRAC 30
#define QS_RQ_RATE_FRAC 25
#define QS_RQ_OMEGA_FRAC 19
#define QS_RQ_ACC_FRAC 19    /* dv */
#define QS_RQ_DQUAT_FRAC 25  /* dq */
#define QS_RQ_DRATE_FRAC 16  /* dw */
#define QS_RQ_DOMEGA_FRAC 11 /* dOmega */
#define QS_RQ_LAG_FRAC 22    /* 1/tau */

/* The product is inlined into the step (-Os would call it: a call per product; the
   measured costs are in the header's comment above); QS_RQ_MUL16_CALL to compare. */
#if defined(QS_RQ_MUL16_CALL)
#define QS_RQ_MUL16_INLINE inline
#else
#define QS_RQ_MUL16_INLINE QS_ALWAYS_INLINE
#endif

/*
 * a b exactly from four 16 x 16 -> 32 products (no long multiply needed): the unsigned
 * product of the two's-complement words ua ub = hh 2^32 + (lh + hl) 2^16 + ll, its carries
 * taken by hand in 32-bit words, then the signed high word ua ub / 2^32 - [a < 0] ub -
 * [b < 0] ua (mod 2^32), since a = ua - 2^32 [a < 0].
 */
static QS_RQ_MUL16_INLINE int64_t qs_rq_smul64_16(int32_t a, int32_t b)
{
    const uint32_t ua = (uint32_t)a, ub = (uint32_t)b;
    const uint32_t al = ua & 0xffffu, ah = ua >> 16, bl = ub & 0xffffu, bh = ub >> 16;
    const uint32_t ll = al * bl, lh = al * bh, hl = ah * bl, hh = ah * bh;
    const uint32_t mid = lh + hl;                    /* its carry weighs 2^48 */
    const uint32_t lo = ll + (mid << 16);
    uint32_t hi = hh + (mid >> 16) + (mid < lh ? 0x10000u : 0u) + (lo < ll ? 1u : 0u);
    hi -= a < 0 ? ub : 0u;
    hi -= b < 0 ? ua : 0u;
    return (int64_t)(((uint64_t)hi << 32) | lo);
}

/*
 * The same product on ARMv6-M in 17 instructions (GCC's code for the C above takes 35 and
 * a call): the signed halves a = ah 2^16 + al (ah = a >> 16 arithmetic, al = a & 0xffff),
 * ab = ah bh 2^32 + ah bl 2^16 + al bh 2^16 + al bl, where ah bl and al bh fit int32 and
 * al bl uint32, each middle product m added to (hi, lo) as (m >> 16, m << 16) with the
 * carry. The same bits as the C (qemu: the bench's state after 2000 steps with this code
 * equals the Cortex-M3's and the host's).
 */
#if defined(__ARM_ARCH_6M__) && !defined(QS_RQ_MUL16_C)
static QS_ALWAYS_INLINE int64_t qs_rq_smul64_m0(int32_t a, int32_t b)
{
    uint32_t lo, t0, t2;
    __asm__(".syntax unified\n\t"
            "uxth %[lo], %[a]\n\t"
            "uxth %[t0], %[b]\n\t"
            "asrs %[a], %[a], #16\n\t"
            "asrs %[b], %[b], #16\n\t"
            "movs %[t2], %[lo]\n\t"
            "muls %[t2], %[b]\n\t"  /* al bh */
            "muls %[b], %[a]\n\t"   /* ah bh: the high word */
            "muls %[a], %[t0]\n\t"  /* ah bl */
            "muls %[lo], %[t0]\n\t" /* al bl: the low word */
            "lsls %[t0], %[a], #16\n\t"
            "asrs %[a], %[a], #16\n\t"
            "adds %[lo], %[lo], %[t0]\n\t"
            "adcs %[b], %[a]\n\t"
            "lsls %[t0], %[t2], #16\n\t"
            "asrs %[t2], %[t2], #16\n\t"
            "adds %[lo], %[lo], %[t0]\n\t"
            "adcs %[b], %[t2]"
            : [lo] "=&l"(lo), [t0] "=&l"(t0), [t2] "=&l"(t2), [a] "+l"(a), [b] "+l"(b)
            :
            : "cc");
    return (int64_t)(((uint64_t)(uint32_t)b << 32) | lo);
}
#endif

/* The exact product a b: one instruction where there is a long multiply. */
static QS_RQ_MUL16_INLINE int64_t qs_rq_smul64(int32_t a, int32_t b)
{
#if defined(__ARM_ARCH_6M__) && !defined(QS_RQ_MUL16_C)
    return qs_rq_smul64_m0(a, b);
#elif defined(__ARM_ARCH_6M__) || defined(QS_RQ_FORCE_MUL16)
    return qs_rq_smul64_16(a, b);
#else
    return (int64_t)a * b;
#endif
}

/* The rigid model's state in fixed point, and its constants (qs_rigid_q_init). */
typedef struct qs_rigid_q {
    /* Mixer rows: U1/M (Q19), U2/Ix, U3/Iy, U4/Iz (Q16) = sum_j a_m[k][j] (Om_j/4096)^2,
       then one shift a_s[k] + 31 - frac. */
    int32_t a_m[4][QS_ROTOR_COUNT];
    int32_t a_s[4];
    /* Rotor momentum rows s_i J_i / Ix, / Iy, / Iz as m 2^-36: h/Ix, h/Iy (Q24 from Q19
       speeds), (dh/dt)/Iz (Q16 from Q11) and the jump's dr (Q25 from Q19). */
    int32_t j_m[3][QS_ROTOR_COUNT];
    /* A symmetric frame (rows of one magnitude, equal J, two rotors of each spin; every
       preset): U_k = u_m_k 2^-u_s_k sum_j sgn_kj (Om_j/4096)^2, h = J sum s_j Om_j. */
    bool sym;
    int8_t sgn[4][QS_ROTOR_COUNT], spin[QS_ROTOR_COUNT];
    int32_t u_m[4], u_s[4];
    int32_t j_eq[3]; /* J / I_axis 2^36 */
    qs_q_k kx, ky, kz;        /* Euler coupling (Iy - Iz)/Ix ... */
    qs_q_k damp[3];           /* damp_rot / I per axis (1/s); m 0: none */
    bool has_damp;
    int32_t gravity;          /* Q19 m/s^2 */
    int32_t rate_up, rate_down; /* 1/tau in Q22 (1/s); 0: ideal */
    /* RK4 constants per state group (fixed shifts, model_rigid_q.c) */
    int32_t half[5], full[5], sixth[5];
    /* Ground */
    bool ground;
    int32_t gear[QS_GEAR_COUNT][3]; /* Q30 m, body */
    int32_t gear_reach;             /* Q21 m: no point is lower than z - this */
    qs_q_k k_m;                     /* spring / M (1/s^2), on Q30 depths */
    int32_t c_m;                    /* damper / M (Q19, 1/s) */
    qs_q_k c2_m;                    /* its ramp / M (1/(s m)) */
    qs_q_k mu;                      /* friction coefficient */
    int32_t lever[QS_GEAR_COUNT][3][3]; /* (M / I_axis) gear_ij, Q24 1/m */
    /* The state, formats above, in qs/model_rigid.h's order */
    int32_t x[QS_RIGID_NX];
    int64_t rem[QS_RIGID_NX];       /* RK4's rounding remainders, carried */
    /* The friction's memory (qs_rigid_contact): anchors Q21 m, held bits */
    int32_t anchor[QS_GEAR_COUNT][2];
    uint8_t held;
    uint64_t steps;
    qs_q_status status;             /* sticky: any saturation since init */
    uint64_t saturated_step;        /* the first step that saturated (0: none) */
} qs_rigid_q;

/*
 * From validated parameters p, rotor table f, ground on or off and step dt_s (the
 * floating-point model's own: qs_vehicle_init checks them): QS_OK; QS_ERR_ARG for NULL or
 * dt_s <= 0; the qs_rigid_init / qs_rotor_lag_init errors; QS_ERR_RANGE for what is out of
 * scope or does not fit its format (the header's list). The state starts at rest, level
 * (qw = 1), nothing held.
 */
qs_err qs_rigid_q_init(qs_rigid_q *m, const qs_params *p, const qs_frame *f, bool ground,
                       double dt_s);

/* The state from / to SI values in qs/model_rigid.h's order (setting one out of range
   saturates it and sets the flag; the quaternion is taken as given). Setting clears the
   RK4 remainders, not the anchors. */
void qs_rigid_q_set_state(qs_rigid_q *m, const double x[QS_RIGID_NX]);
void qs_rigid_q_get_state(const qs_rigid_q *m, double x[QS_RIGID_NX]);

/* The friction's anchors from / to qs_rigid_contact (world x, y in m). */
void qs_rigid_q_set_contact(qs_rigid_q *m, const qs_rigid_contact *c);
void qs_rigid_q_get_contact(const qs_rigid_q *m, qs_rigid_contact *c);

/* A rotor-speed command in Q12.19 from rad/s: qs_paper_q_omega's (saturating; negative
   and NaN commands are 0). */
int32_t qs_rigid_q_omega(double omega_rad_s, qs_q_status *st);

/*
 * dxdt = f(x) in the derivative formats (dpos Q23, dv Q19, dq Q25, dw Q17, dOmega Q11),
 * with the commands cmd (Q12.19) selecting each rotor's 1/tau as the step does (an ideal
 * rotor's dOmega is 0; x is not snapped) and the anchors held in m; for the tests that
 * tie it term by term to qs_rigid_deriv. Saturations set m's flag (hence not const).
 */
void qs_rigid_q_deriv(qs_rigid_q *m, const int32_t x[QS_RIGID_NX],
                      const int32_t cmd[QS_ROTOR_COUNT], int32_t dxdt[QS_RIGID_NX]);

/* One RK4 step of dt with the rotors' commands cmd (Q12.19), then the renormalisation and
   the anchors; sets status / saturated_step as qs_paper_q_step. */
void qs_rigid_q_step(qs_rigid_q *m, const int32_t cmd[QS_ROTOR_COUNT]);

/*
 * The specific force in the body frame, (U1 z_b + R^T F_ground) / M, what an ideal
 * accelerometer at the centre of mass reads (qs_rigid_specific_force), at m's state and
 * anchors: Q12.19 m/s^2 (integer only), or as doubles for the sensor models.
 */
void qs_rigid_q_specific_force_q19(qs_rigid_q *m, int32_t f_b[3]);
void qs_rigid_q_specific_force(qs_rigid_q *m, double f_b_m_s2[3]);

#endif /* QS_MODEL_RIGID_Q_H */
