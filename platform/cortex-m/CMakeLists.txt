# Cortex-M images (cross builds only; see arm-none-eabi.cmake and the presets):
#   regress-<emulator>.elf   the regression cases under QEMU (semihosting output)
#   bench-<emulator>.elf     instructions per RK4 step under QEMU -icount shift=0
#   firmware-<board>.elf     the SysTick loop with a stubbed pulse input, link-only, no
#                            semihosting (and .bin for st-flash)
# Emulator: QEMU machine name; board: a real flight-controller-class MCU of the same core.
if(QS_CM_CPU STREQUAL "cortex-m0")
  set(emulator microbit)      # BBC micro:bit, nRF51822: QEMU's Cortex-M0
  set(board nrf51822)
  set(board_hz 16000000)      # HFCLK 16 MHz
  set(emulator_hz 16000000)   # QEMU's nRF51 clocks its SysTick at 16 MHz
elseif(QS_CM_CPU STREQUAL "cortex-m0plus")
  set(emulator "")            # QEMU has no M0+ mps2 image
  set(board stm32g071)
  set(board_hz 16000000)      # HSI16 after reset
elseif(QS_CM_CPU STREQUAL "cortex-m3")
  set(emulator mps2-an385)
  set(board stm32f103)
  set(board_hz 8000000)       # HSI after reset
elseif(QS_CM_CPU STREQUAL "cortex-m4f")
  set(emulator mps2-an386)
  set(board stm32f405)
  set(board_hz 16000000)      # HSI after reset
elseif(QS_CM_CPU STREQUAL "cortex-m7")
  set(emulator mps2-an500)
  set(board stm32h743)
  set(board_hz 64000000)      # HSI after reset
endif()
if(NOT emulator_hz)
  set(emulator_hz 25000000)   # mps2 FPGA images: 25 MHz system clock (and SysTick)
endif()
set(QS_CM_PRESET "${QS_CM_CPU}" CACHE STRING "Name printed in benchmark lines")

# Stack usage per function (.su) and the call graph with it (.ci), for the footprint tool.
set(su_flags -fstack-usage -fcallgraph-info=su)
target_compile_options(qs_core PRIVATE ${su_flags})
target_compile_options(qs_hal PRIVATE ${su_flags})

# The two model steps are where a firmware image spends its time: optimisation flags of
# their own (the rest of core/ and hal/ keeps -O2). Instruction selection only: the bits
# do not change (-ffp-contract=off holds; tests compare with the host).
set(QS_CM_PAPER_FLAGS "-O2" CACHE STRING "Extra flags for core/src/model_paper.c in cross builds")
set(QS_CM_RIGID_FLAGS "-O2" CACHE STRING "Extra flags for core/src/model_rigid.c in cross builds")
separate_arguments(_paper_flags UNIX_COMMAND "${QS_CM_PAPER_FLAGS}")
separate_arguments(_rigid_flags UNIX_COMMAND "${QS_CM_RIGID_FLAGS}")
set_property(SOURCE ${PROJECT_SOURCE_DIR}/core/src/model_paper.c DIRECTORY ${PROJECT_SOURCE_DIR}/core APPEND PROPERTY
  COMPILE_OPTIONS ${_paper_flags})
# The fixed-point step and its primitives: -O2, but -Os on ARMv6-M, where -O2's inlining
# spills the step to 1.1 KiB of stack and runs slower (measured: 28,849 against 27,379
# instructions per step).
if(QS_CM_CPU MATCHES "^cortex-m0")
  set(_fixed_default "-Os")
else()
  set(_fixed_default "-O2")
endif()
set(QS_CM_FIXED_FLAGS "${_fixed_default}" CACHE STRING "Extra flags for the fixed-point step (core/src/model_paper_q.c, fixed.c) in cross builds")
separate_arguments(_fixed_flags UNIX_COMMAND "${QS_CM_FIXED_FLAGS}")
set_property(SOURCE ${PROJECT_SOURCE_DIR}/core/src/model_paper_q.c ${PROJECT_SOURCE_DIR}/core/src/fixed.c
  DIRECTORY ${PROJECT_SOURCE_DIR}/core APPEND PROPERTY COMPILE_OPTIONS ${_fixed_flags})
set_property(SOURCE ${PROJECT_SOURCE_DIR}/core/src/model_rigid.c DIRECTORY ${PROJECT_SOURCE_DIR}/core APPEND PROPERTY
  COMPILE_OPTIONS ${_rigid_flags})

