/*
 * `quadsim run --model rigid`, end to end: the binary (argv[1]) is spawned with posix_spawn,
 * its standard output and error captured in files, its exit status checked.
 *
 * The rigid CSV (header, 28 columns), physics through the CLI against values computed here
 * independently (free fall, ISA barometer, rest on the ground, Z-Y-X Euler quaternion, exact
 * hover on every frame), the built-in scenarios, script files (ESC and omega kinds, 'end',
 * default length, --duration), bad scripts and option conflicts (status 2, one stderr line,
 * nothing on stdout, no --out file), and seeded sensor noise (reproducible, seed-dependent,
 * independent of which rows are written).
 *
 * The rigid model flies x500 unless --preset says otherwise; the checks computed by hand for
 * paper-table1 (the paper's vehicle, and this file's first) name it with --preset.
 *
 * Runs in a fresh directory made under the working directory, removed at the end.
 */
#include "cli_harness.h"

#define NCOLS 42
static const char csv_header[] =
    "t_s,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,qw,qx,qy,qz,phi_rad,theta_rad,psi_rad,p_rad_s,q_rad_s,"
    "r_rad_s,omega1_rad_s,omega2_rad_s,omega3_rad_s,omega4_rad_s,acc_x_m_s2,acc_y_m_s2,"
    "acc_z_m_s2,gyro_x_rad_s,gyro_y_rad_s,gyro_z_rad_s,baro_pa,mag_x_t,mag_y_t,mag_z_t,"
    "gps_x_m,gps_y_m,gps_z_m,gps_vx_m_s,gps_vy_m_s,gps_vz_m_s,wind_x_m_s,wind_y_m_s,wind_z_m_s,"
    "battery_v,battery_a\n";
enum {
    COL_T = 0,
    COL_X = 1,
    COL_Y = 2,
    COL_Z = 3,
    COL_VX = 4,
    COL_VY = 5,
    COL_VZ = 6,
    COL_QW = 7,
    COL_QX = 8,
    COL_QY = 9,
    COL_QZ = 10,
    COL_PHI = 11,
    COL_THETA = 12,
    COL_PSI = 13,
    COL_P = 14,
    COL_OMEGA1 = 17,
    COL_ACC_X = 21,
    COL_ACC_Z = 23,
    COL_GYRO_X = 24,
    COL_BARO = 27,
    COL_MAG_X = 28,
    COL_GPS_X = 31,
    COL_GPS_VX = 34,
    COL_WIND_X = 37,
    COL_BATTERY_V = 40,
    COL_BATTERY_A = 41
};

/* paper-table1 values the checks are computed from. */
static const double M = 1.0137, G = 9.80665, B = 3.788e-6, K_GROUND = 5000.0, GEAR_Y = 0.209275;

/*
 * x500 (core/src/presets.c), the rigid model's default. Its ground contact is left to the
 * mass (stiffness 0): k sinks a point X500_SINK = 0.5 mm under a quarter of the weight at
 * standard gravity, k = M g / (4 X500_SINK); the gear sits X500_GEAR_Z below the centre of
 * mass, so at rest z = X500_GEAR_Z - X500_SINK.
 */
static const double X500_M = 2.0643077, X500_B = 8.54858e-6, X500_GEAR_Y = 0.132,
                    X500_GEAR_Z = 0.2288691, X500_SINK = 0.0005;

static char p_pwm_end[400], p_pwm[400], p_omega_end[400], p_omega[400]; /* good scripts */
static char p_bad[400], p_bad_line3[420], p_missing[400];             /* bad ones */
static char p_noise[400], p_alt[400], p_slow[400], p_stiff[400], p_nodrag[400];
static char p_wind3[400], p_gust[400], p_imu[400], p_fast_imu[400], p_gps_late[400], p_pack[400];                    /* params files */
static char p_end_frac[400], p_far[400]; /* scripts whose length the run cannot take */

/* Tolerances that are round-off only: for double, or for float. */
static double tol(double for_double, double for_float)
{
    return scalar_float ? for_float : for_double;
}

/* Exact hover speed of paper-table1: M g = 4 b H^2. */
static double hover_speed(void)
{
    return sqrt(M * G / (4.0 * B));
}

/* ISA troposphere, written out here: p = 101325 (1 - 0.0065 h / 288.15)^5.25588. */
static double isa(double h_m)
{
    return 101325.0 * pow(1.0 - 0.0065 * h_m / 288.15, 5.25588);
}

/* ---- the cases ---- */

static void test_format(void)
{
    /* Header exactly, 28 columns, 11 rows at t = k dt. */
    result r = run_q(ARGS("run", "--model", "rigid", "--omega", "800,800,800,800", "--no-ground",
                          "--duration", "0.01"));
    QS_CHECK_INT(r.status, 0);
    QS_CHECK(run_stderr_ok(&r));
    QS_CHECK(r.out_len >= sizeof csv_header - 1 &&
             memcmp(r.out, csv_header, sizeof csv_header - 1) == 0);
    csv c = csv_parse(r.out, r.out_len);
    QS_CHECK(c.header_ok && c.well_formed);
    QS_CHECK_INT(c.rows, 11);
    for (size_t i = 0; i < c.rows; i++) {
        QS_CHECK_NEAR(at(&c, i, COL_T), 0.001 * (double)i, 1e-15);
        QS_CHECK(at(&c, i, COL_OMEGA1) == 800.0);
    }
    /* Every data line has 41 commas, like the header. */
    size_t bad = 0;
    for (size_t i = 0; i < c.rows; i++)
        bad += count_char(c.line[i], strlen(c.line[i]), ',') != NCOLS - 1;
    QS_CHECK_INT(bad, 0);
    csv_free(&c);
    result_free(&r);

    /* --out gives the same bytes as standard output. */
    r = run_q(ARGS("run", "--model", "rigid", "--omega", "800,800,800,800", "--no-ground",
                   "--duration", "0.01"));
    result o = run_q(ARGS("run", "--model", "rigid", "--omega", "800,800,800,800", "--no-ground",
                          "--duration", "0.01", "--out", p_target));
    QS_CHECK(o.status == 0 && o.out_len == 0 && run_stderr_ok(&o));
    size_t len;
    char *file = read_all(p_target, &len);
    QS_CHECK(file != NULL && len == r.out_len && memcmp(file, r.out, len) == 0);
    free(file);
    (void)unlink(p_target);
    result_free(&o);
    result_free(&r);
}

