/* The mixer: eq. (4) exactly for the paper layout; the flight stacks' motor numberings. */
#include <math.h>

#include "qs/mixer.h"
#include "qs_test.h"

static qs_params P;

/* splitmix64: the tests' own seeded generator. */
static uint64_t rng_state = 0x9E3779B97F4A7C15u;
static double uniform(double lo, double hi)
{
    uint64_t z = (rng_state += 0x9E3779B97F4A7C15u);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9u;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBu;
    z ^= z >> 31;
    return lo + (hi - lo) * (double)(z >> 11) * 0x1.0p-53;
}

static void test_paper_eq4_exact(void)
{
    qs_frame f;
    qs_mixer m;
    QS_CHECK_INT(qs_frame_preset(QS_FRAME_PAPER, &P, &f), QS_OK);
    QS_CHECK_INT(qs_mixer_init(&m, &f), QS_OK);
    const qs_scalar b = P.thrust_coeff_n_s2, lb = P.arm_m * P.thrust_coeff_n_s2, d = P.drag_coeff_n_m_s2;
    int exact = 0;
    for (int n = 0; n < 10000; n++) {
        qs_scalar om[4], u[4], w;
        for (int i = 0; i < 4; i++)
            om[i] = (qs_scalar)uniform(0, 1145);
        qs_mixer_apply(&m, om, u, &w);
        const qs_scalar W1 = om[0] * om[0], W2 = om[1] * om[1], W3 = om[2] * om[2], W4 = om[3] * om[3];
        /* Eq. (4) as printed (factored), evaluated in the scalar type: bit for bit. */
        exact += u[0] == b * (W1 + W2 + W3 + W4);
        exact += u[1] == lb * (W1 + W2 - W3 - W4);
        exact += u[2] == lb * (-W1 + W2 + W3 - W4);
        exact += u[3] == d * (-W1 + W2 - W3 + W4);
        exact += w == om[0] - om[1] + om[2] - om[3];
    }
    QS_CHECK_INT(exact, 5 * 10000);
}

/* Expected corner and spin of each motor, from the stacks' documentation:
   sx, sy: sign of body x (forward) and y (left); spin +1 ccw from above. */
typedef struct {
    int sx, sy, spin;
} motor_pos;

static void check_layout(qs_frame_id id, const motor_pos want[4], const char *name)
{
    qs_frame f;
    QS_CHECK_INT(qs_frame_preset(id, &P, &f), QS_OK);
    qs_frame_id back;
    QS_CHECK_INT(qs_frame_by_name(name, &back), QS_OK);
    QS_CHECK_INT(back, id);
    for (int i = 0; i < 4; i++) {
        QS_CHECK_INT(f.rotor[i].x_m > 0 ? 1 : -1, want[i].sx);
        QS_CHECK_INT(f.rotor[i].y_m > 0 ? 1 : -1, want[i].sy);
        QS_CHECK_INT(f.rotor[i].spin, want[i].spin);
        QS_CHECK(qs_abs(f.rotor[i].x_m) == P.arm_m && qs_abs(f.rotor[i].y_m) == P.arm_m);
    }
}

static void test_stack_numbering(void)
{
    /* Paper (eq. 4): 1 front-left ccw, 2 rear-left cw, 3 rear-right ccw, 4 front-right cw. */
    const motor_pos paper[4] = { { 1, 1, 1 }, { -1, 1, -1 }, { -1, -1, 1 }, { 1, -1, -1 } };
    /* Betaflight Quad X: 1 rear-right cw, 2 front-right ccw, 3 rear-left ccw, 4 front-left cw. */
    const motor_pos bf[4] = { { -1, -1, -1 }, { 1, -1, 1 }, { -1, 1, 1 }, { 1, 1, -1 } };
    /* PX4 Quad X: 1 front-right ccw, 2 rear-left ccw, 3 front-left cw, 4 rear-right cw. */
    const motor_pos px4[4] = { { 1, -1, 1 }, { -1, 1, 1 }, { 1, 1, -1 }, { -1, -1, -1 } };
    check_layout(QS_FRAME_PAPER, paper, "paper");
    check_layout(QS_FRAME_BETAFLIGHT_QUADX, bf, "betaflight-quadx");
    check_layout(QS_FRAME_PX4_QUADX, px4, "px4-quadx");
    /* ArduPilot QUAD X (AP_MotorsMatrix): 1 at +45 deg ccw, 2 at -135 ccw, 3 at -45 cw,
       4 at +135 cw (angles clockwise from the nose): the PX4 numbering again. */
    check_layout(QS_FRAME_ARDUPILOT_QUADX, px4, "ardupilot-quadx");
    qs_frame_id id;
    QS_CHECK_INT(qs_frame_by_name("quadx", &id), QS_ERR_UNKNOWN_NAME);
}

