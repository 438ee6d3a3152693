/*
 * Rotor geometry table and the mixer: rotor speeds -> body wrench.
 *
 * Why in core/ (not hal/): every model evaluates the mix at each RK4 stage, because the
 * rotor speeds are integrated states; core may not depend on hal. The flight-stack motor
 * numberings are just other tables (presets) of the same geometry type.
 *
 * Frames: body x forward, y left, z up (paper eq. 3-4). Rotor i at (x_i, y_i) with thrust
 * T_i = b_i W_i along +z and W_i = Omega_i^2. Spin s_i = +1 when the rotor turns
 * counter-clockwise seen from above (spin vector along +z), -1 clockwise.
 *
 *   U1 = sum b_i W_i             (N, total thrust)
 *   U2 = sum  y_i b_i W_i        (N m, roll torque about +x)
 *   U3 = sum -x_i b_i W_i        (N m, pitch torque about +y)
 *   U4 = sum -s_i d_i W_i        (N m, yaw: a rotor's drag torque acts on the body against its spin)
 *   w  = sum  s_i Omega_i        (rad/s, rotor momentum imbalance; the paper's omega)
 *
 * For the paper layout this is eq. (4) term for term: U2 = l b (W1 + W2 - W3 - W4) etc.
 */
#ifndef QS_MIXER_H
#define QS_MIXER_H

#include <stdint.h>

#include "qs/error.h"
#include "qs/params.h"
#include "qs/scalar.h"

#define QS_ROTOR_COUNT 4

typedef struct qs_rotor {
    qs_scalar x_m;                /* position along body x (forward), m */
    qs_scalar y_m;                /* position along body y (left), m */
    qs_scalar z_m;                /* hub height above the centre of mass, m (no torque of
                                     its own: thrust is along body z) */
    int8_t spin;                  /* +1 counter-clockwise from above, -1 clockwise */
    qs_scalar thrust_coeff_n_s2;  /* b_i > 0 */
    qs_scalar drag_coeff_n_m_s2;  /* d_i >= 0 */
    qs_scalar inertia_kg_m2;      /* J_i >= 0, polar moment about its axis */
} qs_rotor;

/* Rotor i of the table is motor i + 1 of the flight stack whose numbering it follows. */
typedef struct qs_frame {
    qs_rotor rotor[QS_ROTOR_COUNT];
} qs_frame;

typedef enum qs_frame_id {
    QS_FRAME_PAPER = 0,           /* 1 FL ccw, 2 RL cw, 3 RR ccw, 4 FR cw (paper eq. 4) */
    QS_FRAME_BETAFLIGHT_QUADX,    /* 1 RR cw, 2 FR ccw, 3 RL ccw, 4 FL cw (props-in default) */
    QS_FRAME_PX4_QUADX,           /* 1 FR ccw, 2 RL ccw, 3 FL cw, 4 RR cw */
    QS_FRAME_ARDUPILOT_QUADX,     /* the same: AP_MotorsMatrix QUAD X (motor 1 at 45 deg ccw,
                                     2 at -135 ccw, 3 at -45 cw, 4 at 135 cw) */
    QS_FRAME_COUNT
} qs_frame_id;

/* "paper", "betaflight-quadx", "px4-quadx", indexed by qs_frame_id. */
extern const char *const qs_frame_names[QS_FRAME_COUNT];

/* Frame id of name; QS_ERR_UNKNOWN_NAME if none. */
qs_err qs_frame_by_name(const char *name, qs_frame_id *out);

/*
 * The rotor table of p as it is: rotor i is motor i + 1 of the set's own numbering.
 * QS_ERR_ARG for NULL.
 */
qs_err qs_frame_from_params(const qs_params *p, qs_frame *out);

/*
 * The rotor table of p renumbered as the flight stack id numbers a quad X: motor k is the
 * table's rotor in the quadrant the stack puts motor k in, with that rotor's position,
 * height, b and d, and the stack's spin for it (its default props direction). QS_ERR_ARG
 * for a bad id or NULL; QS_ERR_GEOMETRY unless the table has one rotor in each quadrant
 * (x and y both non-zero).
 */