static void test_free_fall(void)
{
    csv c = run_csv(ARGS("run", "--model", "rigid", "--omega", "0,0,0,0", "--no-ground",
                         "--duration", "0.5"));
    QS_CHECK_INT(c.rows, 501);
    double ez = 0, evz = 0, eacc = 0, ebaro = 0, eother = 0;
    for (size_t i = 0; i < c.rows; i++) {
        const double t = at(&c, i, COL_T);
        const double z = at(&c, i, COL_Z);
        ez = fmax(ez, fabs(z - (-0.5 * G * t * t)));
        evz = fmax(evz, fabs(at(&c, i, COL_VZ) - (-G * t)));
        for (size_t k = 0; k < 3; k++)
            eacc = fmax(eacc, fabs(at(&c, i, COL_ACC_X + k)));
        ebaro = fmax(ebaro, fabs(at(&c, i, COL_BARO) - isa(z)) / isa(z));
        /* x, y, vx, vy, attitude, rates, rotors, gyro: untouched. */
        for (size_t k = 0; k < COL_BARO; k++) {
            if (k == COL_T || k == COL_Z || k == COL_VZ || k == COL_QW ||
                (k >= COL_ACC_X && k < COL_ACC_X + 3))
                continue;
            eother = fmax(eother, fabs(at(&c, i, k)));
        }
        QS_CHECK(at(&c, i, COL_QW) == 1.0);
        /* The ideal GPS is the truth; the magnetometer, level and facing north, reads the
           presets' field (50 uT, 60 deg down, no declination): (B cos I, 0, -B sin I) in
           the z-up body frame; still air; the ideal 4S supply at 4 x 4.173 V (ArduPilot's
           full cell), no current with the rotors stopped. */
        for (size_t k = 0; k < 3; k++) {
            eother = fmax(eother, fabs(at(&c, i, COL_GPS_X + k) - at(&c, i, COL_X + k)));
            eother = fmax(eother, fabs(at(&c, i, COL_GPS_VX + k) - at(&c, i, COL_VX + k)));
            eother = fmax(eother, fabs(at(&c, i, COL_WIND_X + k)));
        }
        QS_CHECK_NEAR(at(&c, i, COL_MAG_X), 5e-5 * 0.5, tol(1e-15, 1e-11));
        QS_CHECK_NEAR(at(&c, i, COL_MAG_X + 1), 0, tol(1e-15, 1e-11));
        QS_CHECK_NEAR(at(&c, i, COL_MAG_X + 2), -5e-5 * sqrt(0.75), tol(1e-15, 1e-11));
        QS_CHECK_NEAR(at(&c, i, COL_BATTERY_V), 4 * 4.173, tol(1e-12, 1e-5));
        QS_CHECK(at(&c, i, COL_BATTERY_A) == 0.0);
    }
    if (c.rows == 501)
        QS_CHECK_NEAR(at(&c, 500, COL_Z), -0.5 * G * 0.25, tol(1e-12, 1e-5));
    printf("  free fall 0.5 s: max |z - (-g t^2/2)| %.3g m, |vz + g t| %.3g m/s, |acc| %.3g, "
           "baro rel. error %.3g\n",
           ez, evz, eacc, ebaro);
    QS_CHECK(ez <= tol(1e-12, 1e-5));
    QS_CHECK(evz <= tol(1e-12, 1e-5));
    QS_CHECK(eacc <= tol(1e-12, 1e-5));
    QS_CHECK(ebaro <= 1e-6);
    QS_CHECK(eother == 0.0);
    csv_free(&c);

    /* The barometer at another field altitude (baro_alt0_m = 1500): ISA at 1500 + z. */
    c = run_csv(ARGS("run", "--model", "rigid", "--params", p_alt, "--omega", "0,0,0,0",
                     "--no-ground", "--duration", "0.5", "--every", "50"));
    QS_CHECK_INT(c.rows, 11);
    ebaro = 0;
    for (size_t i = 0; i < c.rows; i++) {
        const double z = at(&c, i, COL_Z);
        ebaro = fmax(ebaro, fabs(at(&c, i, COL_BARO) - isa(1500.0 + z)) / isa(1500.0 + z));
    }
    printf("  baro at 1500 m: rel. error %.3g\n", ebaro);
    QS_CHECK(ebaro <= 1e-6);
    csv_free(&c);
}

/* Every row of c (a run with the rotors stopped) at rest at height z_rest: the static
   equilibrium, which the steps do not move. (float: a z near 0.23 m resolves the 0.5 mm
   sink to 1.5e-8 m, and four springs times that are ~3e-4 m/s^2 on x500.) */
static void check_at_rest(const csv *c, double z_rest, const char *what)
{
    double ez = 0, ev = 0, eacc = 0, exy = 0;
    for (size_t i = 0; i < c->rows; i++) {
        ez = fmax(ez, fabs(at(c, i, COL_Z) - z_rest));
        ev = fmax(ev, fabs(at(c, i, COL_VZ)));
        eacc = fmax(eacc, fabs(at(c, i, COL_ACC_Z) - G));
        exy = fmax(exy, fmax(fabs(at(c, i, COL_X)), fabs(at(c, i, COL_Y))));
    }
    printf("  %s: z %.17g (want %.17g), max |z - want| %.3g, |vz| %.3g, |acc_z - g| %.3g\n", what,
           c->rows > 0 ? at(c, 0, COL_Z) : (double)NAN, z_rest, ez, ev, eacc);
    QS_CHECK(c->rows > 0);
    QS_CHECK(ez <= tol(1e-12, 1e-7));
    QS_CHECK(ev <= tol(1e-12, 1e-5));
    QS_CHECK(eacc <= tol(1e-9, 1e-3));
    QS_CHECK(exy == 0.0);
}

static void test_ground_rest(void)
{
    /* paper-table1 (gear in the centre-of-mass plane) let go at z = 0: it settles where each
       of the four gear points carries a quarter of the weight, k delta = M g / 4. */
    const double z_rest = -M * G / (4.0 * K_GROUND);
    csv c = run_csv(ARGS("run", "--model", "rigid", "--preset", "paper-table1", "--ic", "z=0",
                         "--omega", "0,0,0,0", "--duration", "1", "--every", "100"));
    QS_CHECK_INT(c.rows, 11);
    if (c.rows == 11) {
        QS_CHECK(at(&c, 0, COL_Z) == 0.0);
        QS_CHECK_NEAR(at(&c, 10, COL_T), 1.0, 1e-15);
        QS_CHECK_NEAR(at(&c, 10, COL_ACC_Z), G, 1e-6);
        QS_CHECK_NEAR(at(&c, 10, COL_ACC_X), 0.0, 1e-9);
        QS_CHECK_NEAR(at(&c, 10, COL_ACC_X + 1), 0.0, 1e-9);
        QS_CHECK_NEAR(at(&c, 10, COL_Z), z_rest, 1e-7);
        QS_CHECK_NEAR(at(&c, 10, COL_VZ), 0.0, 1e-6);
        QS_CHECK(at(&c, 10, COL_X) == 0.0 && at(&c, 10, COL_Y) == 0.0);
        printf("  at rest after 1 s: z %.17g (want %.17g), acc_z %.17g\n", at(&c, 10, COL_Z),
               z_rest, at(&c, 10, COL_ACC_Z));
    }
    csv_free(&c);

    /* Without an --ic z it starts there, at rest from the first row on. */
    c = run_csv(ARGS("run", "--model", "rigid", "--preset", "paper-table1", "--omega", "0,0,0,0",
                     "--duration", "1", "--every", "100"));
    QS_CHECK_INT(c.rows, 11);
    check_at_rest(&c, z_rest, "paper-table1 resting from the start");
    csv_free(&c);
    /* The default vehicle, x500, on its skids: z = gear height - sink. */
    c = run_csv(
        ARGS("run", "--model", "rigid", "--omega", "0,0,0,0", "--duration", "1", "--every", "100"));
    QS_CHECK_INT(c.rows, 11);
    const double x500_k = X500_M * G / (4.0 * X500_SINK);
    const double x500_rest = X500_GEAR_Z - X500_M * G / (4.0 * x500_k);
    check_at_rest(&c, x500_rest, "x500 resting from the start");
    csv_free(&c);

    /*
     * Tilted by phi = 0.3 and no --ic z: the two gear points on the low side (y = -gear_y,
     * height -gear_y sin(phi) - gear_z cos(phi) above the centre of mass) placed where each
     * carries half the weight, M g / (2 k) deep; from there it settles level onto all four,
     * at the level rest height.
     */
    const double phi = 0.3;
    const struct {
        const char *preset;
        double mass, gear_y, gear_z, k, rest;
    } tilted[] = {
        {"paper-table1", M, GEAR_Y, 0.0, K_GROUND, z_rest},
        {"x500", X500_M, X500_GEAR_Y, X500_GEAR_Z, x500_k, x500_rest},
    };
    for (size_t v = 0; v < sizeof tilted / sizeof tilted[0]; v++) {
        const double z0 = tilted[v].gear_y * sin(phi) + tilted[v].gear_z * cos(phi) -
                          tilted[v].mass * G / (2.0 * tilted[v].k);
        const double rest = tilted[v].rest;
        c = run_csv(ARGS("run", "--model", "rigid", "--preset", tilted[v].preset, "--ic", "phi=0.3",
                         "--omega", "0,0,0,0", "--duration", "1", "--every", "100"));
        QS_CHECK_INT(c.rows, 11);
        if (c.rows == 11) {
            printf("  %s tilted 0.3 rad: z %.17g (want %.17g), after 1 s %.17g (want %.17g)\n",
                   tilted[v].preset, at(&c, 0, COL_Z), z0, at(&c, 10, COL_Z), rest);
            QS_CHECK_NEAR(at(&c, 0, COL_Z), z0, tol(1e-12, 1e-7));
            QS_CHECK_NEAR(at(&c, 0, COL_PHI), phi, tol(1e-12, 1e-6));
            QS_CHECK(at(&c, 0, COL_VZ) == 0.0);
            QS_CHECK_NEAR(at(&c, 10, COL_Z), rest, tol(1e-7, 1e-5));
            QS_CHECK(fabs(at(&c, 10, COL_PHI)) < 1e-5);
        }
        csv_free(&c);
    }
}

