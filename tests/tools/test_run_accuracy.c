/*
 * `quadsim run --model paper` against an independent high-accuracy integration of the
 * paper-notes equations: written out again here from the notes (no project code), in long
 * double with libm's sinl/cosl, by RK4 at a 50x finer step (truncation error ~ 6e6 times
 * smaller). The done-when bound: dt = 1e-3, 2 s, rates and unequal rotor speeds, < 2e-6 m.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "qs/scalar.h"
#include "qs_test.h"

typedef long double ld;

static const ld M = 1.0137L, IX = 0.034L, IY = 0.035L, IZ = 3.086L, L = 0.209275L,
                B = 3.788e-6L, D = 9.09e-8L, JR = 1.62e-4L, G = 9.80665L;
static const ld OM[4] = { 830.0L, 790.0L, 815.0L, 800.0L };

static void f(const ld x[12], ld dx[12])
{
    const ld w1 = OM[0] * OM[0], w2 = OM[1] * OM[1], w3 = OM[2] * OM[2], w4 = OM[3] * OM[3];
    const ld u1 = B * (w1 + w2 + w3 + w4), u2 = L * B * (w1 + w2 - w3 - w4),
             u3 = L * B * (-w1 + w2 + w3 - w4), u4 = D * (-w1 + w2 - w3 + w4);
    const ld w = OM[0] - OM[1] + OM[2] - OM[3];
    const ld phi = x[6], dphi = x[7], th = x[8], dth = x[9], dpsi = x[11];
    dx[0] = x[1];
    dx[1] = u1 * sinl(phi) * sinl(th) / M;
    dx[2] = x[3];
    dx[3] = u1 * cosl(phi) * sinl(th) / M;
    dx[4] = x[5];
    dx[5] = u1 * cosl(th) / M - G;
    dx[6] = dphi;
    dx[7] = u2 / IX + (IY - IZ) / IX * dth * dpsi - JR / IX * dth * w;
    dx[8] = dth;
    dx[9] = u3 / IY + (IZ - IX) / IY * dphi * dpsi + JR / IY * dphi * w;
    dx[10] = dpsi;
    dx[11] = u4 / IZ + (IX - IY) / IZ * dphi * dth;
}

static void reference(ld h, long n, ld x[12])
{
    ld k1[12], k2[12], k3[12], k4[12], t[12];
    for (long s = 0; s < n; s++) {
        f(x, k1);
        for (int i = 0; i < 12; i++) t[i] = x[i] + h / 2 * k1[i];
        f(t, k2);
        for (int i = 0; i < 12; i++) t[i] = x[i] + h / 2 * k2[i];
        f(t, k3);
        for (int i = 0; i < 12; i++) t[i] = x[i] + h * k3[i];
        f(t, k4);
        for (int i = 0; i < 12; i++) x[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    }
}

static void initial(ld x[12])
{
    memset(x, 0, 12 * sizeof x[0]);
    x[6] = 0.3L;  /* phi */
    x[7] = 0.5L;  /* dphi */
    x[8] = -0.2L; /* theta */
    x[9] = 0.4L;  /* dtheta */
    x[11] = 0.1L; /* dpsi */
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: test_run_accuracy PATH_TO_QUADSIM\n");
        return 2;
    }
#if QS_SCALAR_FLOAT
    printf("test_run_accuracy: float build, the 2e-6 m bound is for double: skipped\n");
    return QS_TEST_SKIP;
#endif
    char cmd[4096];
    snprintf(cmd, sizeof cmd,
             "'%s' run --model paper --dt 0.001 --duration 2 --every 2000 "
             "--ic phi=0.3,dphi=0.5,theta=-0.2,dtheta=0.4,dpsi=0.1 --omega 830,790,815,800",
             argv[1]);
    FILE *p = popen(cmd, "r");
    QS_CHECK(p != NULL);
    if (p == NULL)
        return qs_test_finish("test_run_accuracy");
    char line[4096], last[4096] = "";
    int rows = 0;
    while (fgets(line, sizeof line, p) != NULL) {
        strcpy(last, line);
        rows++;
    }
    QS_CHECK_INT(pclose(p), 0);
    QS_CHECK_INT(rows, 3); /* header, t = 0, t = 2 */
    double v[17];
    char *s = last;
    for (int i = 0; i < 17; i++) {
        v[i] = strtod(s, &s);
        if (*s == ',')
            s++;
    }
    QS_CHECK_NEAR(v[0], 2.0, 1e-12);

    ld fine[12], coarse[12];
    initial(fine);
    initial(coarse);
    reference(2e-5L, 100000, fine);
    reference(4e-5L, 50000, coarse);
    double self_err = 0, pos_err = 0, ang_err = 0;
    for (int i = 0; i < 12; i++)
        self_err = fmax(self_err, (double)fabsl(fine[i] - coarse[i]));
    for (int i = 0; i < 6; i += 2)
        pos_err = fmax(pos_err, fabs(v[1 + i] - (double)fine[i]));
    for (int i = 6; i < 12; i++)
        ang_err = fmax(ang_err, fabs(v[1 + i] - (double)fine[i]));
    printf("quadsim run vs reference after 2 s: position %.3e m, angles/rates %.3e "
           "(reference self-check %.1e)\n", pos_err, ang_err, self_err);
    QS_CHECK(self_err < 1e-10);
    QS_CHECK(pos_err < 2e-6);
    QS_CHECK(ang_err < 2e-6);
    /* And the motion is not trivial: the vehicle moved. */
    QS_CHECK(fabs(v[5]) > 0.1 || fabs(v[3]) > 0.1);
    return qs_test_finish("test_run_accuracy");
}
