/*
 * quadsim run against the hardening issue's findings, end to end (each case failed before
 * the fix): parameter sets inside no physical envelope, stiff terms without a step-size
 * check, the default preset's Euler coupling, value lists cut at 127 characters, script
 * rotor speeds above omega_max, raw bytes echoed in messages, CR-only and BOM files,
 * --ic beyond the envelope, --scenario list with --out; then what the fixes add: the
 * divergence guard's exit status 3 with the CSV ending at the last good step, and fault
 * injection (script fault lines, --faults, the faults column, the notes).
 *
 * The findings were on paper-table1; the rigid model's default is x500 now, so the rigid
 * cases computed for paper-table1 name it with --preset.
 */
#include "cli_harness.h"

static const char paper_header[] =
    "t_s,x_m,vx_m_s,y_m,vy_m_s,z_m,vz_m_s,phi_rad,dphi_rad_s,theta_rad,dtheta_rad_s,psi_rad,"
    "dpsi_rad_s,omega1_rad_s,omega2_rad_s,omega3_rad_s,omega4_rad_s\n";
static const char rigid_header[] =
    "t_s,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,qw,qx,qy,qz,phi_rad,theta_rad,psi_rad,p_rad_s,q_rad_s,"
    "r_rad_s,omega1_rad_s,omega2_rad_s,omega3_rad_s,omega4_rad_s,acc_x_m_s2,acc_y_m_s2,"
    "acc_z_m_s2,gyro_x_rad_s,gyro_y_rad_s,gyro_z_rad_s,baro_pa,mag_x_t,mag_y_t,mag_z_t,"
    "gps_x_m,gps_y_m,gps_z_m,gps_vx_m_s,gps_vy_m_s,gps_vz_m_s,wind_x_m_s,wind_y_m_s,wind_z_m_s,"
    "battery_v,battery_a\n";
enum { P_T = 0, P_DPHI = 8, P_OMEGA1 = 13 };
enum { R_VZ = 6, R_P = 14, R_OMEGA1 = 17, R_ACC_X = 21, R_GYRO_Z = 26,
       R_FAULTS = 42 /* after battery_a, the last of the rigid header */ };

static char p_file[400], p_file2[400];
static const char O0[] = "0,0,0,0";

/* Write text to p_file; return p_file. */
static const char *file_with(const char *text)
{
    QS_CHECK(write_str(p_file, text));
    return p_file;
}

/* "P:1:" for p_file. */
static const char *line1(void)
{
    static char s[420];
    snprintf(s, sizeof s, "%s:1:", p_file);
    return s;
}

/* Finding 1: parameter sets that validation accepted and that went non-finite. */
static void test_envelope(void)
{
    static const struct {
        const char *text, *key;
    } cases[] = {
        { "mass_kg = 1e-320\n", "mass_kg" },
        { "ixx_kg_m2 = 1e-320\n", "ixx_kg_m2" },
        { "gravity_m_s2 = 1e308\n", "gravity_m_s2" },
        { "omega_max_rad_s = 1e200\n", "omega_max_rad_s" },
        { "izz_kg_m2 = 1e300\n", "izz_kg_m2" },
        { "rotor_inertia_kg_m2 = 2\n", "rotor_inertia_kg_m2" },
        { "thrust_coeff_n_s2 = 113\n", "thrust_coeff_n_s2" },
        { "arm_m = 116\n", "arm_m" },
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        file_with(cases[c].text);
        RUN_ERR(ARGS("--params", p_file, "--omega", O0), line1(), cases[c].key);
        RUN_ERR(ARGS("--model", "rigid", "--params", p_file, "--omega", O0, "--dt", "1e-4"),
                cases[c].key);
    }
    /* The range is named (double: a float build reads 1e-320 as 0, "must be > 0"). */
    if (!scalar_float) {
        file_with("mass_kg = 1e-320\n");
        RUN_ERR(ARGS("--params", p_file, "--omega", O0),
                "mass_kg = 1e-320 is outside its envelope [0.005, 200]");
    }
    file_with("arm_m = 116\n");
    RUN_ERR(ARGS("--params", p_file, "--omega", O0), "arm_m = 116 is outside its envelope [0.005, 5]");
    /* Two keys: the second line's value is the one outside. */
    file_with("ixx_kg_m2 = 1e-10\nizz_kg_m2 = 1e3\n");
    RUN_ERR(ARGS("--params", p_file, "--omega", O0), ":1:", "ixx_kg_m2 = 1e-10", "[1e-07, 100]");
    /* Cross-field: the yaw inertia holds the rotors; thrust-to-weight at most 100. */
    file_with("izz_kg_m2 = 0.06\nrotor_inertia_kg_m2 = 0.02\n");
    RUN_ERR(ARGS("--params", p_file, "--omega", O0), ":2:", "rotor_inertia_kg_m2",
            "more than a quarter of izz_kg_m2");
    file_with("thrust_coeff_n_s2 = 0.01\n");
    RUN_ERR(ARGS("--params", p_file, "--omega", O0), line1(), "thrust-to-weight ratio of 5.28e+03");
    /* params refuses them the same way. */
    file_with("arm_m = 116\n");
    ERR(ARGS("params", "--params", p_file), line1(), "arm_m");
}

