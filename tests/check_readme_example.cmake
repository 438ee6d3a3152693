cmake_minimum_required(VERSION 3.20)
# ctest -P script: the README's C example must be tools/examples/fixed_step_loop.c verbatim
# (minus its first comment line), so the manual shows code that compiles and runs.
file(READ ${EXAMPLE} example)
file(READ ${README} readme)
string(REGEX REPLACE "^/\\*[^\n]*\n" "" body "${example}")
string(FIND "${readme}" "${body}" at)
if(at EQUAL -1)
  message(FATAL_ERROR "README.md does not contain ${EXAMPLE} verbatim: update the README")
endif()
message(STATUS "1 passed, 0 failed")
