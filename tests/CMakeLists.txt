# Every test is one executable registered with ctest; the tree mirrors the sources.
# qs_add_test(NAME SOURCE LIBS...)
function(qs_add_test name src)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARGN} qs_flags m)
  target_compile_definitions(${name} PRIVATE _POSIX_C_SOURCE=200809L)
  # Test messages go into fixed buffers; cutting a long one short is fine.
  target_compile_options(${name} PRIVATE $<$<C_COMPILER_ID:GNU>:-Wno-format-truncation>)
  add_test(NAME ${name} COMMAND ${name} ${QS_TEST_ARGS})
  set_tests_properties(${name} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endfunction()

# core/
qs_add_test(test_trig core/test_trig.c qs_core)
qs_add_test(test_fixed core/test_fixed.c qs_core)
qs_add_test(test_params core/test_params.c qs_core)
qs_add_test(test_presets core/test_presets.c qs_core)
qs_add_test(test_mixer core/test_mixer.c qs_core)
qs_add_test(test_rk4 core/test_rk4.c qs_core)
qs_add_test(test_model_paper core/test_model_paper.c qs_core)
qs_add_test(test_model_paper_q core/test_model_paper_q.c qs_hal)
target_sources(test_model_paper_q PRIVATE ${PROJECT_SOURCE_DIR}/tests/regress/regress_cases.c)
qs_add_test(test_model_rigid_q core/test_model_rigid_q.c qs_core)
qs_add_test(test_model_rigid core/test_model_rigid.c qs_core)
qs_add_test(test_contact core/test_contact.c qs_core)
qs_add_test(test_aero core/test_aero.c qs_core)
qs_add_test(test_sensors core/test_sensors.c qs_core)
qs_add_test(test_imu core/test_imu.c qs_core)
qs_add_test(test_wind core/test_wind.c qs_core)
qs_add_test(test_battery core/test_battery.c qs_core)
qs_add_test(test_step_check core/test_step_check.c qs_core)
qs_add_test(test_vehicle core/test_vehicle.c qs_core)
qs_add_test(test_ned core/test_ned.c qs_core)
qs_add_test(test_linalg core/test_linalg.c qs_core)
qs_add_test(test_linearize core/test_linearize.c qs_core)
# hal/
qs_add_test(test_esc hal/test_esc.c qs_hal)
qs_add_test(test_motor hal/test_motor.c qs_hal)
qs_add_test(test_loop hal/test_loop.c qs_hal)
qs_add_test(test_fault hal/test_fault.c qs_hal)
qs_add_test(test_scenario hal/test_scenario.c qs_hal)
qs_add_test(test_bridge_betaflight hal/test_bridge_betaflight.c qs_hal)
qs_add_test(test_bridge_ardupilot hal/test_bridge_ardupilot.c qs_hal)
qs_add_test(test_geodetic hal/test_geodetic.c qs_hal)
qs_add_test(test_bridge_px4 hal/test_bridge_px4.c qs_hal)
# platform/posix/
qs_add_test(test_param_file platform/posix/test_param_file.c qs_posix)
qs_add_test(test_script_file platform/posix/test_script_file.c qs_posix)
qs_add_test(test_out_file platform/posix/test_out_file.c qs_posix)
# tools/: the quadsim command, run as a user runs it
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/cli_scratch)
set(QS_TEST_ARGS $<TARGET_FILE:quadsim>)
qs_add_test(test_cli tools/test_cli.c qs_posix)
qs_add_test(test_run_accuracy tools/test_run_accuracy.c qs_posix)
qs_add_test(test_cli_rigid tools/test_cli_rigid.c qs_posix)
qs_add_test(test_cli_lin tools/test_cli_lin.c qs_posix)
qs_add_test(test_cli_hardening tools/test_cli_hardening.c qs_posix)
qs_add_test(test_cli_fixed tools/test_cli_fixed.c qs_posix)
qs_add_test(test_cli_hil tools/test_cli_hil.c qs_posix)
qs_add_test(test_cli_hil_ardupilot tools/test_cli_hil_ardupilot.c qs_posix)
qs_add_test(test_cli_hil_px4 tools/test_cli_hil_px4.c qs_posix)
# Real time and loopback ports of its own (19101..19144): alone, so that its timing is the
# machine's and not the other tests'.
# test_cli_hil_ardupilot (ports 19201..19215), test_cli_hil_px4 (19301..19317, a pty): a
# failsafe timed on the wall clock, HITL in real time.
set_tests_properties(test_cli_hil test_cli_hil_ardupilot test_cli_hil_px4 PROPERTIES RUN_SERIAL TRUE
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/cli_scratch)
set_tests_properties(test_cli test_run_accuracy test_cli_rigid test_cli_lin test_cli_hardening
  test_cli_fixed PROPERTIES
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/cli_scratch)
# Output files under signals, limits and permissions: one executable, one ctest test per part.
add_executable(test_cli_output tools/test_cli_output.c)
target_include_directories(test_cli_output PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(test_cli_output PRIVATE qs_flags m)
target_compile_definitions(test_cli_output PRIVATE _POSIX_C_SOURCE=200809L)
target_compile_options(test_cli_output PRIVATE $<$<C_COMPILER_ID:GNU>:-Wno-format-truncation>)
foreach(part signals usage permissions limits)
  add_test(NAME test_cli_output_${part} COMMAND test_cli_output $<TARGET_FILE:quadsim> ${part})
  set_tests_properties(test_cli_output_${part} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/cli_scratch)
endforeach()
# Figure 2: every claim of the paper, per case and model, as its own test, plus bad input.
add_executable(test_fig2 tools/test_fig2.c)
target_include_directories(test_fig2 PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(test_fig2 PRIVATE qs_flags m)
target_compile_definitions(test_fig2 PRIVATE _POSIX_C_SOURCE=200809L)
target_compile_options(test_fig2 PRIVATE $<$<C_COMPILER_ID:GNU>:-Wno-format-truncation>)
foreach(c a b c d e f)
  foreach(m linear paper)
    add_test(NAME test_fig2_${c}_${m} COMMAND test_fig2 $<TARGET_FILE:quadsim> ${c} ${m})
    list(APPEND QS_FIG2_TESTS test_fig2_${c}_${m})
  endforeach()
endforeach()
add_test(NAME test_fig2_rigid COMMAND test_fig2 $<TARGET_FILE:quadsim> all rigid)
add_test(NAME test_fig2_bad_input COMMAND test_fig2 $<TARGET_FILE:quadsim> bad-input)
# tools/plot-fig2: its errors always; the PNG where gnuplot is installed (else skipped).
foreach(mode usage png)
  add_test(NAME test_plot_fig2_${mode}
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_plot_fig2.sh $<TARGET_FILE:quadsim>
            ${PROJECT_SOURCE_DIR}/tools/plot-fig2 ${mode})
  set_tests_properties(test_plot_fig2_${mode} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
endforeach()
# tools/plot-run: the same for a run CSV of either model.
foreach(mode usage png)
  add_test(NAME test_plot_run_${mode}
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_plot_run.sh $<TARGET_FILE:quadsim>
            ${PROJECT_SOURCE_DIR}/tools/plot-run ${mode})
  set_tests_properties(test_plot_run_${mode} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
endforeach()
set_tests_properties(${QS_FIG2_TESTS} test_fig2_rigid test_fig2_bad_input PROPERTIES
  SKIP_RETURN_CODE 77 TIMEOUT 300 WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/cli_scratch)
unset(QS_TEST_ARGS)
# Library hygiene: no allocator, stdio or clock symbols in what goes on a target.
add_test(NAME test_symbols
  COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DLIBS=$<TARGET_FILE:qs_core>;$<TARGET_FILE:qs_hal>
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_symbols.cmake)
# The README's library example must build and run.
add_test(NAME example_fixed_step_loop COMMAND example_fixed_step_loop)
add_test(NAME test_readme_example
  COMMAND ${CMAKE_COMMAND} -DEXAMPLE=${PROJECT_SOURCE_DIR}/tools/examples/fixed_step_loop.c
          -DREADME=${PROJECT_SOURCE_DIR}/README.md -P ${CMAKE_CURRENT_SOURCE_DIR}/check_readme_example.cmake)
# platform/cortex-m/: host-side regression runner and the emulated suite
add_subdirectory(platform/cortex-m)