add_library(qs_cm STATIC startup.c cm_systick.c cm_loop.c cm_platform.c)
target_include_directories(qs_cm PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(qs_cm PUBLIC qs_hal qs_core PRIVATE qs_flags)
target_compile_options(qs_cm PRIVATE ${su_flags})

# Where double is software (all but the M7's FPv5-D16), the correctly rounded double
# addition of softfp_f64.c replaces libgcc's (softfp_f64.h: libgcc misrounds some
# differences). An object library: its objects are always in the link, ahead of libgcc.
if(NOT QS_CM_CPU STREQUAL "cortex-m7")
  add_library(qs_cm_softfp OBJECT softfp_f64.c softfp_aeabi.c)
  target_link_libraries(qs_cm_softfp PRIVATE qs_flags)
  target_compile_options(qs_cm_softfp PRIVATE ${su_flags})
  set(softfp qs_cm_softfp)
else()
  set(softfp "")
endif()

add_library(qs_cm_semihost STATIC semihost.c)
target_include_directories(qs_cm_semihost PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(qs_cm_semihost PRIVATE qs_flags)

# qs_cm_image(NAME LINKER_SCRIPT_NAME CPU_HZ SOURCES... [LIBS libs...])
function(qs_cm_image name ld hz)
  cmake_parse_arguments(A "" "" "LIBS" ${ARGN})
  add_executable(${name} ${A_UNPARSED_ARGUMENTS})
  set_target_properties(${name} PROPERTIES SUFFIX .elf)
  target_compile_definitions(${name} PRIVATE CM_CPU_HZ=${hz}u CM_PRESET="${QS_CM_PRESET}")
  target_compile_options(${name} PRIVATE ${su_flags})
  # startup.c's vector table and handlers live in qs_cm; --whole-archive is not needed as
  # main's image references Reset_Handler through ENTRY and the vector table is KEEP.
  target_link_libraries(${name} PRIVATE ${A_LIBS} ${softfp} qs_cm qs_hal qs_core qs_flags m)
  target_link_options(${name} PRIVATE
    -L${CMAKE_CURRENT_SOURCE_DIR}/boards -T${CMAKE_CURRENT_SOURCE_DIR}/boards/${ld}.ld
    -Wl,-Map=$<TARGET_FILE_DIR:${name}>/${name}.map -Wl,--undefined=Reset_Handler
    -Wl,--print-memory-usage)
  set_property(TARGET ${name} APPEND PROPERTY LINK_DEPENDS
    ${CMAKE_CURRENT_SOURCE_DIR}/boards/${ld}.ld ${CMAKE_CURRENT_SOURCE_DIR}/boards/common.ld)
  add_custom_command(TARGET ${name} POST_BUILD
    COMMAND ${CMAKE_OBJCOPY} -O binary $<TARGET_FILE:${name}> $<TARGET_FILE_DIR:${name}>/${name}.bin
    COMMAND ${CMAKE_SIZE} $<TARGET_FILE:${name}>
    VERBATIM)
endfunction()

if(emulator)
  qs_cm_image(regress-${emulator} ${emulator} ${emulator_hz}
    regress_main.c ${PROJECT_SOURCE_DIR}/tests/regress/regress_cases.c LIBS qs_cm_semihost)
  target_include_directories(regress-${emulator} PRIVATE ${PROJECT_SOURCE_DIR}/tests/regress)
  qs_cm_image(bench-${emulator} ${emulator} ${emulator_hz} bench_main.c LIBS qs_cm_semihost)
  target_compile_definitions(bench-${emulator} PRIVATE CM_SYSTICK_HZ=${emulator_hz}u)
endif()
qs_cm_image(firmware-${board} ${board} ${board_hz} board_main.c)

# Footprint and stack of core+hal in the board image, against the budgets (16 KiB flash,
# 1 KiB for one vehicle, 1 KiB stack per step). Enforced on the M4F float build, the
# flight-controller target the budgets are for; the soft-float and double builds exceed
# some of them (README "Footprint and stack": by how much and why) and are reported.
if(QS_CM_CPU STREQUAL "cortex-m4f" AND QS_SCALAR STREQUAL "float")
  set(enforce ON)
else()
  set(enforce OFF)
endif()
add_custom_target(footprint
  COMMAND ${CMAKE_COMMAND} -DMAP=$<TARGET_FILE_DIR:firmware-${board}>/firmware-${board}.map
          -DELF=$<TARGET_FILE:firmware-${board}> -DOBJDUMP=${CMAKE_OBJDUMP} -DNM=${CMAKE_NM}
          -DCI_DIRS=${CMAKE_BINARY_DIR} -DTARGET=${QS_CM_CPU}/${board} -DENFORCE=${enforce}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/footprint.cmake
  DEPENDS firmware-${board}
  VERBATIM)