/* Same physical vehicle whatever the numbering: speeding up the front-left motor gives
   +roll (left side up), -pitch (nose down) and, for a cw motor, +yaw reaction. */
static void test_same_physics(void)
{
    const int front_left[QS_FRAME_COUNT] = { 0, 3, 2, 2 };
    for (int id = 0; id < QS_FRAME_COUNT; id++) {
        qs_frame f;
        qs_mixer m;
        qs_frame_preset((qs_frame_id)id, &P, &f);
        QS_CHECK_INT(qs_mixer_init(&m, &f), QS_OK);
        qs_scalar om[4] = { 800, 800, 800, 800 }, u[4], w;
        qs_mixer_apply(&m, om, u, &w);
        QS_CHECK(u[1] == 0 && u[2] == 0 && u[3] == 0 && w == 0);
        QS_CHECK_REL(u[0], 4 * 3.788e-6 * 640000.0, 1e-6);
        om[front_left[id]] = 900;
        qs_mixer_apply(&m, om, u, &w);
        const double dW = 900.0 * 900.0 - 800.0 * 800.0;
        QS_CHECK_REL(u[1], +0.209275 * 3.788e-6 * dW, 1e-5);
        QS_CHECK_REL(u[2], -0.209275 * 3.788e-6 * dW, 1e-5);
        const int spin = f.rotor[front_left[id]].spin;
        QS_CHECK_REL(u[3], -spin * 9.09e-8 * dW, 1e-5);
        QS_CHECK_REL(w, spin * 100.0, 1e-6);
    }
}

static void test_errors(void)
{
    qs_frame f;
    qs_mixer m;
    qs_frame_preset(QS_FRAME_PAPER, &P, &f);
    qs_frame g = f;
    for (int i = 0; i < 4; i++)
        g.rotor[i].x_m = g.rotor[i].y_m = 0; /* all at the centre: no roll or pitch torque */
    QS_CHECK_INT(qs_mixer_init(&m, &g), QS_ERR_GEOMETRY);
    g = f;
    g.rotor[0].spin = g.rotor[1].spin = g.rotor[2].spin = g.rotor[3].spin = 1; /* singular yaw mix */
    QS_CHECK_INT(qs_mixer_init(&m, &g), QS_ERR_GEOMETRY);
    g = f;
    g.rotor[2].thrust_coeff_n_s2 = 0;
    QS_CHECK_INT(qs_mixer_init(&m, &g), QS_ERR_NONPOSITIVE);
    g = f;
    g.rotor[1].drag_coeff_n_m_s2 = QS_K(-1e-8);
    QS_CHECK_INT(qs_mixer_init(&m, &g), QS_ERR_NEGATIVE);
    g = f;
    g.rotor[2].inertia_kg_m2 = QS_K(-1e-9);
    QS_CHECK_INT(qs_mixer_init(&m, &g), QS_ERR_NEGATIVE);
    g = f;
    g.rotor[0].inertia_kg_m2 = (qs_scalar)NAN;
    QS_CHECK_INT(qs_mixer_init(&m, &g), QS_ERR_NONFINITE);
    g = f;
    g.rotor[3].y_m = (qs_scalar)INFINITY;
    QS_CHECK_INT(qs_mixer_init(&m, &g), QS_ERR_NONFINITE);
    g = f;
    g.rotor[0].spin = 0;
    QS_CHECK_INT(qs_mixer_init(&m, &g), QS_ERR_ARG);
    QS_CHECK_INT(qs_frame_preset(QS_FRAME_COUNT, &P, &f), QS_ERR_ARG);
    /* d = 0 (allowed by the parameters): no yaw torque, but a working mixer. */
    g = f;
    for (int i = 0; i < 4; i++)
        g.rotor[i].drag_coeff_n_m_s2 = 0;
    QS_CHECK_INT(qs_mixer_init(&m, &g), QS_OK);
    qs_scalar om[4] = { 900, 800, 850, 700 }, u[4], w;
    qs_mixer_apply(&m, om, u, &w);
    QS_CHECK(u[3] == 0);
    QS_CHECK(u[0] > 0 && u[1] != 0);
}

int main(void)
{
    qs_params_preset("paper-table1", &P);
    test_paper_eq4_exact();
    test_stack_numbering();
    test_same_physics();
    test_errors();
    return qs_test_finish("test_mixer");
}