/* Finding 2: drag and damping stiff enough to blow RK4 up at 1 ms (on paper-table1). */
static void test_stiff_terms(void)
{
    file_with("damp_rot_x_n_m_s = 200\n");
    RUN_ERR(ARGS("--model", "rigid", "--preset", "paper-table1", "--no-ground", "--params", p_file,
                 "--ic", "p=0.1", "--omega", O0),
            "--dt 0.001 is too large for the rotational damping",
            "the largest --dt every term takes is 0.000472 s");
    /* At 0.1 ms it runs, finite, and p decays to 0.1 exp(-200/0.034 t): below 1e-5 by 2 ms. */
    csv_want_header = rigid_header;
    csv c = run_csv(ARGS("run", "--model", "rigid", "--preset", "paper-table1", "--no-ground",
                         "--params", p_file, "--ic", "p=0.1", "--omega", O0, "--dt", "1e-4",
                         "--duration", "0.002"));
    QS_CHECK_INT(c.rows, 21);
    if (c.rows == 21) {
        QS_CHECK(at(&c, 20, R_P) > 0 && at(&c, 20, R_P) < 1e-5);
        for (size_t i = 1; i < c.rows; i++)
            QS_CHECK(at(&c, i, R_P) < at(&c, i - 1, R_P));
    }
    csv_free(&c);

    file_with("drag_lin_z_n_s_m = 5000\n");
    RUN_ERR(ARGS("--model", "rigid", "--preset", "paper-table1", "--params", p_file, "--omega", O0),
            "too large for the drag (drag_lin_*", "the largest --dt every term takes is 0.000563 s");
    /* At 0.1 ms, in free flight from rest, vz settles at the terminal speed -M g / c. */
    c = run_csv(ARGS("run", "--model", "rigid", "--preset", "paper-table1", "--no-ground",
                     "--params", p_file, "--omega", O0, "--dt", "1e-4", "--duration", "0.1",
                     "--every", "1000"));
    QS_CHECK(c.rows >= 2);
    if (c.rows >= 2)
        QS_CHECK_NEAR(at(&c, c.rows - 1, R_VZ), -1.0137 * 9.80665 / 5000.0, 1e-9);
    csv_free(&c);
}

/* Finding 3: the default preset at the default step. */
static void test_default_preset(void)
{
    RUN_ERR(ARGS("--ic", "dpsi=40,dphi=0.01", "--omega", O0, "--duration", "10"),
            "--ic: the body rate (dpsi = 40 rad/s) is beyond rate_max_rad_s 25");
    RUN_ERR(ARGS("--model", "rigid", "--preset", "paper-table1", "--no-ground", "--ic",
                 "r=40,p=0.01", "--omega", O0),
            "(r = 40 rad/s) is beyond rate_max_rad_s 25");
    RUN_ERR(ARGS("--model", "rigid", "--preset", "paper-table1", "--no-ground", "--ic",
                 "r=5,p=0.01", "--omega", O0, "--dt", "0.01"),
            "--dt 0.01 is too large for the Euler coupling at rate_max_rad_s 25");
    /* The rigid model's default, x500, holds a flight stack's 2000 deg/s = 34.9 rad/s. */
    RUN_ERR(ARGS("--model", "rigid", "--no-ground", "--ic", "r=40,p=0.01", "--omega", O0),
            "(r = 40 rad/s) is beyond rate_max_rad_s 34.9");
    /* run says what params says about paper-table1, and nothing about a valid set. */
    result r = run_q(ARGS("run", "--omega", O0, "--duration", "0.01"));
    QS_CHECK_INT(r.status, 0);
    QS_CHECK_STREQ(r.err, paper_warning);
    result_free(&r);
    r = run_q(ARGS("run", "--model", "rigid", "--omega", O0, "--duration", "0.01"));
    QS_CHECK_INT(r.status, 0);
    QS_CHECK_INT(r.err_len, 0); /* x500 */
    result_free(&r);
    file_with("izz_kg_m2 = 0.06\n");
    r = run_q(ARGS("run", "--params", p_file, "--omega", O0, "--duration", "0.01"));
    QS_CHECK_INT(r.status, 0);
    QS_CHECK_INT(r.err_len, 0);
    result_free(&r);
    /* Within the envelope, 24 rad/s of yaw runs and stays finite for 2 s. */
    csv_want_header = paper_header;
    csv c = run_csv(ARGS("run", "--ic", "dpsi=24,dphi=0.01", "--omega", O0, "--duration", "2",
                         "--every", "100"));
    QS_CHECK_INT(c.rows, 21);
    csv_free(&c);
}

