/*
 * quadsim run --scalar fixed (the paper model in fixed point, qs/model_paper_q.h) end to
 * end: against the build's own scalar on the same runs, with ideal motors and through
 * the ESCs (positions within 1e-4 m, angles within 1e-5 rad wrapped, rotor speeds within
 * 1e-6 relative over 3 s: the model's own tests hold it to 1 mrad and 1 cm over 10 s);
 * the saturation note with its step; and every bad --scalar: exit 2, one line.
 */
#include "cli_harness.h"

static const char paper_header[] =
    "t_s,x_m,vx_m_s,y_m,vy_m_s,z_m,vz_m_s,phi_rad,dphi_rad_s,theta_rad,dtheta_rad_s,psi_rad,"
    "dpsi_rad_s,omega1_rad_s,omega2_rad_s,omega3_rad_s,omega4_rad_s\n";

#define PI 3.14159265358979323846

static double wrap(double a)
{
    a = fmod(a, 2 * PI);
    return a > PI ? a - 2 * PI : a <= -PI ? a + 2 * PI : a;
}

/* The two runs of args (the second with --scalar fixed), row by row. */
static void compare(const char *const *args, const char *const *fixed_args, const char *what)
{
    csv a = run_csv(args), b = run_csv(fixed_args);
    QS_CHECK(a.rows == b.rows && a.rows > 2);
    double e_pos = 0, e_ang = 0, e_rot = 0;
    for (size_t r = 0; a.rows == b.rows && r < a.rows; r++) {
        for (size_t c = 1; c <= 5; c += 2)
            e_pos = fmax(e_pos, fabs(at(&a, r, c) - at(&b, r, c)));
        for (size_t c = 7; c <= 11; c += 2)
            e_ang = fmax(e_ang, fabs(wrap(at(&a, r, c) - at(&b, r, c))));
        for (size_t c = 13; c <= 16; c++)
            e_rot = fmax(e_rot, fabs(at(&a, r, c) - at(&b, r, c)) / fmax(at(&a, r, c), 1.0));
    }
    printf("  %s: fixed against %s over %zu rows: position %.3g m, angles %.3g rad, rotors "
           "%.3g\n",
           what, scalar_float ? "float" : "double", a.rows, e_pos, e_ang, e_rot);
    const double k = scalar_float ? 100 : 1; /* a float build's own rounding */
    QS_CHECK(e_pos <= 1e-4 * k);
    QS_CHECK(e_ang <= 1e-5 * k);
    QS_CHECK(e_rot <= 1e-6 * k);
    csv_free(&a);
    csv_free(&b);
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: test_cli_fixed PATH_TO_QUADSIM\n");
        return 2;
    }
    quadsim = argv[1];
    csv_want_header = paper_header;
    if (!scratch_setup("cli_fixed_XXXXXX")) {
        QS_FAIL("setup of the scratch directory");
        return qs_test_finish("test_cli_fixed");
    }
    probe_scalar();
    compare(ARGS("run", "--omega", "830,790,815,800", "--ic", "z=1,phi=0.1,theta=0.05,dpsi=0.2",
                 "--duration", "3", "--every", "10"),
            ARGS("run", "--scalar", "fixed", "--omega", "830,790,815,800", "--ic",
                 "z=1,phi=0.1,theta=0.05,dpsi=0.2", "--duration", "3", "--every", "10"),
            "ideal motors, tilted");
    /* Through the ESCs, motor lag on: a tumble past 2 pi (the angles written wrapped). */
    compare(ARGS("run", "--esc", "pwm", "--cmd", "1500,1520,1480,1510", "--duration", "3",
                 "--every", "10"),
            ARGS("run", "--scalar", "fixed", "--esc", "pwm", "--cmd", "1500,1520,1480,1510",
                 "--duration", "3", "--every", "10"),
            "PWM through the ESCs");
    /* The build's own scalar by name is the default run. */
    result r = run_q(ARGS("run", "--scalar", scalar_float ? "float" : "double", "--omega",
                          "800,800,800,800"));
    QS_CHECK_INT(r.status, 0);
    result_free(&r);
    /* Full thrust on two rotors: the roll rate runs past the format's 64 rad/s. */
    r = run_q(ARGS("run", "--scalar", "fixed", "--esc", "pwm", "--cmd", "2000,1000,1000,2000",
                   "--duration", "2", "--every", "100"));
    QS_CHECK_INT(r.status, 0);
    const char *note = r.err != NULL ? strstr(r.err, "quadsim run: note: fixed point saturated "
                                                     "at step ") : NULL;
    QS_CHECK(note != NULL);
    if (note != NULL) {
        const long step = strtol(note + strlen("quadsim run: note: fixed point saturated at "
                                               "step "), NULL, 10);
        printf("  saturation: %.80s\n", note);
        QS_CHECK(step > 100 && step < 2000);
    }
    result_free(&r);
    ERR(ARGS("run", "--scalar", "fixed", "--model", "rigid", "--omega", "1,1,1,1"),
        "--scalar fixed: the paper model only");
    ERR(ARGS("run", "--scalar", scalar_float ? "double" : "float", "--omega", "1,1,1,1"),
        scalar_float ? "--scalar double: this build's scalar is float"
                     : "--scalar float: this build's scalar is double");
    ERR(ARGS("run", "--scalar", "q15", "--omega", "1,1,1,1"), "unknown scalar 'q15'");
    ERR(ARGS("run", "--scalar", "fixed", "--ic", "x=2000", "--omega", "1,1,1,1"), "--ic");
    ERR(ARGS("run", "--scalar", "fixed", "--faults", "f.txt", "--omega", "1,1,1,1"),
        "--scalar fixed takes --omega or --esc");
    scratch_teardown(ARGS(NULL));
    return qs_test_finish("test_cli_fixed");
}
