# core: pure computation (scalar layer, parameters, mixer, models, RK4).
set(QS_FIXED 0)
if(QS_SCALAR STREQUAL "float")
  set(QS_SCALAR_FLOAT 1)
elseif(QS_SCALAR STREQUAL "fixed")
  set(QS_SCALAR_FLOAT 1) # the interface scalar of a fixed-point build (config.h.in)
  set(QS_FIXED 1)
else()
  set(QS_SCALAR_FLOAT 0)
endif()
if(QS_FIXED OR NOT CMAKE_CROSSCOMPILING)
  set(QS_VEHICLE_FIXED 1)
else()
  set(QS_VEHICLE_FIXED 0)
endif()
configure_file(include/qs/config.h.in ${CMAKE_CURRENT_BINARY_DIR}/include/qs/config.h @ONLY)

add_library(qs_core STATIC
  src/error.c
  src/fixed.c
  src/names.c
  src/params.c
  src/presets.c
  src/mixer.c
  src/rk4.c
  src/rotor_lag.c
  src/battery.c
  src/model_paper.c
  src/model_paper_q.c
  src/model_rigid_q.c
  src/model_rigid.c
  src/quat.c
  src/sensors.c
  src/wind.c
  src/step_check.c
  src/linalg.c
  src/linearize.c
  src/trim.c
  src/vehicle.c
  src/vehicle_effects.c)
target_include_directories(qs_core PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/include
  ${CMAKE_CURRENT_BINARY_DIR}/include)
target_link_libraries(qs_core PRIVATE qs_flags)
if(NOT CMAKE_CROSSCOMPILING)
  target_link_libraries(qs_core PUBLIC m)
endif()
# The models' steps are short fixed-length loops over 13-17 states, fully unrolled and kept
# in registers; GCC's loop vectorizer turns them into peeled vector loops that measured
# ~15 % slower (quadsim bench, medians). Only instruction selection changes, not results.
if(CMAKE_C_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(src/model_rigid.c src/model_paper.c PROPERTIES
    COMPILE_OPTIONS -fno-tree-loop-vectorize)
endif()