/* The guard: a yaw spin-up beyond the envelope until RK4 loses the Euler coupling. */
static void test_divergence(void)
{
    file_with("drag_coeff_n_m_s2 = 9.09e-6\n");
    /* Rotor 1 a little faster than rotor 3: a small roll torque keeps the roll-pitch mode
       excited (a free perturbation is damped by RK4 below its limit, in float to 0). */
    const char *const args[] = { "run", "--params", p_file, "--omega", "50,1145,0,1145",
                                 "--duration", "10", "--every", "100", NULL };
    result r = run_q(args);
    QS_CHECK_INT(r.status, 3);
    /* Three lines: the inertia warning, the rate envelope, the divergence. */
    QS_CHECK_INT(count_char(r.err, r.err_len, '\n'), 3);
    QS_CHECK(strncmp(r.err, paper_warning, sizeof paper_warning - 1) == 0);
    QS_CHECK(strstr(r.err, "quadsim run: warning: the body rate reached 25") != NULL);
    const char *d = strstr(r.err, "quadsim run: the state diverged at step ");
    QS_CHECK(d != NULL);
    unsigned long long step = 0;
    if (d != NULL) {
        step = strtoull(d + strlen("quadsim run: the state diverged at step "), NULL, 10);
        QS_CHECK(strstr(d, "dphi = ") != NULL || strstr(d, "dtheta = ") != NULL);
        QS_CHECK(strstr(d, "the output ends at the last good step") != NULL);
    }
    /* The yaw rate reaches 25 rad/s at 3.24 s (7.72 rad/s^2); the coupling then grows until
       RK4 cannot follow it: some time after that, before the 10 s. */
    QS_CHECK(step > 3300 && step < 10000);
    csv_want_header = paper_header;
    csv c = csv_parse(r.out, r.out_len);
    QS_CHECK(c.header_ok && c.well_formed); /* every value finite */
    /* Rows every 100 steps, then the last good step (unless it was one of them). */
    const size_t want = (size_t)((step - 1) / 100) + 1 + ((step - 1) % 100 != 0);
    QS_CHECK_INT(c.rows, want);
    if (c.rows == want && step > 0)
        QS_CHECK_NEAR(at(&c, c.rows - 1, P_T), (double)(step - 1) * 0.001, 1e-9);
    csv_free(&c);
    /* --out: the file is there, the same bytes; the same exit status. */
    (void)unlink(p_target);
    const char *const argo[] = { "run", "--params", p_file, "--omega", "50,1145,0,1145",
                                 "--duration", "10", "--every", "100", "--out", p_target, NULL };
    result o = run_q(argo);
    QS_CHECK_INT(o.status, 3);
    size_t len;
    char *text = read_all(p_target, &len);
    QS_CHECK(text != NULL && len == r.out_len && memcmp(text, r.out, len) == 0);
    free(text);
    QS_CHECK_INT(leftover_tmp_files(), 0);
    (void)unlink(p_target);
    result_free(&o);
    result_free(&r);
}

