# Every test is one executable registered with ctest; the tree mirrors the sources.
# qs_add_test(NAME SOURCE LIBS...)
function(qs_add_test name src)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARGN} qs_flags m)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
endfunction()

qs_add_test(test_trig core/test_trig.c qs_core)
