/* Shared pieces of the quadsim subcommands: option matching, number lists, errors. */
#ifndef QUADSIM_CLI_H
#define QUADSIM_CLI_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "qs/mixer.h"
#include "qs/params.h"
#include "qs/vehicle.h"

/* Exit codes: 0 ok, 1 run-time failure (I/O), 2 bad input, 3 the simulation diverged. */
#define CLI_EXIT_OK 0
#define CLI_EXIT_RUNTIME 1
#define CLI_EXIT_USAGE 2
#define CLI_EXIT_DIVERGED 3

/* Print "quadsim CMD: message" on stderr (one line) and return CLI_EXIT_USAGE. */
int cli_fail(const char *cmd, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* Same, for run-time failures: returns CLI_EXIT_RUNTIME. */
int cli_fail_runtime(const char *cmd, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/*
 * Does argv[*i] name option opt ("--dt")? Accepts "--dt VALUE" and "--dt=VALUE"; on a
 * match *value is set (NULL with *missing true when the value is absent) and *i advanced
 * past what was used.
 */
bool cli_opt_value(int argc, char **argv, int *i, const char *opt, const char **value,
                   bool *missing);

/* One option of a subcommand: a value option (value != NULL) or a flag (flag != NULL). */
typedef struct cli_option {
    const char *name;   /* "--dt" */
    const char **value; /* set to the option's value; given twice is an error */
    bool *flag;         /* set true when present */
} cli_option;

/*
 * Parse argv[1..] of subcommand cmd against opts. On --help or -h: help_text is printed on
 * stdout and *done set (the caller returns the result: 0, or 1 when standard output could
 * not be written). Returns 0 or the exit code of the one-line error printed.
 */
int cli_parse_options(const char *cmd, int argc, char **argv, const cli_option *opts, size_t n,
                      const char *help_text, bool *done);

/* A finite double, the whole string. 0 or -1. */
int cli_parse_double(const char *s, double *out);

/* A whole number in [lo, hi], the whole string. 0 or -1. */
int cli_parse_u64(const char *s, uint64_t lo, uint64_t hi, uint64_t *out);

/* Exactly n comma-separated finite numbers. Returns the count found (may differ from n), -1 if malformed (*bad names the bad item). */
int cli_parse_list(const char *s, double *out, int n, char *bad, size_t bad_size);

/* Steps of dt_s in duration_s: dt > 0, dt <= duration, a whole number (relative 1e-9). */
int cli_whole_steps(const char *cmd, double duration_s, double dt_s, uint64_t *steps);

/* The same for a length named what ("the script's end time"); round_up: the next whole
   number of steps instead of an error. Also refuses more than 9e15 steps. */
int cli_steps(const char *cmd, const char *what, double duration_s, double dt_s, bool round_up,
              uint64_t *steps);

/* The preset a model flies when --preset is not given: paper-table1 for the paper model,
   x500 for the rigid model (paper-table1's inertia is not a vehicle's). */
const char *cli_default_preset(qs_model_id model);

/* Parameter set: --preset NAME (default default_preset), then --params FILE over it. */
int cli_load_params(const char *cmd, const char *preset, const char *file, bool strict,
                    const char *default_preset, qs_params *out);

/*
 * Apply --ic "name=value,..." (names of qs_model_ic_name) to ic[QS_IC_COUNT]; set[] marks
 * what was given (a name twice is an error). Returns 0 or the exit code of the error line.
 */
int cli_apply_ic(const char *cmd, const char *spec, qs_model_id id, qs_scalar *ic,
                 bool set[QS_IC_COUNT]);

/* Exactly four comma-separated finite numbers of option opt. 0 or the exit code. */
int cli_four_values(const char *cmd, const char *opt, const char *s, double v[4]);

/* --omega W1,W2,W3,W4: four rotor speeds in [0, p->omega_max_rad_s]. 0 or the exit code. */
int cli_omega_values(const char *cmd, const char *s, const qs_params *p,
                     qs_scalar omega_rad_s[QS_ROTOR_COUNT]);

/* Model of --model NAME. 0 or the exit code of the error line. */
int cli_model(const char *cmd, const char *name, qs_model_id *out);

/*
 * Rotor table of --frame NAME for parameters p: NULL, the set's own table (its numbering);
 * a flight stack's numbering, the table renumbered by quadrant (qs_frame_preset). 0 or the
 * exit code.
 */
int cli_frame(const char *cmd, const char *name, const qs_params *p, qs_frame *out);

/*
 * The one-line error of a failed step-size check (qs_step_check for p, f, model, ground,
 * dt_s): the term, its figures, and the largest --dt that passes every term. Returns
 * CLI_EXIT_USAGE.
 */
int cli_step_error(const char *cmd, const qs_params *p, const qs_frame *f, qs_model_id model,
                   bool ground, double dt_s);

/*
 * Set up vehicle v for model, p, f, dt_s (ground unless no_ground; seed: the turbulence's);
 * a failure is the one-line error (the step-size check's with cli_step_error). 0 or the
 * exit code.
 */
int cli_vehicle_init(const char *cmd, qs_vehicle *v, qs_model_id model, const qs_params *p,
                     const qs_frame *f, double dt_s, bool no_ground, uint64_t seed);

/*
 * Initial conditions ic against the envelope (qs_vehicle_check_ic): 0 or the exit code of
 * the error line naming the state, its value and the bound.
 */
int cli_check_ic(const char *cmd, qs_model_id model, const qs_params *p,
                 const qs_scalar ic[QS_IC_COUNT]);

/* The validation warnings of p, one stderr line each ("quadsim CMD: warning: ..."); with
   the rigid model, an inertia triangle broken (paper-table1's) also says what it does. */
void cli_param_warnings(const char *cmd, const qs_params *p, bool strict, qs_model_id model);

/* Is this the help option? */
bool cli_is_help(const char *arg);

/* Subcommands: return the exit code. argv[0] is the subcommand name. */
int cmd_run(int argc, char **argv);
int cmd_hil(int argc, char **argv);
int cmd_params(int argc, char **argv);
int cmd_bench(int argc, char **argv);
int cmd_fig2(int argc, char **argv);
int cmd_lin(int argc, char **argv);

/*
 * The plain-C reference integration for the benchmark (tools/quadsim/baseline.c): steps
 * of the paper model with motor lag; with toggle_every > 0 the command drops by 30 rad/s
 * every other toggle_every steps (keeps the lag busy), 0 holds omega_rad_s.
 */
void baseline_paper_run(const qs_params *p, const double omega_rad_s[4], double dt_s,
                        uint64_t steps, uint64_t toggle_every, double x[16]);

#endif
