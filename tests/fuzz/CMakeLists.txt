# libFuzzer harnesses (top-level QS_FUZZ=ON, clang, a tree of its own): one executable per
# input surface, each asserting its contract under AddressSanitizer + UBSan.
#   ctest -L fuzz                  every harness once over its seed corpus (corpus/<name>/)
#   cmake --build . --target fuzz  every harness for QS_FUZZ_SECONDS, two at a time with -j2
# The fuzz target grows a scratch corpus in <build>/fuzz/<name>/corpus (the checked-in seeds
# are only read), writes a crashing input to <build>/fuzz/<name>/crash-*, and fails then.
set(QS_FUZZ_SECONDS 60 CACHE STRING "Seconds each harness runs under the fuzz target")
# The model core's hot loops are fixed-length stage sums: tracing their integer compares
# (libFuzzer's value profile) told the fuzzer nothing and took half of fuzz_model's time.
target_compile_options(qs_core PRIVATE -fno-sanitize-coverage=trace-cmp)
set(QS_FUZZ_HARNESSES params script numbers esc model bridges)

foreach(name IN LISTS QS_FUZZ_HARNESSES)
  set(exe fuzz_${name})
  add_executable(${exe} fuzz_${name}.c)
  target_include_directories(${exe} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${exe} PRIVATE qs_posix qs_hal qs_core qs_flags m)
  target_compile_definitions(${exe} PRIVATE _POSIX_C_SOURCE=200809L)
  target_compile_options(${exe} PRIVATE -fsanitize=fuzzer)
  target_link_options(${exe} PRIVATE -fsanitize=fuzzer)

  set(seeds ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  add_test(NAME ${exe}_seeds COMMAND ${exe} -runs=0 ${seeds})
  set_tests_properties(${exe}_seeds PROPERTIES LABELS fuzz TIMEOUT 120)

  add_custom_target(${exe}_run
    COMMAND ${CMAKE_COMMAND} -DFUZZER=$<TARGET_FILE:${exe}> -DNAME=${exe} -DSEEDS=${seeds}
            -DWORK=${PROJECT_BINARY_DIR}/fuzz/${name} -DSECONDS=${QS_FUZZ_SECONDS}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.cmake
    DEPENDS ${exe}
    COMMENT "fuzzing ${exe} for ${QS_FUZZ_SECONDS} s"
    VERBATIM)
  list(APPEND QS_FUZZ_RUNS ${exe}_run)
endforeach()

# The command line's list and number parsers are tested in place.
target_sources(fuzz_numbers PRIVATE ${PROJECT_SOURCE_DIR}/tools/quadsim/cli.c)
target_include_directories(fuzz_numbers PRIVATE ${PROJECT_SOURCE_DIR}/tools/quadsim)

add_custom_target(fuzz DEPENDS ${QS_FUZZ_RUNS})
