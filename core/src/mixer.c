#include "qs/mixer.h"
#include "qs/names.h"

#include <stddef.h>
#include <string.h>

const char *const qs_frame_names[QS_FRAME_COUNT] = {
    "paper",
    "betaflight-quadx",
    "px4-quadx",
    "ardupilot-quadx",
};

qs_err qs_frame_by_name(const char *name, qs_frame_id *out)
{
    if (name == NULL || out == NULL)
        return QS_ERR_ARG;
    const int i = qs_name_index(qs_frame_names, QS_FRAME_COUNT, name);
    if (i < 0)
        return QS_ERR_UNKNOWN_NAME;
    *out = (qs_frame_id)i;
    return QS_OK;
}

/* Corners as signs of (x, y): front-left, rear-left, rear-right, front-right. */
typedef struct {
    int8_t sx, sy, spin;
} corner;

static const corner layouts[QS_FRAME_COUNT][QS_ROTOR_COUNT] = {
    /* paper eq. (4): 1 FL ccw, 2 RL cw, 3 RR ccw, 4 FR cw */
    { { +1, +1, +1 }, { -1, +1, -1 }, { -1, -1, +1 }, { +1, -1, -1 } },
    /* Betaflight mixerQuadX order REAR_R, FRONT_R, REAR_L, FRONT_L; default spin cw, ccw, ccw, cw */
    { { -1, -1, -1 }, { +1, -1, +1 }, { -1, +1, +1 }, { +1, +1, -1 } },
    /* PX4 quad_x: front_right ccw, rear_left ccw, front_left cw, rear_right cw */
    { { +1, -1, +1 }, { -1, +1, +1 }, { +1, +1, -1 }, { -1, -1, -1 } },
    /* ArduPilot QUAD X (AP_MotorsMatrix.cpp, 6a8c9b91f2): the same corners and spins */
    { { +1, -1, +1 }, { -1, +1, +1 }, { +1, +1, -1 }, { -1, -1, -1 } },
};

/* Rotor i of p's table. */
static void table_rotor(const qs_params *p, int i, qs_rotor *r)
{
    r->x_m = p->rotor_x_m[i];
    r->y_m = p->rotor_y_m[i];
    r->z_m = p->rotor_z_m[i];
    r->spin = p->rotor_spin[i] > 0 ? 1 : -1;
    r->thrust_coeff_n_s2 = p->rotor_thrust_coeff_n_s2[i];
    r->drag_coeff_n_m_s2 = p->rotor_drag_coeff_n_m_s2[i];
    r->inertia_kg_m2 = p->rotor_inertia_i_kg_m2[i];
}

qs_err qs_frame_from_params(const qs_params *p, qs_frame *out)
{
    if (p == NULL || out == NULL)
        return QS_ERR_ARG;
    for (int i = 0; i < QS_ROTOR_COUNT; i++)
        table_rotor(p, i, &out->rotor[i]);
    return QS_OK;
}

qs_err qs_frame_preset(qs_frame_id id, const qs_params *p, qs_frame *out)
{
    if (p == NULL || out == NULL || (int)id < 0 || id >= QS_FRAME_COUNT)
        return QS_ERR_ARG;
    qs_frame f;
    for (int k = 0; k < QS_ROTOR_COUNT; k++) {
        const corner *c = &layouts[id][k];
        int found = -1, n = 0;
        for (int i = 0; i < QS_ROTOR_COUNT; i++) {
            const int sx = p->rotor_x_m[i] > 0 ? 1 : p->rotor_x_m[i] < 0 ? -1 : 0;
            const int sy = p->rotor_y_m[i] > 0 ? 1 : p->rotor_y_m[i] < 0 ? -1 : 0;
            if (sx == c->sx && sy == c->sy) {
                found = i;
                n++;
            }
        }
        if (n != 1)
            return QS_ERR_GEOMETRY;
        table_rotor(p, found, &f.rotor[k]);
        f.rotor[k].spin = c->spin;
    }
    *out = f;
    return QS_OK;
}