/* Finding 5: items of --omega, --cmd and lin --omega were cut at 127 characters. */
static void test_long_items(void)
{
    char garbage[300], number[300], list[700];
    snprintf(garbage, sizeof garbage, "800.");
    for (int i = 0; i < 123; i++)
        strcat(garbage, "0");
    strcpy(number, garbage);
    strcat(garbage, "GARBAGE");
    strcat(number, "1");
    snprintf(list, sizeof list, "%s,800,800,800", garbage);
    RUN_ERR(ARGS("--omega", list), "--omega", "is not a finite number");
    RUN_ERR(ARGS("--esc", "pwm", "--cmd", list), "--cmd", "is not a finite number");
    ERR(ARGS("lin", "--omega", list), "--omega", "is not a finite number");
    /* A long item that is a number is one. */
    snprintf(list, sizeof list, "%s,800,800,800", number);
    csv_want_header = paper_header;
    csv c = run_csv(ARGS("run", "--omega", list, "--duration", "0.001"));
    QS_CHECK_INT(c.rows, 2);
    if (c.rows == 2)
        QS_CHECK(at(&c, 0, P_OMEGA1) == 800.0);
    csv_free(&c);
}

/* Finding 8: one rule for rotor speeds, --omega and script omega lines alike. */
static void test_script_omega_max(void)
{
    file_with("0 omega 1e6 1e6 1e6 1e6\n");
    RUN_ERR(ARGS("--script", p_file), line1(), "motor 1 rotor speed 1e6 is above omega_max_rad_s 1145");
    file_with("0 omega 1145 0 0 0\n0.1 omega 0 1145.5 0 0\n");
    RUN_ERR(ARGS("--script", p_file), ":2:", "motor 2 rotor speed 1145.5 is above omega_max_rad_s");
    RUN_ERR(ARGS("--omega", "0,1145.5,0,0"), "--omega", "above omega_max_rad_s 1145");
}

/* Finding 11: what messages echo, and files from other systems. */
static void test_bytes(void)
{
    /* CR-only line ends: three lines, the error on line 3, no CR in the message. */
    file_with("mass_kg = 1.2\rizz_kg_m2 = 0.06\rbogus = 1\r");
    result r = run_q(ARGS("params", "--params", p_file));
    QS_CHECK_INT(r.status, 2);
    QS_CHECK(strchr(r.err, '\r') == NULL);
    QS_CHECK(strstr(r.err, ":3: unknown key 'bogus'") != NULL);
    result_free(&r);
    file_with("mass_kg = 1.2\rizz_kg_m2 = 0.06\r");
    r = run_q(ARGS("params", "--params", p_file));
    QS_CHECK_INT(r.status, 0);
    QS_CHECK(strstr(r.out, "mass_kg                  = 1.2 ") != NULL);
    QS_CHECK(strstr(r.out, "izz_kg_m2                = 0.06 ") != NULL);
    result_free(&r);
    /* A UTF-8 byte-order mark starts the file: skipped. Elsewhere it is shown. */
    file_with("\xEF\xBB\xBFmass_kg = 1.2\n");
    r = run_q(ARGS("params", "--params", p_file));
    QS_CHECK_INT(r.status, 0);
    QS_CHECK(strstr(r.out, "mass_kg                  = 1.2 ") != NULL);
    result_free(&r);
    file_with("\xEF\xBB\xBF\xEF\xBB\xBFmass_kg = 1.2\n");
    ERR(ARGS("params", "--params", p_file), "unknown key '\\u{FEFF}mass_kg'");
    /* Bytes that are not UTF-8, control bytes, direction overrides: escaped. */
    file_with("ma\xFFss = 1\n");
    ERR(ARGS("params", "--params", p_file), "unknown key 'ma\\xFFss'");
    ERR(ARGS("run", "--model", "ri\tgid\x1b[31m"), "unknown model 'ri\\tgid\\x1B[31m'");
    ERR(ARGS("run", "--model", "a\xE2\x80\xAE" "b"), "unknown model 'a\\u{202E}b'");
    ERR(ARGS("run", "--model", "Z\xC3\xBCrich"), "unknown model 'Z\xC3\xBCrich'"); /* UTF-8 stays */
    /* --ic beyond any envelope. */
    RUN_ERR(ARGS("--ic", "dphi=1e300", "--omega", O0), "--ic", "dphi");
    RUN_ERR(ARGS("--ic", "x=2e5", "--omega", O0), "--ic: x = 200000 m is outside the envelope");
    RUN_ERR(ARGS("--ic", "vz=-400", "--omega", O0), "--ic: vz = -400 m/s");
    RUN_ERR(ARGS("--ic", "omega1=2000", "--esc", "pwm", "--cmd", "1000,1000,1000,1000"),
            "--ic: omega1 = 2000", "omega_max_rad_s 1145");
    /* The fuzzer's start on paper-table1: deep in the ground (and tilted into it: with z
       given, gear_y sin(0.3) = 0.0618 m; without, the vehicle is put on its gear). The limit
       is M g / k = 1.0137 g / 5000 = 0.00199 m. */
    RUN_ERR(
        ARGS("--model", "rigid", "--preset", "paper-table1", "--ic", "z=-34645.67", "--omega", O0),
        "--ic: the landing gear starts 3.46e+04 m deep in the ground", "at most 0.00199 m deep",
        "--no-ground");
    RUN_ERR(
        ARGS("--model", "rigid", "--preset", "paper-table1", "--ic", "phi=0.3,z=0", "--omega", O0),
        "0.0618 m deep");
    /* x500: the skids 0.2288691 m below the centre of mass, so z = -1 puts them 1.23 m deep;
       its derived stiffness sinks a quarter of the weight 0.5 mm, so M g / k = 0.002 m. */
    RUN_ERR(ARGS("--model", "rigid", "--ic", "z=-1", "--omega", O0),
            "--ic: the landing gear starts 1.23 m deep in the ground", "at most 0.002 m deep");
    /* --scenario list takes nothing else (it used to ignore --out). */
    (void)unlink(p_target);
    ERR(ARGS("run", "--scenario", "list", "--out", p_target), "--scenario list",
        "takes no other option");
    struct stat st;
    QS_CHECK(stat(p_target, &st) != 0);
    ERR(ARGS("run", "--scenario", "list", "--model", "rigid"), "--scenario list");
    r = run_q(ARGS("run", "--scenario", "list"));
    QS_CHECK_INT(r.status, 0);
    QS_CHECK(strstr(r.out, "takeoff-hover-land") != NULL);
    result_free(&r);
}