qs_err qs_frame_preset(qs_frame_id id, const qs_params *p, qs_frame *out);

/*
 * The mix, precomputed. Row k of U = M W is kept as scale[k] * sum_i coef[k][i] W_i with
 * scale[k] = max_i |M_ki|, so a symmetric frame has coef = +-1 exactly and the sums round
 * exactly as the factored eq. (4) does.
 */
typedef struct qs_mixer {
    qs_scalar coef[4][QS_ROTOR_COUNT];
    qs_scalar scale[4];
    qs_scalar spin[QS_ROTOR_COUNT];
} qs_mixer;

/*
 * Precompute the mix of frame f. Returns QS_ERR_NONFINITE / QS_ERR_NONPOSITIVE /
 * QS_ERR_NEGATIVE / QS_ERR_ARG for a bad rotor entry, QS_ERR_GEOMETRY when the rotors
 * cannot produce independent U1..U4 (singular M).
 */
qs_err qs_mixer_init(qs_mixer *m, const qs_frame *f);

/*
 * The mix of frame f with rotor i's thrust and drag coefficients times gain[i] in [0, 1]
 * (a damaged or loose propeller, for fault injection): no geometry check, since a damaged
 * vehicle may well have lost an axis. f must have passed qs_mixer_init. QS_ERR_ARG for a
 * gain outside [0, 1] or NULL.
 */
qs_err qs_mixer_init_gains(qs_mixer *m, const qs_frame *f, const qs_scalar gain[QS_ROTOR_COUNT]);

/* U_k (row k of the mix) from the squared rotor speeds sq = W. */
static inline qs_scalar qs_mixer_row(const qs_mixer *m, int k, const qs_scalar sq[QS_ROTOR_COUNT])
{
    const qs_scalar *c = m->coef[k];
    return m->scale[k] * (c[0] * sq[0] + c[1] * sq[1] + c[2] * sq[2] + c[3] * sq[3]);
}

/* U1..U4 (N, N m, N m, N m) and w (rad/s) from rotor speeds omega_rad_s[4]. */
static inline void qs_mixer_apply(const qs_mixer *m, const qs_scalar omega_rad_s[QS_ROTOR_COUNT],
                                  qs_scalar u[4], qs_scalar *w_rad_s)
{
    /* Written out: a size-optimising compiler keeps a loop here, through memory. */
    const qs_scalar sq[QS_ROTOR_COUNT] = {
        omega_rad_s[0] * omega_rad_s[0], omega_rad_s[1] * omega_rad_s[1],
        omega_rad_s[2] * omega_rad_s[2], omega_rad_s[3] * omega_rad_s[3] };
    for (int k = 0; k < 4; k++)
        u[k] = qs_mixer_row(m, k, sq);
    *w_rad_s = m->spin[0] * omega_rad_s[0] + m->spin[1] * omega_rad_s[1] +
               m->spin[2] * omega_rad_s[2] + m->spin[3] * omega_rad_s[3];
}

/*
 * U1..U4 at four sets of rotor speeds (a step's RK4 stages) into u[s]: qs_mixer_apply's
 * sums, taken row by row (a rolled loop: compact, and a row's coefficients loaded once for
 * the four sets).
 */
static QS_ALWAYS_INLINE void qs_mixer_apply_stages(const qs_mixer *m,
                                                   const qs_scalar omega_rad_s[4][QS_ROTOR_COUNT],
                                                   qs_scalar *const u[4])
{
    qs_scalar sq[4][QS_ROTOR_COUNT];
    QS_UNROLL(4)
    for (int s = 0; s < 4; s++) {
        for (int i = 0; i < QS_ROTOR_COUNT; i++)
            sq[s][i] = omega_rad_s[s][i] * omega_rad_s[s][i];
    }
    for (int k = 0; k < 4; k++) {
        QS_UNROLL(4)
        for (int s = 0; s < 4; s++)
            u[s][k] = qs_mixer_row(m, k, sq[s]);
    }
}

#endif /* QS_MIXER_H */