/* Determinant of a 4x4 matrix by cofactor expansion (init only). */
static qs_scalar det4(const qs_scalar a[4][4])
{
    qs_scalar det = 0;
    for (int c = 0; c < 4; c++) {
        qs_scalar minor[3][3];
        for (int i = 1; i < 4; i++) {
            int mj = 0;
            for (int j = 0; j < 4; j++) {
                if (j != c)
                    minor[i - 1][mj++] = a[i][j];
            }
        }
        qs_scalar m3 = minor[0][0] * (minor[1][1] * minor[2][2] - minor[1][2] * minor[2][1]) -
                       minor[0][1] * (minor[1][0] * minor[2][2] - minor[1][2] * minor[2][0]) +
                       minor[0][2] * (minor[1][0] * minor[2][1] - minor[1][1] * minor[2][0]);
        det += (c % 2 == 0 ? a[0][c] : -a[0][c]) * m3;
    }
    return det;
}

/* The mix of f with each rotor's b and d times gain[i]; returns the first problem with a
   rotor entry (the table is built anyway, for the gains path). */
static qs_err build(qs_mixer *m, const qs_frame *f, const qs_scalar gain[QS_ROTOR_COUNT],
                    qs_scalar mat[4][4])
{
    qs_err err = QS_OK;
    for (int i = 0; i < QS_ROTOR_COUNT; i++) {
        const qs_rotor *r = &f->rotor[i];
        qs_err e = QS_OK;
        if (!qs_isfinite(r->x_m) || !qs_isfinite(r->y_m) || !qs_isfinite(r->thrust_coeff_n_s2) ||
            !qs_isfinite(r->drag_coeff_n_m_s2) || !qs_isfinite(r->inertia_kg_m2))
            e = QS_ERR_NONFINITE;
        else if (!(r->thrust_coeff_n_s2 > 0))
            e = QS_ERR_NONPOSITIVE;
        else if (r->drag_coeff_n_m_s2 < 0 || r->inertia_kg_m2 < 0)
            e = QS_ERR_NEGATIVE;
        else if (r->spin != 1 && r->spin != -1)
            e = QS_ERR_ARG;
        if (err == QS_OK)
            err = e;
        const qs_scalar s = r->spin > 0 ? QS_K(1.0) : QS_K(-1.0);
        const qs_scalar b = r->thrust_coeff_n_s2 * gain[i], d = r->drag_coeff_n_m_s2 * gain[i];
        mat[0][i] = b;
        mat[1][i] = r->y_m * b;
        mat[2][i] = -r->x_m * b;
        mat[3][i] = -s * d;
        m->spin[i] = s;
    }
    for (int k = 0; k < 4; k++) {
        qs_scalar scale = 0;
        for (int i = 0; i < QS_ROTOR_COUNT; i++) {
            if (qs_abs(mat[k][i]) > scale)
                scale = qs_abs(mat[k][i]);
        }
        /* d = 0 everywhere is a vehicle without yaw authority, not a broken table. */
        if (!(scale > 0) && k != 3 && err == QS_OK)
            err = QS_ERR_GEOMETRY;
        if (!(scale > 0))
            scale = QS_K(1.0);
        m->scale[k] = scale;
        for (int i = 0; i < QS_ROTOR_COUNT; i++)
            m->coef[k][i] = mat[k][i] / scale;
    }
    return err;
}

qs_err qs_mixer_init(qs_mixer *m, const qs_frame *f)
{
    if (m == NULL || f == NULL)
        return QS_ERR_ARG;
    static const qs_scalar one[QS_ROTOR_COUNT] = { 1, 1, 1, 1 };
    qs_scalar mat[4][4];
    const qs_err err = build(m, f, one, mat);
    if (err != QS_OK)
        return err;
    /* Singular if the normalised rows are dependent (scale-free test); a zero yaw row
       (d = 0) is allowed and leaves U4 = 0. */
    bool yaw_zero = true;
    for (int i = 0; i < QS_ROTOR_COUNT; i++)
        yaw_zero = yaw_zero && m->coef[3][i] == 0;
    if (!yaw_zero && !(qs_abs(det4((const qs_scalar(*)[4])m->coef)) > QS_K(1e-6)))
        return QS_ERR_GEOMETRY;
    return QS_OK;
}

qs_err qs_mixer_init_gains(qs_mixer *m, const qs_frame *f, const qs_scalar gain[QS_ROTOR_COUNT])
{
    if (m == NULL || f == NULL || gain == NULL)
        return QS_ERR_ARG;
    for (int i = 0; i < QS_ROTOR_COUNT; i++) {
        if (!(gain[i] >= 0 && gain[i] <= 1))
            return QS_ERR_ARG;
    }
    qs_scalar mat[4][4];
    (void)build(m, f, gain, mat);
    return QS_OK;
}
