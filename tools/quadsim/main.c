/* quadsim: the command-line face of the flight model. */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "qs/config.h"
#include "qs/scalar.h"

static const char usage[] =
    "usage: quadsim COMMAND [OPTIONS]\n"
    "\n"
    "Quadrotor flight model: the seed paper's Newton-Euler model, RK4, ESC/motor HAL.\n"
    "\n"
    "commands:\n"
    "  run      simulate and write the state as CSV\n"
    "  hil      fly a flight stack's SITL against the model (Betaflight), in real time\n"
    "  params   print a parameter set in the file format, with derived figures\n"
    "  lin      linearise about an operating point: A, B, eigenvalues, stability\n"
    "  fig2     the paper's Figure-2 perturbation cases on the nonlinear model\n"
    "  bench    nanoseconds per RK4 step (median of repeats)\n"
    "\n"
    "  quadsim COMMAND --help   options of a command\n"
    "  quadsim --version        version and scalar type\n";

/* The exit status once the usage or version is printed: a write error on standard output
   (a full disk, /dev/full) is a run-time failure, as with the commands' output. */
static int stdout_status(void)
{
    fflush(stdout);
    return ferror(stdout) ? cli_fail_runtime(NULL, "write error on standard output") : CLI_EXIT_OK;
}

int main(int argc, char **argv)
{
    /* One line, as for every usage error; the usage itself is --help's, on stdout. */
    if (argc < 2)
        return cli_fail(NULL, "missing command (try quadsim --help)");
    const char *cmd = argv[1];
    if (cli_is_help(cmd)) {
        fputs(usage, stdout);
        return stdout_status();
    }
    if (strcmp(cmd, "--version") == 0) {
        printf("quadsim %s (scalar %s)\n", QS_VERSION_STRING, QS_SCALAR_NAME);
        return stdout_status();
    }
    if (strcmp(cmd, "run") == 0)
        return cmd_run(argc - 1, argv + 1);
    if (strcmp(cmd, "hil") == 0)
        return cmd_hil(argc - 1, argv + 1);
    if (strcmp(cmd, "params") == 0)
        return cmd_params(argc - 1, argv + 1);
    if (strcmp(cmd, "bench") == 0)
        return cmd_bench(argc - 1, argv + 1);
    if (strcmp(cmd, "lin") == 0)
        return cmd_lin(argc - 1, argv + 1);
    if (strcmp(cmd, "fig2") == 0)
        return cmd_fig2(argc - 1, argv + 1);
    if (cmd[0] == '-')
        return cli_fail(NULL, "unknown option '%s' (try quadsim --help)", cmd);
    return cli_fail(NULL, "unknown command '%s' (try quadsim --help)", cmd);
}
