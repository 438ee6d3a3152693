# platform/cortex-m, from the host: the regression cases compiled for the host, and the
# emulated suite (label "emulated"): the Cortex-M images built by a fixture, run under
# qemu-system-arm and compared with the host bit for bit; the instruction-count and
# footprint budgets (label "cortex-m"). Without arm-none-eabi-gcc or qemu-system-arm these
# tests are skipped with what to install, unless QS_REQUIRE_EMULATED=1 (CI) makes that a
# failure. The sanitizer tree skips them (instrumented host code would compare the same
# bits, only slower; the trees without sanitizers run them).
add_executable(regress_host regress_host.c ${PROJECT_SOURCE_DIR}/tests/regress/regress_cases.c)
target_include_directories(regress_host PRIVATE ${PROJECT_SOURCE_DIR}/tests/regress)
target_link_libraries(regress_host PRIVATE qs_hal qs_core qs_flags m)
# The same cases through the fixed-point backend: the host side of the fixed presets.
add_executable(regress_host_fixed regress_host.c ${PROJECT_SOURCE_DIR}/tests/regress/regress_cases.c)
target_include_directories(regress_host_fixed PRIVATE ${PROJECT_SOURCE_DIR}/tests/regress)
target_compile_definitions(regress_host_fixed PRIVATE REGRESS_FIXED=1)
target_link_libraries(regress_host_fixed PRIVATE qs_hal qs_core qs_flags m)

qs_add_test(test_regress_format test_regress_format.c qs_hal)
target_sources(test_regress_format PRIVATE ${PROJECT_SOURCE_DIR}/tests/regress/regress_cases.c)
target_include_directories(test_regress_format PRIVATE ${PROJECT_SOURCE_DIR}/tests
  ${PROJECT_SOURCE_DIR}/tests/regress)

# The soft-float builds' own double addition (platform/cortex-m/softfp_f64.c) against the
# host's hardware.
qs_add_test(test_softfp test_softfp.c)
target_sources(test_softfp PRIVATE ${PROJECT_SOURCE_DIR}/platform/cortex-m/softfp_f64.c)
target_include_directories(test_softfp PRIVATE ${PROJECT_SOURCE_DIR}/tests
  ${PROJECT_SOURCE_DIR}/platform/cortex-m)
# x87 would round twice; the reference must be SSE2 double (x86-64's default).

set(script ${CMAKE_CURRENT_SOURCE_DIR}/emulated.cmake)
# The comparison itself must fail on a one-bit difference.
add_test(NAME emulated_compare_selftest COMMAND ${CMAKE_COMMAND} -DMODE=selftest -P ${script})
set_tests_properties(emulated_compare_selftest PROPERTIES LABELS "emulated")

if(QS_SANITIZE)
  return()
endif()

# Presets whose scalar matches this host tree (QS_SCALAR): double -> M3 (soft float) and M7
# (FPv5-D16); float -> M4F (FPv4-SP), the link-only M0+, and the fixed-point M3 and M0
# (their parameters and HAL are float: the host's fixed-point runner in this tree takes
# the same constants).
if(QS_SCALAR STREQUAL "float")
  set(presets cortex-m4f cortex-m0plus cortex-m3-fixed cortex-m0-fixed)
else()
  set(presets cortex-m3 cortex-m7)
endif()
set(machine_cortex-m3 mps2-an385)
set(machine_cortex-m4f mps2-an386)
set(machine_cortex-m7 mps2-an500)
set(machine_cortex-m3-fixed mps2-an385)
set(machine_cortex-m0-fixed microbit)
# Instruction budgets per RK4 step (the issue's), "case=limit;..." with the bench image's case
# names; reported elsewhere. The motor-lag steps are what a flight controller always runs.
set(budget_cortex-m4f "paper=1000;rigid=1200;paper-lag=1150;rigid-lag=1300")
# The fixed-point steps: rigid-lag at the issue's targets (M3 5,000, M0 12,000); the paper
# steps guarded against regressions at today's figures (5,696 and 26,911 instructions per
# step), which are not the issue's target (M3 paper 2,500: README "Fixed point").
set(budget_cortex-m3-fixed "paper=5900;paper-lag=5900;rigid=3300;rigid-lag=5000")
set(budget_cortex-m0-fixed "paper=28000;paper-lag=28000;rigid=9000;rigid-lag=12000")

foreach(preset ${presets})
  set(bin ${CMAKE_BINARY_DIR}/cortex-m/${preset})
  set(common -DPRESET=${preset} -DSRC=${PROJECT_SOURCE_DIR} -DBIN=${bin})
  add_test(NAME cortex-m_build_${preset}
    COMMAND ${CMAKE_COMMAND} -DMODE=build ${common} -P ${script})
  set_tests_properties(cortex-m_build_${preset} PROPERTIES FIXTURES_SETUP cm_${preset}
    LABELS "emulated;cortex-m" SKIP_REGULAR_EXPRESSION "QS_SKIP" TIMEOUT 600)
  add_test(NAME cortex-m_footprint_${preset}
    COMMAND ${CMAKE_COMMAND} -DMODE=footprint ${common} -P ${script})
  set_tests_properties(cortex-m_footprint_${preset} PROPERTIES FIXTURES_REQUIRED cm_${preset}
    LABELS "emulated;cortex-m" SKIP_REGULAR_EXPRESSION "QS_SKIP" TIMEOUT 120)
  if(preset MATCHES "-fixed$")
    set(host regress_host_fixed)
  else()
    set(host regress_host)
  endif()
  if(machine_${preset})
    add_test(NAME emulated_regress_${preset}
      COMMAND ${CMAKE_COMMAND} -DMODE=regress ${common} -DMACHINE=${machine_${preset}}
              -DHOST=$<TARGET_FILE:${host}> -P ${script})
    set_tests_properties(emulated_regress_${preset} PROPERTIES FIXTURES_REQUIRED cm_${preset}
      LABELS "emulated;cortex-m" SKIP_REGULAR_EXPRESSION "QS_SKIP" TIMEOUT 300)
    add_test(NAME emulated_bench_${preset}
      COMMAND ${CMAKE_COMMAND} -DMODE=bench ${common} -DMACHINE=${machine_${preset}}
              "-DBUDGET=${budget_${preset}}" -P ${script})
    set_tests_properties(emulated_bench_${preset} PROPERTIES FIXTURES_REQUIRED cm_${preset}
      LABELS "emulated;cortex-m" SKIP_REGULAR_EXPRESSION "QS_SKIP" TIMEOUT 300)
  endif()
endforeach()