static void test_ic(void)
{
    csv c = run_csv(ARGS("run", "--model", "rigid", "--ic", "phi=0.1,theta=0.2,psi=0.3",
                         "--omega", "0,0,0,0", "--no-ground", "--duration", "0.001"));
    QS_CHECK_INT(c.rows, 2);
    if (c.rows >= 1) {
        /* q = qz(psi) (x) qy(theta) (x) qx(phi), half angles. */
        const double cf = cos(0.05), sf = sin(0.05), ct = cos(0.1), st = sin(0.1),
                     cp = cos(0.15), sp = sin(0.15);
        const double qw = cf * ct * cp + sf * st * sp;
        const double qx = sf * ct * cp - cf * st * sp;
        const double qy = cf * st * cp + sf * ct * sp;
        const double qz = cf * ct * sp - sf * st * cp;
        const double e = tol(1e-12, 1e-6);
        QS_CHECK_NEAR(at(&c, 0, COL_QW), qw, e);
        QS_CHECK_NEAR(at(&c, 0, COL_QX), qx, e);
        QS_CHECK_NEAR(at(&c, 0, COL_QY), qy, e);
        QS_CHECK_NEAR(at(&c, 0, COL_QZ), qz, e);
        QS_CHECK_NEAR(at(&c, 0, COL_PHI), 0.1, e);
        QS_CHECK_NEAR(at(&c, 0, COL_THETA), 0.2, e);
        QS_CHECK_NEAR(at(&c, 0, COL_PSI), 0.3, e);
        /* --no-ground: nothing to rest on, so z stays the 0 it was given. */
        QS_CHECK(at(&c, 0, COL_T) == 0.0 && at(&c, 0, COL_Z) == 0.0);
    }
    csv_free(&c);

    /* The other rigid states: position, velocity, body rates, rotor speeds (ESC mode). */
    c = run_csv(ARGS("run", "--model", "rigid", "--ic",
                     "x=1.5,y=-2,z=3,vx=0.25,vy=-0.5,vz=0.75,p=0.125,q=-0.25,r=0.5,omega1=500",
                     "--esc", "pwm", "--cmd", "1000,1000,1000,1000", "--no-ground", "--duration",
                     "0.001"));
    if (c.rows >= 1) {
        static const double want[] = { 1.5, -2, 3, 0.25, -0.5, 0.75 };
        for (size_t k = 0; k < 6; k++)
            QS_CHECK(at(&c, 0, COL_X + k) == want[k]);
        QS_CHECK(at(&c, 0, COL_P) == 0.125 && at(&c, 0, COL_P + 1) == -0.25 &&
                 at(&c, 0, COL_P + 2) == 0.5);
        QS_CHECK(at(&c, 0, COL_OMEGA1) == 500.0 && at(&c, 0, COL_OMEGA1 + 1) == 0.0);
        /* The ideal gyro reads the body rate. */
        QS_CHECK(at(&c, 0, COL_GYRO_X) == 0.125 && at(&c, 0, COL_GYRO_X + 2) == 0.5);
        QS_CHECK(at(&c, 0, COL_QW) == 1.0);
    }
    csv_free(&c);

    /* Paper-only names are not rigid states: one line listing the rigid names. */
    static const char names[] =
        "x y z vx vy vz phi theta psi p q r omega1 omega2 omega3 omega4";
    RUN_ERR(ARGS("--model", "rigid", "--ic", "dphi=0.1", "--omega", "0,0,0,0"), "dphi", "rigid",
            names);
    RUN_ERR(ARGS("--model", "rigid", "--ic", "z=1,dtheta=0.1", "--omega", "0,0,0,0"), "dtheta",
            names);
    RUN_ERR(ARGS("--scenario", "roll-step", "--ic", "dpsi=1"), "dpsi", names);
}

static void test_scenarios(void)
{
    result r = run_q(ARGS("run", "--scenario", "list"));
    QS_CHECK_INT(r.status, 0);
    QS_CHECK_INT(r.err_len, 0);
    QS_CHECK(strstr(r.out, "takeoff-hover-land") != NULL);
    QS_CHECK(strstr(r.out, "roll-step") != NULL);
    QS_CHECK_INT(count_char(r.out, r.out_len, '\n'), 2);
    result_free(&r);

    /*
     * takeoff-hover-land: rigid by default, 12 s, lands and stops; on x500 (the default) and
     * on paper-table1, each with its own phase times (the scenario times its brake and flare
     * for the vehicle). It starts and ends at rest on the gear, z_rest (test_ground_rest);
     * gear_z is the gear's height below the centre of mass, so z - gear_z is the gear's
     * height above the ground.
     */
    const struct {
        const char *preset; /* NULL: the default */
        double gear_z, z_rest;
    } vehicles[] = {
        {NULL, X500_GEAR_Z, X500_GEAR_Z - X500_SINK},
        {"paper-table1", 0.0, -M * G / (4.0 * K_GROUND)},
    };
    for (size_t v = 0; v < sizeof vehicles / sizeof vehicles[0]; v++) {
        const char *name = vehicles[v].preset != NULL ? vehicles[v].preset : "x500 (default)";
        const double gz = vehicles[v].gear_z, z_rest = vehicles[v].z_rest;
        csv c = vehicles[v].preset == NULL
                    ? run_csv(ARGS("run", "--scenario", "takeoff-hover-land"))
                    : run_csv(ARGS("run", "--scenario", "takeoff-hover-land", "--preset",
                                   vehicles[v].preset));
        QS_CHECK_INT(c.rows, 12001);
        if (c.rows > 1) {
            const size_t last = c.rows - 1;
            double zmax = -1e9, zmin = 1e9;
            size_t hover = 0; /* rows with the gear above 1 m and the vertical speed stopped */
            for (size_t i = 0; i < c.rows; i++) {
                zmax = fmax(zmax, at(&c, i, COL_Z));
                zmin = fmin(zmin, at(&c, i, COL_Z));
                hover += at(&c, i, COL_Z) - gz > 1.0 && fabs(at(&c, i, COL_VZ)) < 0.01;
            }
            printf("  takeoff-hover-land, %s: z start %.6f m, max %.4f m, min %.6f m, final z "
                   "%.6f m (rest %.6f), vz %.3g m/s, %zu ms hovering\n",
                   name, at(&c, 0, COL_Z), zmax, zmin, at(&c, last, COL_Z), z_rest,
                   at(&c, last, COL_VZ), hover);
            QS_CHECK_NEAR(at(&c, last, COL_T), 12.0, 1e-12);
            QS_CHECK_NEAR(at(&c, 0, COL_Z), z_rest, tol(1e-12, 1e-7));
            QS_CHECK_NEAR(at(&c, last, COL_Z), z_rest, 1e-5);
            QS_CHECK(fabs(at(&c, last, COL_VZ)) < 1e-4);
            QS_CHECK(zmax - gz > 1.0);
            /* A soft touchdown: no gear point ever deeper than 5 mm. */
            QS_CHECK(zmin - gz >= -0.005);
            /* It stops climbing and hovers (the brake timed for the vehicle): 2 s at least. */
            QS_CHECK(hover >= 2000);
            /* Straight up and down: no roll, pitch, drift. */
            QS_CHECK(fabs(at(&c, last, COL_PHI)) < 1e-6 && fabs(at(&c, last, COL_THETA)) < 1e-6);
            QS_CHECK(fabs(at(&c, last, COL_X)) < 1e-6 && fabs(at(&c, last, COL_Y)) < 1e-6);
            /* At rest on the ground at the end, motors stopped. */
            QS_CHECK_NEAR(at(&c, last, COL_ACC_Z), G, 1e-3);
            for (size_t k = 0; k < 4; k++)
                QS_CHECK(at(&c, last, COL_OMEGA1 + k) < 1.0);
        }
        csv_free(&c);
    }
    /* Explicitly rigid, and explicitly x500: the same bytes. */
    result a = run_q(ARGS("run", "--scenario", "takeoff-hover-land", "--every", "100"));
    result b = run_q(ARGS("run", "--model", "rigid", "--scenario", "takeoff-hover-land",
                          "--every", "100"));
    result x = run_q(
        ARGS("run", "--scenario", "takeoff-hover-land", "--preset", "x500", "--every", "100"));
    QS_CHECK(a.status == 0 && b.status == 0 && a.out_len > 0 && a.out_len == b.out_len &&
             memcmp(a.out, b.out, a.out_len) == 0);
    QS_CHECK(x.status == 0 && x.err_len == 0 && x.out_len == a.out_len &&
             memcmp(x.out, a.out, a.out_len) == 0);
    result_free(&a);
    result_free(&b);
    result_free(&x);

    /* roll-step (on x500): 5 s, left side up (phi > 0), no pitch or yaw. Without x500's
       rotor drag: with it, the drag on the hubs above the centre of mass swings the bank
       back through level within the 5 s. */
    csv c = run_csv(ARGS("run", "--scenario", "roll-step", "--every", "10", "--params", p_nodrag));
    QS_CHECK_INT(c.rows, 501);
    if (c.rows > 1) {
        const size_t last = c.rows - 1;
        printf("  roll-step: final phi %.6f rad, theta %.3g, psi %.3g, y %.3f m\n",
               at(&c, last, COL_PHI), at(&c, last, COL_THETA), at(&c, last, COL_PSI),
               at(&c, last, COL_Y));
        QS_CHECK_NEAR(at(&c, last, COL_T), 5.0, 1e-12);
        QS_CHECK(at(&c, last, COL_PHI) > 0.01);
        QS_CHECK(fabs(at(&c, last, COL_THETA)) < 1e-6);
        QS_CHECK(fabs(at(&c, last, COL_PSI)) < 1e-6);
        /* Banked left side up, the thrust pushes toward -y (body y is left). */
        QS_CHECK(at(&c, last, COL_Y) < 0.0);
        QS_CHECK(at(&c, last, COL_Z) - X500_GEAR_Z > 1.0); /* the gear 1 m up */
    }
    csv_free(&c);
    /* --duration overrides the scenario's length. */
    c = run_csv(ARGS("run", "--scenario", "roll-step", "--duration", "0.2", "--every", "100"));
    QS_CHECK_INT(c.rows, 3);
    csv_free(&c);
}

