# The host platform: parameter files, output files, the simulated-time platform.
add_library(qs_posix STATIC
  src/text_file.c
  src/param_file.c
  src/script_file.c
  src/out_file.c
  src/sim_platform.c
  src/rc_file.c
  src/udp.c
  src/rt_clock.c
  src/hil_betaflight.c
  src/hil_ardupilot.c
  src/stream.c)
target_include_directories(qs_posix PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(qs_posix PUBLIC qs_hal qs_core PRIVATE qs_flags)
# POSIX/XSI functions (mkstemp, lstat, realpath) under -std=c11.
target_compile_definitions(qs_posix PRIVATE _XOPEN_SOURCE=700)
# Messages go into fixed buffers and are cut short on purpose when a path is huge.
target_compile_options(qs_posix PRIVATE $<$<C_COMPILER_ID:GNU>:-Wno-format-truncation>)
