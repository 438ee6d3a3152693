# CMake toolchain file: Arm Cortex-M with arm-none-eabi-gcc and newlib (Debian packages
# gcc-arm-none-eabi, libnewlib-arm-none-eabi). QS_CM_CPU picks the core and its ABI:
#   cortex-m0      -mcpu=cortex-m0, soft float (ARMv6-M as the M0+: no 32 x 32 -> 64 multiply)
#   cortex-m0plus  -mcpu=cortex-m0plus, soft float
#   cortex-m3      -mcpu=cortex-m3, soft float
#   cortex-m4f     -mcpu=cortex-m4 -mfpu=fpv4-sp-d16 -mfloat-abi=hard (single precision FPU)
#   cortex-m7      -mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard (double precision FPU)
# The presets (CMakePresets.json) set QS_CM_CPU and QS_SCALAR together.
#
# -ffp-contract=off and no -ffast-math come from the project's qs_flags, for every target:
# a fused multiply-add rounds once where a * b + c rounds twice, and -ffast-math lets the
# compiler reassociate sums; either would make the target's bits differ from the host's
# (the M4F and M7 FPUs have VFMA; x86-64 hosts with FMA3 too), and bit-identical results
# across platforms are what the emulated regression suite checks.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
set(CMAKE_OBJCOPY arm-none-eabi-objcopy CACHE FILEPATH "objcopy of the toolchain")
set(CMAKE_OBJDUMP arm-none-eabi-objdump CACHE FILEPATH "objdump of the toolchain")
set(CMAKE_NM arm-none-eabi-nm CACHE FILEPATH "nm of the toolchain")
set(CMAKE_SIZE arm-none-eabi-size CACHE FILEPATH "size of the toolchain")
# No startup code or linker script in compiler checks: test by building a static library.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)

set(QS_CM_CPU "cortex-m4f" CACHE STRING "Cortex-M core: cortex-m0, cortex-m0plus, cortex-m3, cortex-m4f, cortex-m7")
list(APPEND CMAKE_TRY_COMPILE_PLATFORM_VARIABLES QS_CM_CPU)
if(QS_CM_CPU STREQUAL "cortex-m0")
  set(_qs_cpu "-mcpu=cortex-m0 -mfloat-abi=soft")
elseif(QS_CM_CPU STREQUAL "cortex-m0plus")
  set(_qs_cpu "-mcpu=cortex-m0plus -mfloat-abi=soft")
elseif(QS_CM_CPU STREQUAL "cortex-m3")
  set(_qs_cpu "-mcpu=cortex-m3 -mfloat-abi=soft")
elseif(QS_CM_CPU STREQUAL "cortex-m4f")
  set(_qs_cpu "-mcpu=cortex-m4 -mfpu=fpv4-sp-d16 -mfloat-abi=hard")
elseif(QS_CM_CPU STREQUAL "cortex-m7")
  set(_qs_cpu "-mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard")
else()
  message(FATAL_ERROR "QS_CM_CPU '${QS_CM_CPU}': use cortex-m0, cortex-m0plus, cortex-m3, cortex-m4f or cortex-m7")
endif()
# Sections per function and object so --gc-sections drops what an image does not call
# (the host-only analysis code in core/, the parameter-file tables, ...).
# -Wno-type-limits: arm-none-eabi's ABI makes enums as small as their values need
# (-fshort-enums), so a defensive "(int)id < 0" on an enum is always false there; the
# check is still right on hosts where enums are int.
set(CMAKE_C_FLAGS_INIT "-mthumb ${_qs_cpu} -ffunction-sections -fdata-sections -Wno-type-limits")
set(CMAKE_ASM_FLAGS_INIT "-mthumb ${_qs_cpu}")
set(CMAKE_EXE_LINKER_FLAGS_INIT "-mthumb ${_qs_cpu} --specs=nano.specs -nostartfiles -Wl,--gc-sections")
unset(_qs_cpu)
# -Os for everything, and -O2 for the two model files (QS_CM_PAPER_FLAGS / _RIGID_FLAGS in
# CMakeLists.txt): the steps are where an image spends its time, the rest (init, ESC
# decode) is small either way, and -Os keeps core+hal inside its 16 KiB flash budget. Not
# the host's -O3: it unrolls and inlines the steps into 28 KiB. The README's instruction
# counts are for this setting.
set(CMAKE_C_FLAGS_RELEASE "-Os -DNDEBUG" CACHE STRING "Flags of Release builds")