static void test_scripts(void)
{
    /* ESC script with 'end' on paper-table1: 0.8 s; no signal before 0.1 s, stopped until
       0.3 s, then the motors spin up through the lag. */
    csv c =
        run_csv(ARGS("run", "--model", "rigid", "--preset", "paper-table1", "--script", p_pwm_end));
    QS_CHECK_INT(c.rows, 801);
    if (c.rows == 801) {
        QS_CHECK_NEAR(at(&c, 800, COL_T), 0.8, 1e-12);
        for (size_t k = 0; k < 4; k++) {
            QS_CHECK(at(&c, 300, COL_OMEGA1 + k) == 0.0);
            QS_CHECK(at(&c, 301, COL_OMEGA1 + k) > 0.0);
            /* 1800 us: 80 % of the way from idle to omega_max, 936 rad/s. */
            QS_CHECK_NEAR(at(&c, 800, COL_OMEGA1 + k), 100.0 + 0.8 * 1045.0, 0.01);
        }
        QS_CHECK(at(&c, 800, COL_Z) > 0.05); /* 936 > 810 rad/s hover: it climbed */
    }
    csv_free(&c);
    /* The same script on x500 (the default): idle 150, omega_max 1000 rad/s, so 1800 us is
       150 + 0.8 * 850 = 830 rad/s, above its hover speed sqrt(M g / (4 b)) = 769 rad/s. */
    c = run_csv(ARGS("run", "--model", "rigid", "--script", p_pwm_end));
    QS_CHECK_INT(c.rows, 801);
    if (c.rows == 801) {
        for (size_t k = 0; k < 4; k++) {
            QS_CHECK(at(&c, 300, COL_OMEGA1 + k) == 0.0);
            QS_CHECK_NEAR(at(&c, 800, COL_OMEGA1 + k), 150.0 + 0.8 * 850.0, 0.01);
        }
        QS_CHECK(at(&c, 800, COL_Z) > at(&c, 0, COL_Z) + 0.05); /* it climbed off its skids */
    }
    csv_free(&c);
    /* Without 'end': the last command + 1 s. */
    c = run_csv(ARGS("run", "--model", "rigid", "--script", p_pwm, "--every", "100"));
    QS_CHECK_INT(c.rows, 14);
    if (c.rows == 14)
        QS_CHECK_NEAR(at(&c, 13, COL_T), 1.3, 1e-12);
    csv_free(&c);
    /* --duration overrides either. */
    c = run_csv(ARGS("run", "--model", "rigid", "--script", p_pwm_end, "--duration", "0.5",
                     "--every", "100"));
    QS_CHECK_INT(c.rows, 6);
    csv_free(&c);
    c = run_csv(ARGS("run", "--model", "rigid", "--script", p_pwm, "--duration", "2.5",
                     "--every", "100"));
    QS_CHECK_INT(c.rows, 26);
    csv_free(&c);

    /* Omega script with 'end' (0.5 s): targets through the motor lag, from step 200 on; on
       x500, 900 rad/s is above the hover speed 769 rad/s: it lifts off its skids. */
    c = run_csv(ARGS("run", "--model", "rigid", "--script", p_omega_end));
    QS_CHECK_INT(c.rows, 501);
    if (c.rows == 501) {
        QS_CHECK_NEAR(at(&c, 500, COL_T), 0.5, 1e-12);
        for (size_t k = 0; k < 4; k++) {
            QS_CHECK(at(&c, 200, COL_OMEGA1 + k) == 0.0);
            QS_CHECK(at(&c, 201, COL_OMEGA1 + k) > 0.0 && at(&c, 201, COL_OMEGA1 + k) < 900.0);
            QS_CHECK_NEAR(at(&c, 500, COL_OMEGA1 + k), 900.0, 1e-3);
        }
        QS_CHECK(at(&c, 500, COL_Z) > at(&c, 0, COL_Z) + 0.05);
    }
    csv_free(&c);
    c = run_csv(ARGS("run", "--model", "rigid", "--script", p_omega, "--every", "100"));
    QS_CHECK_INT(c.rows, 13); /* 0.2 + 1 s */
    if (c.rows == 13)
        QS_CHECK_NEAR(at(&c, 12, COL_T), 1.2, 1e-12);
    csv_free(&c);
    c = run_csv(ARGS("run", "--model", "rigid", "--script", p_omega_end, "--duration", "0.25",
                     "--every", "50"));
    QS_CHECK_INT(c.rows, 6);
    csv_free(&c);

    /* A bad script: exactly one line "quadsim run: FILE:3: ...", nothing written. */
    char prefix[500];
    snprintf(prefix, sizeof prefix, "quadsim run: %s", p_bad_line3);
    RUN_ERR(ARGS("--model", "rigid", "--script", p_bad), p_bad_line3, "motor 2");
    result r = run_q(ARGS("run", "--model", "rigid", "--script", p_bad));
    QS_CHECK(strncmp(r.err, prefix, strlen(prefix)) == 0);
    result_free(&r);
    /* Missing script file. */
    RUN_ERR(ARGS("--model", "rigid", "--script", p_missing), p_missing, "cannot open");
    r = run_q(ARGS("run", "--model", "rigid", "--script", p_missing));
    snprintf(prefix, sizeof prefix, "quadsim run: %s:", p_missing);
    QS_CHECK(strncmp(r.err, prefix, strlen(prefix)) == 0);
    result_free(&r);
}

/*
 * Script lengths the run cannot take are usage errors like the same --duration, and the
 * message blames the script, not an option the user did not give.
 */
