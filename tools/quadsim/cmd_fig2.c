/*
 * quadsim fig2: the seed paper's Figure-2 cases (one perturbation about hover at a time)
 * on the nonlinear paper model, each checked against its closed-form solution.
 *
 * At the exact hover speed U1 = M g (to rounding), w = 0 and U2..U4 = 0, so every case has
 * a closed form (a = U1/M, omega = 0.1 rad/s for the rate cases):
 *   a  phi = 0.1            phi stays 0.1, every other state stays 0
 *   b  theta = 0.1          y = a sin(0.1) t^2/2,  z = (a cos(0.1) - g) t^2/2
 *   c  psi = 0.1            psi stays 0.1
 *   d  dphi = 0.1           phi = 0.1 t
 *   e  dtheta = 0.1         theta = 0.1 t, y = a (0.1 t - sin(0.1 t)) / 0.1^2  (~ t^3)
 *   f  dpsi = 0.1           psi = 0.1 t
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"

static const char help[] =
    "usage: quadsim fig2 [--duration S] [--dt S]\n"
    "\n"
    "Run the six Figure-2 cases of the seed paper (phi, theta, psi = 0.1 rad; dphi, dtheta,\n"
    "dpsi = 0.1 rad/s, about exact hover) on the nonlinear paper model (paper-table1) and\n"
    "print, per case, the paper's claim, what the model shows at t = duration (default 2 s),\n"
    "the closed-form value and the verdict.\n";

#define CMD "fig2"

typedef struct fig2_case {
    const char *name, *perturbation, *claim;
    int state;     /* perturbed state */
    int shown;     /* state compared with the closed form */
    const char *shown_name;
    const char *verdict; /* what the closed form says of the claim */
} fig2_case;

static const fig2_case cases[] = {
    { "a", "phi = 0.1 rad", "amplitude constant", QS_PAPER_PHI, QS_PAPER_PHI, "phi",
      "holds: phi stays 0.1, nothing else moves" },
    { "b", "theta = 0.1 rad", "grows to very high values quickly", QS_PAPER_THETA, QS_PAPER_Y,
      "y", "theta stays 0.1; y drifts as t^2 (polynomial, not exponential)" },
    { "c", "psi = 0.1 rad", "stays", QS_PAPER_PSI, QS_PAPER_PSI, "psi", "holds: psi stays 0.1" },
    { "d", "dphi = 0.1 rad/s", "grows", QS_PAPER_DPHI, QS_PAPER_PHI, "phi",
      "phi grows linearly, 0.1 t" },
    { "e", "dtheta = 0.1 rad/s", "destabilizes", QS_PAPER_DTHETA, QS_PAPER_Y, "y",
      "theta = 0.1 t; y grows as t^3" },
    { "f", "dpsi = 0.1 rad/s", "grows quickly", QS_PAPER_DPSI, QS_PAPER_PSI, "psi",
      "psi grows linearly, 0.1 t (not quickly)" },
};

static double closed_form(const fig2_case *c, double a, double t)
{
    const double w = 0.1;
    switch (c->name[0]) {
    case 'a': return 0.1;
    case 'b': return a * sin(0.1) * t * t / 2;
    case 'c': return 0.1;
    case 'd': return 0.1 * t;
    case 'e': return a * (w * t - sin(w * t)) / (w * w);
    default: return 0.1 * t;
    }
}

int cmd_fig2(int argc, char **argv)
{
    double duration = 2.0, dt = 0.001;
    const char *duration_s = NULL, *dt_s = NULL;
    bool done;
    const cli_option opts[] = { { "--duration", &duration_s, NULL }, { "--dt", &dt_s, NULL } };
    int rc = cli_parse_options(CMD, argc, argv, opts, 2, help, &done);
    if (rc != 0 || done)
        return rc;
    if (duration_s != NULL && (cli_parse_double(duration_s, &duration) != 0 || !(duration > 0)))
        return cli_fail(CMD, "--duration: '%s' is not a finite number > 0", duration_s);
    if (dt_s != NULL && (cli_parse_double(dt_s, &dt) != 0 || !(dt > 0)))
        return cli_fail(CMD, "--dt: '%s' is not a finite number > 0", dt_s);
    uint64_t n;
    rc = cli_whole_steps(CMD, duration, dt, &n);
    if (rc != 0)
        return rc;

    qs_params p;
    qs_params_preset("paper-table1", &p);
    qs_frame f;
    qs_frame_preset(QS_FRAME_PAPER, &p, &f);
    const qs_scalar hover = qs_params_hover_omega_rad_s(&p);
    const qs_scalar cmd[4] = { hover, hover, hover, hover };
    /* a = U1/M as the model computes it, so the closed form sees the same thrust. */
    const double a = 4.0 * (double)p.thrust_coeff_n_s2 * (double)hover * (double)hover /
                     (double)p.mass_kg;

    printf("Figure 2 of the seed paper, nonlinear paper model, paper-table1, exact hover\n");
    printf("Omega = %.6f rad/s, dt = %g s, values at t = %g s\n\n", (double)hover, dt, duration);
    printf("%-4s %-19s %-34s %-12s %-12s %-9s %s\n", "case", "perturbation", "paper says",
           "model", "closed form", "rel.err", "verdict");
    static qs_vehicle v;
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        qs_vehicle_init(&v, QS_MODEL_PAPER, &p, &f, (qs_scalar)dt);
        for (int k = 0; k < 4; k++)
            v.x[QS_PAPER_OMEGA1 + k] = hover;
        v.x[cases[c].state] = QS_K(0.1);
        for (uint64_t s = 0; s < n; s++)
            qs_vehicle_step(&v, cmd);
        const double got = (double)v.x[cases[c].shown];
        const double want = closed_form(&cases[c], a, duration);
        char model[32];
        snprintf(model, sizeof model, "%s=%.6g", cases[c].shown_name, got);
        printf("%-4s %-19s %-34s %-12s %-12.6g %-9.1e %s\n", cases[c].name, cases[c].perturbation,
               cases[c].claim, model, want, fabs(got - want) / fabs(want), cases[c].verdict);
    }
    printf("\nEvery eigenvalue of the hover linearisation is 0: the free response grows\n"
           "polynomially (t, t^2, t^3), not exponentially as the paper's prose says.\n");
    fflush(stdout);
    return ferror(stdout) ? cli_fail_runtime(CMD, "write error on standard output") : CLI_EXIT_OK;
}
