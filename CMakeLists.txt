cmake_minimum_required(VERSION 3.20)
project(quadsim VERSION 0.1.0 LANGUAGES C)

# Scalar type of core/ and hal/, fixed at configure time (core/include/qs/scalar.h).
# fixed: a cross build whose vehicle steps the integer models (qs/model_paper_q.h), float
# for parameters and the HAL. A host build holds the fixed-point backend next to its double
# or float one (quadsim run --scalar fixed), so a host fixed tree would only lose tools.
set(QS_SCALAR "double" CACHE STRING "Scalar type of the core: double, float, or fixed (cross builds)")
set_property(CACHE QS_SCALAR PROPERTY STRINGS double float fixed)
if(NOT QS_SCALAR MATCHES "^(double|float|fixed)$")
  message(FATAL_ERROR "QS_SCALAR must be 'double', 'float' or 'fixed', not '${QS_SCALAR}'")
endif()
if(QS_SCALAR STREQUAL "fixed" AND NOT CMAKE_CROSSCOMPILING)
  message(FATAL_ERROR "QS_SCALAR=fixed is a cross-build scalar (presets cortex-m3-fixed, "
    "cortex-m0-fixed); a host build has the fixed-point backend beside its double or float "
    "one: quadsim run --scalar fixed")
endif()
option(QS_WERROR "Treat warnings as errors" OFF)
option(QS_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(QS_BUILD_TOOLS "Build the quadsim command (host only)" ON)
option(QS_BUILD_TESTS "Build the test suite (host only)" ON)
option(QS_FUZZ "Build the libFuzzer harnesses of tests/fuzz instead of the test suite (clang only; a tree of its own, e.g. build-fuzz)" OFF)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

# Flags every target gets. -ffp-contract=off: no fused multiply-add behind our back,
# so host and target round identically; never -ffast-math (it reorders sums).
add_library(qs_flags INTERFACE)
target_compile_options(qs_flags INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wdouble-promotion
  -Wstrict-prototypes -Wmissing-prototypes -Wundef -Wcast-qual -Wvla
  -ffp-contract=off -fno-math-errno)
if(QS_WERROR)
  target_compile_options(qs_flags INTERFACE -Werror)
endif()
if(QS_SANITIZE)
  target_compile_options(qs_flags INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(qs_flags INTERFACE -fsanitize=address,undefined)
endif()
# The fuzz tree: every library instrumented for libFuzzer's coverage and built with the
# sanitizers; the harnesses (tests/fuzz) link libFuzzer itself.
if(QS_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID STREQUAL "Clang" OR CMAKE_CROSSCOMPILING)
    message(FATAL_ERROR "QS_FUZZ=ON needs clang with libFuzzer on the host (this tree's C "
      "compiler is ${CMAKE_C_COMPILER_ID} ${CMAKE_C_COMPILER}); configure a tree of its own: "
      "cmake -S . -B build-fuzz -DCMAKE_C_COMPILER=clang -DQS_FUZZ=ON")
  endif()
  target_compile_options(qs_flags INTERFACE -fsanitize=fuzzer-no-link,address,undefined
    -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
  target_link_options(qs_flags INTERFACE -fsanitize=address,undefined)
endif()

add_subdirectory(core)
add_subdirectory(hal)
# Cortex-M cross builds (platform/cortex-m/arm-none-eabi.cmake, presets cortex-m*).
if(CMAKE_CROSSCOMPILING AND CMAKE_SYSTEM_PROCESSOR STREQUAL "arm")
  add_subdirectory(platform/cortex-m)
endif()
if(QS_FUZZ)
  add_subdirectory(platform/posix)
  enable_testing()
  add_subdirectory(tests/fuzz)
elseif(QS_BUILD_TOOLS AND NOT CMAKE_CROSSCOMPILING)
  add_subdirectory(platform/posix)
  add_subdirectory(tools)
  if(QS_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
  endif()
endif()