static void test_script_lengths(void)
{
    /* 'end' at 1.5 steps of 1 ms: rejected, naming the script (its 'end' line). */
    ERR(ARGS("run", "--model", "rigid", "--script", p_end_frac), "0.0015", p_end_frac);
    result r = run_q(ARGS("run", "--model", "rigid", "--script", p_end_frac));
    if (strstr(r.err, "--duration") != NULL)
        fprintf(stderr, "  'end' not a whole number of steps, no --duration given: \"%s\"\n",
                r.err);
    QS_CHECK(strstr(r.err, "--duration") == NULL);
    result_free(&r);
    /* No 'end', last command at 1e30 s: the default length (1e33 steps) is too many steps, as
       it is for '1e30 end' or --duration 1e30; not a run of 0 steps with exit status 0. */
    ERR(ARGS("run", "--model", "rigid", "--script", p_far), "too many steps");
    /* With --duration the far command simply never comes. */
    csv c = run_csv(ARGS("run", "--model", "rigid", "--script", p_far, "--duration", "0.002"));
    QS_CHECK_INT(c.rows, 3);
    if (c.rows == 3)
        QS_CHECK(at(&c, 2, COL_OMEGA1) == 0.0);
    csv_free(&c);
}

static void test_conflicts(void)
{
    static const char O4[] = "0,0,0,0";
    RUN_ERR(ARGS("--scenario", "takeoff-hover-land", "--model", "paper"), "--scenario",
            "rigid");
    RUN_ERR(ARGS("--model", "paper", "--no-ground", "--omega", O4), "--no-ground", "paper");
    RUN_ERR(ARGS("--no-ground", "--omega", O4), "--no-ground"); /* paper is the default */
    RUN_ERR(ARGS("--model", "paper", "--seed", "1", "--omega", O4), "--seed", "paper");
    RUN_ERR(ARGS("--seed", "1", "--omega", O4), "--seed");
    RUN_ERR(ARGS("--model", "rigid", "--script", p_omega, "--omega", O4), "--script", "--omega");
    RUN_ERR(ARGS("--scenario", "roll-step", "--esc", "pwm"), "--scenario", "--esc");
    RUN_ERR(ARGS("--scenario", "roll-step", "--esc", "pwm", "--cmd", "1000,1000,1000,1000"),
            "--scenario", "--esc");
    RUN_ERR(ARGS("--scenario", "roll-step", "--script", p_pwm), "--scenario", "--script");
    RUN_ERR(ARGS("--scenario", "nope"), "'nope'", "takeoff-hover-land", "roll-step");
    RUN_ERR(ARGS("--model", "rigid", "--scenario", "Roll-Step"), "Roll-Step");
    RUN_ERR(ARGS("--model", "rigid", "--script", p_omega, "--esc-arming"), "--esc-arming");
    RUN_ERR(ARGS("--model", "rigid", "--seed", "-1", "--omega", O4), "--seed", "-1");
    RUN_ERR(ARGS("--model", "rigid", "--seed", "1.5", "--omega", O4), "--seed", "1.5");
    /* A ground too stiff for dt on paper-table1: its roll mode on four points,
       sqrt(4 k gear_y^2 / Ix) = 7180 /s at k = 1e7 N/m, and 1 ms gives 7.2 > 2.5. The message
       gives the contact's constants (paper-table1's damping, 50 N s/m, kept under the file's
       stiffness) and points at --no-ground. */
    RUN_ERR(
        ARGS("--model", "rigid", "--preset", "paper-table1", "--params", p_stiff, "--omega", O4),
        "--dt 0.001", "ground contact", "stiffness 1e+07 N/m, damping 50 N s/m per gear point",
        "0 derives them from the mass", "--no-ground");
    /* On x500, whose damping is 0 (derived): c = 0.7 sqrt(k M) = 0.7 sqrt(1e7 2.0643077)
       = 3180.43 N s/m from the file's stiffness. */
    RUN_ERR(ARGS("--model", "rigid", "--params", p_stiff, "--omega", O4), "--dt 0.001",
            "ground contact", "stiffness 1e+07 N/m, damping 3180.43 N s/m", "--no-ground");
    RUN_ERR(ARGS("--scenario", "takeoff-hover-land", "--params", p_stiff), "--no-ground");
    /* Without the ground, paper-table1's Euler coupling at its rate_max (25 rad/s) still needs
       dt < 1.1 ms: the message names the term and the largest --dt. */
    RUN_ERR(ARGS("--model", "rigid", "--preset", "paper-table1", "--dt", "0.01", "--no-ground",
                 "--omega", O4),
            "--dt 0.01 is too large for the Euler coupling at rate_max_rad_s 25",
            "the largest --dt every term takes is 0.0011 s");
    /* ...and with an envelope of 2 rad/s it runs. */
    csv c = run_csv(ARGS("run", "--model", "rigid", "--preset", "paper-table1", "--params", p_slow,
                         "--dt", "0.01", "--no-ground", "--omega", O4));
    QS_CHECK_INT(c.rows, 101);
    if (c.rows == 101)
        QS_CHECK_NEAR(at(&c, 100, COL_Z), -0.5 * G, tol(1e-12, 1e-5));
    csv_free(&c);
    /* --esc-arming with an ESC script is accepted, and honoured: 0.2 s of zero command
       (0.1 to 0.3 s) is short of the 0.5 s arming needs, so the motors never start and each
       ESC says why (exit 0): on x500, a valid set, stderr is those four lines only. */
    result r = run_q(ARGS("run", "--model", "rigid", "--script", p_pwm_end, "--esc-arming",
                          "--every", "100"));
    QS_CHECK_INT(r.status, 0);
    QS_CHECK_INT(count_char(r.err, r.err_len, '\n'), 4);
    for (int k = 1; k <= 4; k++) {
        char esc[64];
        snprintf(esc, sizeof esc, "quadsim run: note: ESC %d ignored ", k);
        const char *line = strstr(r.err, esc);
        const char *eol = line != NULL ? strchr(line, '\n') : NULL;
        const char *why = line != NULL ? strstr(line, "not armed") : NULL;
        QS_CHECK(line != NULL && eol != NULL && why != NULL && why < eol);
    }
    c = csv_parse(r.out, r.out_len);
    QS_CHECK(c.well_formed);
    QS_CHECK_INT(c.rows, 9);
    if (c.rows == 9)
        for (size_t k = 0; k < 4; k++)
            QS_CHECK(at(&c, 8, COL_OMEGA1 + k) == 0.0);
    csv_free(&c);
    result_free(&r);
}

/* Rows of c equal (as text) rows i * step of d. */
static size_t rows_not_matching(const csv *c, const csv *d, size_t step)
{
    size_t bad = 0;
    for (size_t i = 0; i < c->rows; i++) {
        const size_t j = i * step < d->rows ? i * step : d->rows - 1;
        bad += strcmp(c->line[i], d->line[j]) != 0;
    }
    return bad;
}

