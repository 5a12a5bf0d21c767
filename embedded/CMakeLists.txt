# Controllers on one emulated chip: for each DIR, the test program (cortex_m/replay_main.c) with
# the law that DIR/ehs_params.h names (`ehsctl export-c SCENARIO --out DIR`), built from the same
# sources as the host's law (ehs/core/control/*.cpp, not the *_config.cpp that validate) and
# ehs/embedded/ehs_mcu.cpp. Configure with the toolchain file:
#
#   cmake -S embedded -B build/chip-m7 --toolchain embedded/arm-none-eabi.cmake \
#         -DEHS_CHIP=m7 "-DEHS_PARAMS_DIRS=DIR1;DIR2"
#   cmake --build build/chip-m7          # build/chip-m7/ehs_replay_DIR1.elf, ...
#
# EHS_CHIP: m7 (Cortex-M7, double-precision FPU: QEMU's mps2-an500) or m4f (Cortex-M4F,
# single-precision FPU: mps2-an386; doubles in software).
cmake_minimum_required(VERSION 3.20)
project(ehs_chip C CXX)

set(EHS_CHIP "m7" CACHE STRING "m7 or m4f")
set(EHS_PARAMS_DIRS "" CACHE STRING
  "The folders `ehsctl export-c SCENARIO --out DIR` wrote; one image each, ehs_replay_<folder's name>.elf")
if(NOT EHS_PARAMS_DIRS)
  message(FATAL_ERROR "EHS_PARAMS_DIRS must name the folders `ehsctl export-c SCENARIO --out DIR` wrote")
endif()
if(EHS_CHIP STREQUAL "m7")
  set(cpu_flags -mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -mthumb)
elseif(EHS_CHIP STREQUAL "m4f")
  set(cpu_flags -mcpu=cortex-m4 -mfpu=fpv4-sp-d16 -mfloat-abi=hard -mthumb)
else()
  message(FATAL_ERROR "EHS_CHIP = ${EHS_CHIP}: must be m7 or m4f")
endif()

get_filename_component(root "${CMAKE_CURRENT_SOURCE_DIR}/.." ABSOLUTE)
# The laws' own sources: every law's .cpp, without the configuration side (*_config.cpp) and
# the registry's host functions (controller_type.cpp), which validate and throw.
file(GLOB law_sources CONFIGURE_DEPENDS "${root}/ehs/core/control/*.cpp")
list(FILTER law_sources EXCLUDE REGEX "(_config|controller_type)\\.cpp$")

# -ffp-contract=off: no fused multiply-adds, so that each operation rounds as on the host (the
# double build's u then equals the host's to the bit, docs/embedded.md).
set(common_options ${cpu_flags} -O2 -g -ffunction-sections -fdata-sections -ffp-contract=off -fstack-usage -Wall -Wextra
  $<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit>)

# The laws, compiled once for every image of this chip.
add_library(ehs_chip_laws STATIC ${law_sources})
target_include_directories(ehs_chip_laws PUBLIC "${root}")
target_compile_features(ehs_chip_laws PUBLIC cxx_std_20)
target_compile_options(ehs_chip_laws PRIVATE ${common_options})

foreach(dir IN LISTS EHS_PARAMS_DIRS)
  if(NOT EXISTS "${dir}/ehs_params.h")
    message(FATAL_ERROR "${dir}: no ehs_params.h there; write it with `ehsctl export-c SCENARIO --out ${dir}`")
  endif()
  get_filename_component(name "${dir}" NAME)
  set(image "ehs_replay_${name}")
  add_executable(${image}
    "${root}/ehs/embedded/ehs_mcu.cpp"
    "${dir}/ehs_params.c"
    cortex_m/startup.c
    cortex_m/replay_main.c)
  set_target_properties(${image} PROPERTIES SUFFIX ".elf" LINKER_LANGUAGE C)
  target_include_directories(${image} PRIVATE "${root}/ehs/embedded" "${dir}" cortex_m)
  target_compile_options(${image} PRIVATE ${common_options})
  # Linked by the C driver: newlib's libc (memcpy, memset) and libm, libgcc; no libstdc++, no
  # start files but ours.
  target_link_options(${image} PRIVATE ${cpu_flags} -nostartfiles -Wl,--gc-sections
    -T "${CMAKE_CURRENT_SOURCE_DIR}/cortex_m/mps2.ld" "-Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/${image}.map")
  target_link_libraries(${image} PRIVATE ehs_chip_laws m c gcc)
endforeach()
