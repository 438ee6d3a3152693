add_executable(quadsim
  quadsim/main.c
  quadsim/cli.c
  quadsim/cmd_run.c
  quadsim/cmd_hil.c
  quadsim/cmd_hil_ardupilot.c
  quadsim/cmd_hil_px4.c
  quadsim/hold.c
  quadsim/cmd_params.c
  quadsim/cmd_bench.c
  quadsim/cmd_fig2.c
  quadsim/cmd_lin.c
  quadsim/baseline.c)
target_link_libraries(quadsim PRIVATE qs_posix qs_hal qs_core qs_flags m)
target_compile_definitions(quadsim PRIVATE _POSIX_C_SOURCE=200809L)
target_compile_options(quadsim PRIVATE $<$<C_COMPILER_ID:GNU>:-Wno-format-truncation>)

# The README's library example, kept compiling and running (tests/CMakeLists.txt).
add_executable(example_fixed_step_loop examples/fixed_step_loop.c)
target_link_libraries(example_fixed_step_loop PRIVATE qs_hal qs_core qs_flags)