static void test_noise(void)
{
    const char *const a7[] = { "run", "--model", "rigid", "--params", p_noise, "--omega",
                               "0,0,0,0", "--duration", "0.2", "--seed", "7", NULL };
    const char *const a8[] = { "run", "--model", "rigid", "--params", p_noise, "--omega",
                               "0,0,0,0", "--duration", "0.2", "--seed", "8", NULL };
    result r1 = run_q(a7), r2 = run_q(a7), r3 = run_q(a8);
    QS_CHECK(r1.status == 0 && r2.status == 0 && r3.status == 0);
    QS_CHECK(run_stderr_ok(&r1) && run_stderr_ok(&r3));
    QS_CHECK(r1.out_len > 0 && r1.out_len == r2.out_len &&
             memcmp(r1.out, r2.out, r1.out_len) == 0);
    QS_CHECK(r1.out_len != r3.out_len || memcmp(r1.out, r3.out, r1.out_len) != 0);

    csv c7 = csv_parse(r1.out, r1.out_len), c8 = csv_parse(r3.out, r3.out_len);
    QS_CHECK(c7.well_formed && c8.well_formed);
    QS_CHECK_INT(c7.rows, 201);
    QS_CHECK_INT(c8.rows, 201);
    if (c7.rows == 201 && c8.rows == 201) {
        /* The noise is on the sensors only: the state columns agree, gyro and accel do not;
           baro has no noise here. */
        size_t state_diff = 0, sensor_same = 0, baro_diff = 0;
        double s_gyro = 0, s_acc = 0, m_gyro = 0;
        for (size_t i = 0; i < c7.rows; i++) {
            for (size_t k = 0; k < COL_ACC_X; k++)
                state_diff += at(&c7, i, k) != at(&c8, i, k);
            for (size_t k = COL_ACC_X; k < COL_BARO; k++)
                sensor_same += at(&c7, i, k) == at(&c8, i, k);
            baro_diff += at(&c7, i, COL_BARO) != at(&c8, i, COL_BARO);
            for (size_t k = 0; k < 3; k++) {
                const double g = at(&c7, i, COL_GYRO_X + k); /* true rate 0 */
                s_gyro += g * g;
                m_gyro += g;
            }
            /* After the first 0.1 s the vehicle rests: the true specific force is (0, 0, g). */
            if (i >= 100) {
                const double ax = at(&c7, i, COL_ACC_X), ay = at(&c7, i, COL_ACC_X + 1);
                const double az = at(&c7, i, COL_ACC_Z) - G;
                s_acc += ax * ax + ay * ay + az * az;
            }
        }
        const double sd_gyro = sqrt(s_gyro / (3.0 * 201.0));
        const double sd_acc = sqrt(s_acc / (3.0 * 101.0));
        printf("  noise: gyro sd %.4f rad/s (0.01), accel sd %.4f m/s^2 (0.1), gyro mean %.2g\n",
               sd_gyro, sd_acc, m_gyro / (3.0 * 201.0));
        QS_CHECK_INT(state_diff, 0);
        QS_CHECK_INT(sensor_same, 0);
        QS_CHECK_INT(baro_diff, 0);
        QS_CHECK(sd_gyro > 0.008 && sd_gyro < 0.012);
        QS_CHECK(sd_acc > 0.08 && sd_acc < 0.12);
        QS_CHECK(fabs(m_gyro / (3.0 * 201.0)) < 0.003);
    }

    /* --every 10 writes the same rows as --every 1 at steps 0, 10, ...: the noise is a
       function of the step, not of the rows written. */
    const char *const e10[] = { "run", "--model", "rigid", "--params", p_noise, "--omega",
                                "0,0,0,0", "--duration", "0.2", "--seed", "7", "--every", "10",
                                NULL };
    csv c10 = run_csv(e10);
    QS_CHECK_INT(c10.rows, 21);
    if (c10.rows == 21 && c7.rows == 201)
        QS_CHECK_INT(rows_not_matching(&c10, &c7, 10), 0);
    csv_free(&c10);
    /* An --every that does not divide the run: the final row still matches. */
    const char *const e30[] = { "run", "--model", "rigid", "--params", p_noise, "--omega",
                                "0,0,0,0", "--duration", "0.2", "--seed", "7", "--every", "30",
                                NULL };
    c10 = run_csv(e30);
    QS_CHECK_INT(c10.rows, 8);
    if (c10.rows == 8 && c7.rows == 201)
        QS_CHECK_INT(rows_not_matching(&c10, &c7, 30), 0);
    csv_free(&c10);

    /* No --seed is seed 0. */
    const char *const s0[] = { "run", "--model", "rigid", "--params", p_noise, "--omega",
                               "0,0,0,0", "--duration", "0.05", "--seed", "0", NULL };
    const char *const sd[] = { "run", "--model", "rigid", "--params", p_noise, "--omega",
                               "0,0,0,0", "--duration", "0.05", NULL };
    result q0 = run_q(s0), qd = run_q(sd);
    QS_CHECK(q0.status == 0 && qd.status == 0 && q0.out_len > 0 && q0.out_len == qd.out_len &&
             memcmp(q0.out, qd.out, q0.out_len) == 0);
    result_free(&q0);
    result_free(&qd);

    /* A big seed is accepted. */
    result big = run_q(ARGS("run", "--model", "rigid", "--params", p_noise, "--omega", "0,0,0,0",
                            "--duration", "0.01", "--seed", "18446744073709551615"));
    QS_CHECK_INT(big.status, 0);
    result_free(&big);

    csv_free(&c7);
    csv_free(&c8);
    result_free(&r1);
    result_free(&r2);
    result_free(&r3);
}

/*
 * The effects through `run` (README "Effects"): x500 hovering in a gusty wind reads the
 * rotor drag on its accelerometer, a_x = 4 c_r Omega wind_x / M at t = 0 (at rest, level, no
 * rate); the wind columns follow the seed; an IMU at 250 Hz holds its output for 4 steps and
 * a GPS at 10 Hz with 0.2 s latency reports the position of 0.2 s before; a real pack makes
 * the next step's rotor speed the command times V / V_full of the last; sample rates above
 * the physics rate and a GPS latency beyond its ring are refused.
 */
static void test_effects(void)
{
    const double om = 769.43, c_r = 8.06428e-5, m_x500 = 2.0643077;
    const char *const g1[] = { "run", "--model", "rigid", "--params", p_gust, "--no-ground", "--ic", "z=50",
                               "--omega", "769.43,769.43,769.43,769.43", "--duration", "0.5",
                               "--seed", "1", NULL };
    const char *const g2[] = { "run", "--model", "rigid", "--params", p_gust, "--no-ground", "--ic", "z=50",
                               "--omega", "769.43,769.43,769.43,769.43", "--duration", "0.5",
                               "--seed", "2", NULL };
    result r1 = run_q(g1), r1b = run_q(g1), r2 = run_q(g2);
    QS_CHECK(r1.status == 0 && r1b.status == 0 && r2.status == 0);
    QS_CHECK(r1.out_len == r1b.out_len && memcmp(r1.out, r1b.out, r1.out_len) == 0);
    csv c1 = csv_parse(r1.out, r1.out_len), c2 = csv_parse(r2.out, r2.out_len);
    QS_CHECK_INT(c1.rows, 501);
    QS_CHECK_INT(c2.rows, 501);
    if (c1.rows == 501 && c2.rows == 501) {
        const double wx = at(&c1, 0, COL_WIND_X), wy = at(&c1, 0, COL_WIND_X + 1);
        printf("  gusty wind: t = 0 wind (%.4f, %.4f) m/s, accel x %.6f (closed form %.6f) "
               "m/s^2; seeds 1 and 2 at 0.5 s: wind x %.4f, %.4f\n", wx, wy,
               at(&c1, 0, COL_ACC_X), 4 * c_r * om * wx / m_x500, at(&c1, 500, COL_WIND_X),
               at(&c2, 500, COL_WIND_X));
        QS_CHECK_REL(at(&c1, 0, COL_ACC_X), 4 * c_r * om * wx / m_x500, 1e-6);
        QS_CHECK_REL(at(&c1, 0, COL_ACC_X + 1), 4 * c_r * om * wy / m_x500, 1e-6);
        QS_CHECK(fabs(wx - 3.0) < 4.0 && fabs(wy + 1.0) < 4.0);
        QS_CHECK(at(&c1, 500, COL_WIND_X) != at(&c2, 500, COL_WIND_X));
        QS_CHECK(at(&c1, 500, COL_WIND_X) != at(&c1, 0, COL_WIND_X)); /* it changes */
    }
    csv_free(&c1);
    csv_free(&c2);
    result_free(&r1);
    result_free(&r1b);
    result_free(&r2);

    csv c = run_csv(ARGS("run", "--model", "rigid", "--params", p_imu, "--no-ground", "--ic", "z=50,vx=2",
                         "--omega", "769.43,769.43,769.43,769.43", "--duration", "1"));
    QS_CHECK_INT(c.rows, 1001);
    if (c.rows == 1001) {
        size_t changes = 0, off_grid = 0, gps_bad = 0;
        for (size_t i = 1; i < c.rows; i++) {
            const bool changed = at(&c, i, COL_GYRO_X) != at(&c, i - 1, COL_GYRO_X);
            changes += changed;
            off_grid += changed && i % 4 != 0;
            /* Reported from 0.2 s on: the fix taken at the last 100 ms mark 0.2 s before. */
            if (i >= 200) {
                const size_t taken = (i - 200) / 100 * 100;
                gps_bad += at(&c, i, COL_GPS_X) != at(&c, taken, COL_X);
            }
        }
        printf("  IMU at 250 Hz: %zu output changes in 1 s (%zu off the 4-step grid); GPS 10 Hz "
               "0.2 s late: %zu rows differ from the truth it was taken at\n", changes, off_grid,
               gps_bad);
        QS_CHECK_INT(changes, 250);
        QS_CHECK_INT(off_grid, 0);
        QS_CHECK_INT(gps_bad, 0);
    }
    csv_free(&c);

    const double vfull = 4 * 4.173;
    c = run_csv(ARGS("run", "--model", "rigid", "--params", p_pack, "--no-ground", "--ic", "z=50", "--omega",
                     "1000,1000,1000,1000", "--duration", "0.2"));
    QS_CHECK_INT(c.rows, 201);
    if (c.rows == 201) {
        double worst = 0;
        for (size_t i = 2; i < c.rows; i++)
            worst = fmax(worst, fabs(at(&c, i, COL_OMEGA1) -
                                     1000.0 * at(&c, i - 1, COL_BATTERY_V) / vfull));
        printf("  0.5 Ah 4S at full throttle: %.3f V, %.2f A at 0.2 s, rotor %.2f rad/s; "
               "|omega - cmd V / V_full| <= %.2g\n", at(&c, 200, COL_BATTERY_V),
               at(&c, 200, COL_BATTERY_A), at(&c, 200, COL_OMEGA1), worst);
        QS_CHECK(worst < tol(1e-9, 2e-4)); /* float: V_full and the scale in float */
        QS_CHECK(at(&c, 200, COL_BATTERY_V) < vfull - 1.0); /* I R of ~35 A on 50 mOhm */
    }
    csv_free(&c);

    RUN_ERR(ARGS("--model", "rigid", "--params", p_fast_imu, "--omega", "0,0,0,0"),
            "imu_rate_hz 2000 is above the physics rate 1/dt = 1000 Hz");
    RUN_ERR(ARGS("--model", "rigid", "--params", p_fast_imu, "--omega", "0,0,0,0", "--dt",
                 "0.0005001", "--duration", "0.5001"),
            "imu_rate_hz 2000 is above the physics rate 1/dt = 1999.6 Hz");
    RUN_ERR(ARGS("--model", "rigid", "--params", p_gps_late, "--omega", "0,0,0,0"),
            "gps_latency_s 0.1 keeps more than 31 GPS fixes in flight at 1000 Hz");
}

