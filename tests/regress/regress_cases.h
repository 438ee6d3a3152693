/*
 * The regression scenarios the host and the Cortex-M images run, in one place. The same
 * code is compiled for the host (tests/platform/cortex-m, regress_host) and for every
 * emulated target (platform/cortex-m, regress-<board>.elf); both print one line per case
 *
 *   case <name> steps <N> hash <16 hex digits> x <state[0]> <state[1]> ... (exact hex floats)
 *
 * and ctest compares the two outputs byte for byte. hash is 64-bit FNV-1a over the bits of
 * every state value after every step (least significant byte first, so independent of the
 * byte order), and for the effects case of the sensors' readings, the pack's voltage and the
 * wind too, so any difference in any step shows; the final state, printed like C's %a,
 * makes a difference readable.
 *
 * A case runs through the HAL's fixed-step loop (hal/loop.h) when it drives ESCs, on a
 * platform whose clock is the step count (t_k = k dt, in whole microseconds): deterministic,
 * whatever paces the loop (nothing on the host, SysTick on a target).
 */
#ifndef REGRESS_CASES_H
#define REGRESS_CASES_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "hal/loop.h"
#include "hal/script.h"
#include "qs/vehicle.h"

/*
 * The fixed-point backend (qs/model_paper_q.h) for every case: on in a -DQS_SCALAR=fixed
 * build, and where the runner is compiled with -DREGRESS_FIXED=1 (the host side of the
 * fixed presets' comparison). Such a case hashes the integer state, and a case the backend
 * does not model is not run: regress_begin returns QS_ERR_NOT_FIXED and the runner prints
 * regress_skip_line's line in its place, on host and target alike.
 */
#ifndef REGRESS_FIXED
#define REGRESS_FIXED QS_FIXED
#endif

/* Number of cases; their names are regress_case_name(0 .. REGRESS_CASE_COUNT - 1). */
#define REGRESS_CASE_COUNT 8

/* Longest output line of a case, with its terminating NUL. */
#define REGRESS_LINE_MAX 768

/* One running case. Large (the script): give it static storage on a target. */
typedef struct regress_run {
    unsigned index;
    qs_vehicle vehicle;
    hal_loop loop;
    hal_platform platform;
    hal_script script;
    size_t cursor;
    bool use_loop;        /* ESC inputs through hal_loop_tick; else omega commands */
    bool script_inputs;   /* inputs follow script (else inputs[], held) */
    hal_input inputs[QS_ROTOR_COUNT];
    qs_scalar omega_cmd[QS_ROTOR_COUNT];
    uint32_t dt_us;
    uint64_t total_steps;
    uint64_t hash;
    bool sensed;          /* the sensors' readings are hashed too (realism updated each step) */
    qs_sensors sensors;
} regress_run;

/* Name of case i ("paper-omega-tilted", ...), NULL past the end. */
const char *regress_case_name(unsigned i);

/* Set up case i (< REGRESS_CASE_COUNT) in r. QS_OK or the init error of the case. */
qs_err regress_begin(regress_run *r, unsigned i);

/* One step of the case; returns 1 while steps remain after it, 0 after the last. */
int regress_step(regress_run *r);

/* "case <name> not run: <reason>\n" for a case whose regress_begin returned err. */
void regress_skip_line(unsigned i, qs_err err, char line[REGRESS_LINE_MAX]);

/* The case's output line (see above) into line[REGRESS_LINE_MAX], NUL-terminated. */
void regress_line(const regress_run *r, char line[REGRESS_LINE_MAX]);

/*
 * x's exact value in the format of C's printf("%a", (double)x) as glibc prints it:
 * "-0x1.91eb851eb851fp+1", "0x1p-3", "0x0.0000000000001p-1022", "0x0p+0", "inf", "-nan".
 * out needs 32 chars; returns the length written (without the NUL).
 */
size_t regress_hexfloat(char *out, double x);

/* 64-bit FNV-1a of the n bytes at p added to hash h (start with REGRESS_FNV_OFFSET). */
#define REGRESS_FNV_OFFSET 0xcbf29ce484222325u
uint64_t regress_fnv1a(uint64_t h, const void *p, size_t n);

#endif /* REGRESS_CASES_H */