/* Fault injection in a script and in a scenario. */
static void test_faults(void)
{
    file_with("0 omega 800 800 800 800\n"
              "0.010 fault motor1 stop\n"
              "0.010 fault motor2 nan\n"
              "0.020 fault motor1 clear\n"
              "0.030 end\n");
    result r = run_q(ARGS("run", "--script", p_file, "--ic",
                          "omega1=800,omega2=800,omega3=800,omega4=800"));
    QS_CHECK_INT(r.status, 0);
    static char hdr[600];
    snprintf(hdr, sizeof hdr, "%.*s,faults\n", (int)(sizeof paper_header - 2), paper_header);
    csv_want_header = hdr;
    csv c = csv_parse(r.out, r.out_len);
    QS_CHECK(c.header_ok && c.well_formed);
    QS_CHECK_INT(c.rows, 31);
    if (c.rows == 31) {
        const size_t fc = 17;
        QS_CHECK(at(&c, 9, fc) == 0 && at(&c, 10, fc) == (1 | 1 << 13));
        QS_CHECK(at(&c, 20, fc) == 1 << 13 && at(&c, 30, fc) == 1 << 13);
        /* Motor 1 spins down from the 10 ms row on (tau_down 25 ms), back up after 20 ms;
           motor 2's NaN commands are taken as 0: it spins down too, and stays down. */
        QS_CHECK(at(&c, 10, P_OMEGA1) == 800.0 && at(&c, 11, P_OMEGA1) < 800.0);
        QS_CHECK(at(&c, 20, P_OMEGA1) < at(&c, 19, P_OMEGA1));
        QS_CHECK(at(&c, 21, P_OMEGA1) > at(&c, 20, P_OMEGA1));
        QS_CHECK(at(&c, 30, P_OMEGA1 + 1) < at(&c, 20, P_OMEGA1 + 1));
        QS_CHECK(at(&c, 30, P_OMEGA1 + 2) == 800.0);
    }
    csv_free(&c);
    QS_CHECK(strstr(r.err, "quadsim run: note: fault at t = 0.01 s: motor1 stop\n") != NULL);
    QS_CHECK(strstr(r.err, "quadsim run: note: fault at t = 0.01 s: motor2 nan\n") != NULL);
    QS_CHECK(strstr(r.err, "quadsim run: note: fault at t = 0.02 s: motor1 clear\n") != NULL);
    QS_CHECK(strstr(r.err, "quadsim run: note: 20 rotor commands were NaN or negative") != NULL);
    result_free(&r);

    /* A scenario with --faults: the gyro's z axis stuck, the accelerometer's x saturated. */
    QS_CHECK(write_str(p_file2, "# IMU faults\n4.0 fault gyro_z stuck 0.25\n"
                                "4.0 fault accel_z saturate 5\n"));
    r = run_q(ARGS("run", "--scenario", "takeoff-hover-land", "--faults", p_file2, "--every",
                   "1000"));
    QS_CHECK_INT(r.status, 0);
    snprintf(hdr, sizeof hdr, "%.*s,faults\n", (int)(sizeof rigid_header - 2), rigid_header);
    c = csv_parse(r.out, r.out_len);
    QS_CHECK(c.header_ok && c.well_formed);
    QS_CHECK_INT(c.rows, 13);
    if (c.rows == 13) {
        QS_CHECK(at(&c, 3, R_GYRO_Z) != 0.25 && at(&c, 3, R_FAULTS) == 0);
        QS_CHECK(at(&c, 4, R_GYRO_Z) == 0.25 && at(&c, 12, R_GYRO_Z) == 0.25);
        QS_CHECK(at(&c, 4, R_FAULTS) == (double)(1u << 22 | 1u << 31));
        QS_CHECK(at(&c, 5, R_ACC_X + 2) == 5.0); /* hovering: 9.8 m/s^2 clipped to 5 */
    }
    csv_free(&c);
    result_free(&r);

    /* What does not fit the run is refused before it starts. */
    QS_CHECK(write_str(p_file2, "1 fault esc1 signal-loss\n"));
    RUN_ERR(ARGS("--omega", O0, "--faults", p_file2), "fault at 1 s: esc1 faults need an ESC drive");
    QS_CHECK(write_str(p_file2, "1 fault gyro_x stuck\n"));
    RUN_ERR(ARGS("--omega", O0, "--faults", p_file2), "IMU faults need --model rigid");
    QS_CHECK(write_str(p_file2, "1 fault motor5 stop\n"));
    RUN_ERR(ARGS("--omega", O0, "--faults", p_file2), ":1:", "unknown fault target 'motor5'");
    QS_CHECK(write_str(p_file2, "1 pwm 1000 1000 1000 1000\n"));
    RUN_ERR(ARGS("--omega", O0, "--faults", p_file2), ":1:", "a fault file holds only");
    file_with("0 omega 0 0 0 0\n1 fault esc2 signal-loss\n");
    RUN_ERR(ARGS("--script", p_file), ":2: esc faults need an ESC script");
}