/*
 * --hold: the position-hold controller (tools/quadsim/hold.c) takes x500 from 1 m off, 0.5 m
 * low and yawed 0.3 rad to the target in still air (position mode ~1 rad/s, damping 0.9:
 * within 1 cm after 15 s), level and heading north; with the rotors starting at the hover
 * trim. In a constant 3 m/s wind (rotor drag on) it holds a steady offset downwind, the
 * drag over the position gain, F / (M kx) with F = c_r sum Omega_i 3, and the attitude
 * error that holds the drag's moment at the hubs adds to it (below).
 */
static void test_hold(void)
{
    csv c = run_csv(ARGS("run", "--hold", "0,0,5", "--no-ground", "--ic", "x=1,z=4.5,psi=0.3",
                         "--duration", "15", "--every", "100"));
    QS_CHECK_INT(c.rows, 151);
    if (c.rows == 151) {
        const size_t l = c.rows - 1;
        const double ex = at(&c, l, COL_X), ey = at(&c, l, COL_Y), ez = at(&c, l, COL_Z) - 5;
        printf("  --hold 0,0,5 from (1, 0, 4.5), yaw 0.3: after 15 s off by (%.2g, %.2g, %.2g) m, "
               "phi %.2g theta %.2g psi %.2g rad\n", ex, ey, ez, at(&c, l, COL_PHI),
               at(&c, l, COL_THETA), at(&c, l, COL_PSI));
        QS_CHECK(fabs(ex) < 0.01 && fabs(ey) < 0.01 && fabs(ez) < 0.01);
        QS_CHECK(fabs(at(&c, l, COL_PHI)) < 1e-3 && fabs(at(&c, l, COL_THETA)) < 1e-3);
        QS_CHECK(fabs(at(&c, l, COL_PSI)) < 1e-3);
        /* It started at the hover trim: no drop in the first tenth of a second. */
        QS_CHECK(at(&c, 1, COL_Z) > 4.49);
    }
    csv_free(&c);
    c = run_csv(ARGS("run", "--hold", "0,0,5", "--no-ground", "--ic", "z=5", "--params", p_wind3,
                     "--duration", "30", "--every", "1000"));
    QS_CHECK_INT(c.rows, 31);
    if (c.rows == 31) {
        double om_sum = 0;
        for (size_t i = 0; i < 4; i++)
            om_sum += at(&c, 30, COL_OMEGA1 + i);
        /* The drag's moment at the hubs, zr F, is held by an attitude error zr F / (Iy kR),
           which tilts the thrust M g by as much more: x = F (1 + M g zr / (Iy kR)) / (M kx). */
        const double m = 2.0643077, f = 8.06428e-5 * om_sum * 3.0;
        const double want = f * (1 + m * 9.80665 * 0.0581309 / (0.0238909 * 144.0)) / m;
        printf("  --hold in a 3 m/s wind: steady x offset %.4f m (drag / (M kx) %.4f m)\n",
               at(&c, 30, COL_X), want);
        QS_CHECK_REL(at(&c, 30, COL_X), want, 0.02);
    }
    csv_free(&c);
    ERR(ARGS("run", "--hold", "0,0"), "--hold: expected 3 comma-separated values X,Y,Z (m), got 2");
    ERR(ARGS("run", "--hold", "0,x,1"), "--hold: 'x' is not a finite number");
    ERR(ARGS("run", "--hold", "0,0,1e6"), "--hold: 1000000 m is outside the envelope");
    ERR(ARGS("run", "--hold", "0,0,1", "--model", "paper"), "--hold needs --model rigid");
    ERR(ARGS("run", "--hold", "0,0,1", "--omega", "1,1,1,1"), "exclude each other");
}

static void test_frames(void)
{
    const double H = hover_speed();
    QS_CHECK_NEAR(H, 809.99078896460, 1e-10);
    char om[128];
    snprintf(om, sizeof om, "%.17g,%.17g,%.17g,%.17g", H, H, H, H);
    static const char *const frames[] = { "paper", "betaflight-quadx", "px4-quadx" };
    for (size_t f = 0; f < 3; f++) {
        csv c = run_csv(ARGS("run", "--model", "rigid", "--preset", "paper-table1", "--frame",
                             frames[f], "--omega", om, "--no-ground", "--duration", "1", "--every",
                             "10"));
        QS_CHECK_INT(c.rows, 101);
        double zmax = 0, att = 0, drift = 0;
        for (size_t i = 0; i < c.rows; i++) {
            zmax = fmax(zmax, fabs(at(&c, i, COL_Z)));
            drift = fmax(drift, fmax(fabs(at(&c, i, COL_X)), fabs(at(&c, i, COL_Y))));
            for (size_t k = COL_PHI; k <= COL_PHI + 5; k++)
                att = fmax(att, fabs(at(&c, i, k)));
        }
        printf("  hover, frame %s: max |z| %.3g m, |x|,|y| %.3g m, attitude/rates %.3g over 1 s\n",
               frames[f], zmax, drift, att);
        QS_CHECK(c.rows == 101 && zmax < tol(1e-9, 1e-5));
        QS_CHECK(drift < tol(1e-12, 1e-6));
        QS_CHECK(att < tol(1e-12, 1e-6));
        if (c.rows == 101)
            QS_CHECK_NEAR(at(&c, 100, COL_ACC_Z), G, tol(1e-9, 1e-5));
        csv_free(&c);
    }
}

/*
 * Without --preset the rigid model flies x500: at x500's exact hover speed, M g = 4 b H^2
 * (769.43 rad/s; paper-table1's is 810), it holds its height, and stderr is empty (a valid
 * set). paper-table1 named with the rigid model: the inertia warning and the second line
 * that says what that inertia does to a rigid-body flight.
 */
