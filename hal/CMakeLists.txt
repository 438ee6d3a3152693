add_library(qs_hal STATIC
  src/esc.c
  src/motor.c
  src/loop.c
  src/script.c
  src/scenario.c
  src/fault.c
  src/bridge_betaflight.c
  src/bridge_ardupilot.c
  src/geodetic.c
  src/bridge_px4.c)
target_include_directories(qs_hal PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(qs_hal PUBLIC qs_core PRIVATE qs_flags)