/* fig2 checks its step for its own cases (rates 0.1 rad/s), lin takes no step at all. */
static void test_fig2_and_lin(void)
{
    result r = run_q(ARGS("fig2", "--dt", "0.002", "--duration", "0.2"));
    QS_CHECK_INT(r.status, 0);
    QS_CHECK(strstr(r.out, "dt = 0.002 s") != NULL);
    result_free(&r);
    ERR(ARGS("fig2", "--dt", "0.04", "--duration", "4"), "too large for the motor lag",
        "the largest --dt every term takes is 0.0248 s");
    file_with("damp_rot_x_n_m_s = 200\n");
    r = run_q(ARGS("lin", "--model", "rigid", "--params", p_file));
    QS_CHECK_INT(r.status, 0);
    QS_CHECK(strstr(r.out, "stability:") != NULL);
    result_free(&r);
}

static bool setup(void)
{
    if (!scratch_setup("cli_hard_XXXXXX"))
        return false;
    snprintf(p_file, sizeof p_file, "%s/input.txt", scratch);
    snprintf(p_file2, sizeof p_file2, "%s/faults.txt", scratch);
    return true;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: test_cli_hardening PATH_TO_QUADSIM\n");
        return 2;
    }
    quadsim = argv[1];
    csv_want_header = paper_header;
    QS_CHECK(access(quadsim, X_OK) == 0);
    if (!setup()) {
        QS_FAIL("setup of the scratch directory");
        return qs_test_finish("test_cli_hardening");
    }
    probe_scalar();
    test_envelope();
    test_stiff_terms();
    test_default_preset();
    test_divergence();
    test_long_items();
    test_script_omega_max();
    test_bytes();
    test_faults();
    test_fig2_and_lin();
    scratch_teardown(ARGS("input.txt", "faults.txt"));
    return qs_test_finish("test_cli_hardening");
}