static void test_default_vehicle(void)
{
    const double H = sqrt(X500_M * G / (4.0 * X500_B));
    QS_CHECK_NEAR(H, 769.43257395746, 1e-9);
    char om[128];
    snprintf(om, sizeof om, "%.17g,%.17g,%.17g,%.17g", H, H, H, H);
    const char *const args[] = { "run", "--model", "rigid", "--omega", om, "--ic", "z=1",
                                 "--no-ground", "--duration", "1", "--every", "10", NULL };
    result r = run_q(args);
    QS_CHECK_INT(r.status, 0);
    QS_CHECK_INT(r.err_len, 0);
    csv c = csv_parse(r.out, r.out_len);
    QS_CHECK(c.header_ok && c.well_formed);
    QS_CHECK_INT(c.rows, 101);
    double ez = 0, att = 0, drift = 0;
    for (size_t i = 0; i < c.rows; i++) {
        ez = fmax(ez, fabs(at(&c, i, COL_Z) - 1.0));
        drift = fmax(drift, fmax(fabs(at(&c, i, COL_X)), fabs(at(&c, i, COL_Y))));
        for (size_t k = COL_PHI; k <= COL_PHI + 5; k++)
            att = fmax(att, fabs(at(&c, i, k)));
        QS_CHECK(at(&c, i, COL_OMEGA1) == (scalar_float ? (double)(float)H : H));
    }
    printf("  x500 (default) hover: max |z - 1| %.3g m, |x|,|y| %.3g m, attitude/rates %.3g\n", ez,
           drift, att);
    QS_CHECK(c.rows == 101 && ez < tol(1e-9, 1e-5));
    QS_CHECK(drift < tol(1e-12, 1e-6));
    QS_CHECK(att < tol(1e-12, 1e-6));
    if (c.rows == 101)
        QS_CHECK_NEAR(at(&c, 100, COL_ACC_Z), G, tol(1e-9, 1e-5));
    csv_free(&c);
    result_free(&r);
    /* The same with --preset x500: the same bytes. */
    result rx = run_q(ARGS("run", "--model", "rigid", "--preset", "x500", "--omega", om, "--ic",
                           "z=1", "--no-ground", "--duration", "1", "--every", "10"));
    r = run_q(args);
    QS_CHECK(rx.status == 0 && rx.out_len > 0 && rx.out_len == r.out_len &&
             memcmp(rx.out, r.out, r.out_len) == 0);
    result_free(&rx);
    result_free(&r);

    /* paper-table1 on the rigid model: two warning lines, the second after the first. */
    r = run_q(ARGS("run", "--model", "rigid", "--preset", "paper-table1", "--omega", "0,0,0,0",
                   "--no-ground", "--duration", "0.01"));
    QS_CHECK_INT(r.status, 0);
    QS_CHECK_INT(count_char(r.err, r.err_len, '\n'), 2);
    QS_CHECK(strncmp(r.err, paper_warning, sizeof paper_warning - 1) == 0);
    QS_CHECK(r.err_len > sizeof paper_warning - 1 &&
             strncmp(r.err + sizeof paper_warning - 1, paper_rigid_warning,
                     sizeof paper_rigid_warning - 1) == 0);
    result_free(&r);
    /* The paper model on it: the first line only (the second is about rigid-body flight). */
    r = run_q(ARGS("run", "--preset", "paper-table1", "--omega", "0,0,0,0", "--duration", "0.01"));
    QS_CHECK_INT(r.status, 0);
    QS_CHECK_STREQ(r.err, paper_warning);
    result_free(&r);
}

static bool setup(void)
{
    if (!scratch_setup("cli_rigid_XXXXXX"))
        return false;
    snprintf(p_pwm_end, sizeof p_pwm_end, "%s/pwm_end.script", scratch);
    snprintf(p_pwm, sizeof p_pwm, "%s/pwm.script", scratch);
    snprintf(p_omega_end, sizeof p_omega_end, "%s/omega_end.script", scratch);
    snprintf(p_omega, sizeof p_omega, "%s/omega.script", scratch);
    snprintf(p_bad, sizeof p_bad, "%s/bad.script", scratch);
    snprintf(p_bad_line3, sizeof p_bad_line3, "%s:3:", p_bad);
    snprintf(p_missing, sizeof p_missing, "%s/no-such.script", scratch);
    snprintf(p_noise, sizeof p_noise, "%s/noise.params", scratch);
    snprintf(p_alt, sizeof p_alt, "%s/alt.params", scratch);
    snprintf(p_slow, sizeof p_slow, "%s/slow.params", scratch);
    snprintf(p_stiff, sizeof p_stiff, "%s/stiff.params", scratch);
    snprintf(p_nodrag, sizeof p_nodrag, "%s/nodrag.params", scratch);
    snprintf(p_gust, sizeof p_gust, "%s/gust.params", scratch);
    snprintf(p_wind3, sizeof p_wind3, "%s/wind3.params", scratch);
    snprintf(p_imu, sizeof p_imu, "%s/imu.params", scratch);
    snprintf(p_fast_imu, sizeof p_fast_imu, "%s/fast_imu.params", scratch);
    snprintf(p_gps_late, sizeof p_gps_late, "%s/gps_late.params", scratch);
    snprintf(p_pack, sizeof p_pack, "%s/pack.params", scratch);
    snprintf(p_end_frac, sizeof p_end_frac, "%s/end_frac.script", scratch);
    snprintf(p_far, sizeof p_far, "%s/far.script", scratch);
    return write_str(p_pwm_end, "# ESC script\n"
                                "0.1 pwm 1000 1000 1000 1000\n"
                                "0.3 pwm 1800 1800 1800 1800\n"
                                "0.8 end\n") &&
           write_str(p_pwm, "0.1 pwm 1000 1000 1000 1000\n"
                            "0.3 pwm 1800 1800 1800 1800\n") &&
           write_str(p_omega_end, "0 omega 0 0 0 0\n"
                                  "0.2 omega 900 900 900 900\n"
                                  "0.5 end\n") &&
           write_str(p_omega, "0 omega 0 0 0 0\r\n"
                              "0.2 omega 900 900 900 900\r\n") &&
           write_str(p_bad, "0 omega 0 0 0 0\n"
                            "# next line is bad\n"
                            "0.2 omega 900 fast 900 900\n") &&
           write_str(p_noise, "gyro_noise_rad_s = 0.01\n"
                              "accel_noise_m_s2 = 0.1\n") &&
           write_str(p_alt, "baro_alt0_m = 1500\n") &&
           write_str(p_slow, "rate_max_rad_s = 2\n") &&
           write_str(p_stiff, "ground_stiffness_n_m = 1e7\n") &&
           write_str(p_nodrag, "rotor_drag_n_s2_m = 0\n") &&
           write_str(p_wind3, "wind_x_m_s = 3\n") &&
           write_str(p_gust, "wind_x_m_s = 3\nwind_y_m_s = -1\nturb_sigma_u_m_s = 1\n"
                             "turb_sigma_v_m_s = 1\nturb_sigma_w_m_s = 0.5\n") &&
           write_str(p_imu, "imu_rate_hz = 250\ngyro_noise_density_rad_s_rthz = 0.001\n"
                            "gps_rate_hz = 10\ngps_latency_s = 0.2\n") &&
           write_str(p_fast_imu, "imu_rate_hz = 2000\n") &&
           write_str(p_gps_late, "gps_latency_s = 0.1\n") &&
           write_str(p_pack, "battery_capacity_ah = 0.5\nbattery_resistance_ohm = 0.05\n"
                             "motor_tau_up_s = 0\nmotor_tau_down_s = 0\n") &&
           write_str(p_end_frac, "0 omega 0 0 0 0\n0.0015 end\n") &&
           write_str(p_far, "1e30 omega 0 0 0 0\n");
}

static void teardown(void)
{
    scratch_teardown(ARGS("pwm_end.script", "pwm.script", "omega.script", "omega_end.script",
                          "bad.script", "noise.params", "alt.params", "slow.params", "stiff.params",
                          "end_frac.script", "far.script"));
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: test_cli_rigid PATH_TO_QUADSIM\n");
        return 2;
    }
    quadsim = argv[1];
    csv_want_header = csv_header;
    QS_CHECK(access(quadsim, X_OK) == 0);
    if (!setup()) {
        QS_FAIL("setup of the scratch directory");
        return qs_test_finish("test_cli_rigid");
    }
    probe_scalar();
    test_format();
    test_free_fall();
    test_ground_rest();
    test_ic();
    test_scenarios();
    test_scripts();
    test_script_lengths();
    test_conflicts();
    test_noise();
    test_effects();
    test_hold();
    test_frames();
    test_default_vehicle();
    teardown();
    return qs_test_finish("test_cli_rigid");
}
