/* quadsim hil --protocol px4: placeholder until the MAVLink codec lands. */
#include "cli.h"
#include "hil.h"

int hil_run_px4(const hil_setup *su)
{
    (void)su;
    return cli_fail(HIL_CMD, "--protocol px4 is not built yet");
}
