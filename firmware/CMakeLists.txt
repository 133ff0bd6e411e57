# The firmware build (issue 6): the generated FDI, its C interface, runtime/ and three bare-metal
# images per scalar (float, double) for a Cortex-M4F, cross-compiled with Debian's arm-none-eabi GCC
# (cmake/arm-none-eabi-cortex-m4f.cmake). The host build configures it as an external project
# (tests/firmware/CMakeLists.txt, `make firmware`) and passes the generated code and the traces:
#   ANFIS_FW_RUNTIME_INCLUDE_DIR  runtime/include
#   ANFIS_FW_FLOAT_DIR            `anfis emit --scalar float --prefix float_ --namespace
#                                 anfis_fw_float --c-interface` output; ANFIS_FW_DOUBLE_DIR likewise
#   ANFIS_FW_TRACE_DIR            the folder of fdi_trace_data.h and fdi_trace_data_c.h
#                                 (tests/firmware/record_traces.cc)
#
# Images (fdi_<image>_<scalar>.elf, QEMU mps2-an386 memory map, mps2_an386.ld):
#   footprint  the FDI and the start-up only: flash, RAM and stack bounds (check_image.cmake)
#   trace      replays the recorded fault scenarios and prints the FDI's outputs (trace_main.cc)
#   c_example  C99 firmware over the C interface, the same scenarios, the alarms (c_example.c)
# Every image is checked after linking (check_image.cmake): the build fails on heap or exception
# symbols, a recursion, a VLA (-Wvla) or a frame above ANFIS_FW_FRAME_LIMIT (-Wstack-usage),
# Step()'s stack above ANFIS_FW_STEP_STACK_BOUND_<scalar>, or the footprint image's flash or RAM
# above its bounds.
cmake_minimum_required(VERSION 3.25)
project(anfis_firmware LANGUAGES C CXX ASM)

set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXECUTABLE_SUFFIX "")
# -Os, as the issue asks: the firmware is measured as it would ship.
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE MinSizeRel)
endif()
if(NOT CMAKE_BUILD_TYPE STREQUAL "MinSizeRel")
  message(FATAL_ERROR "firmware: build type must be MinSizeRel (-Os), not ${CMAKE_BUILD_TYPE}")
endif()

set(ANFIS_FW_RUNTIME_INCLUDE_DIR "" CACHE PATH "runtime/include of the anfis tree")
set(ANFIS_FW_FLOAT_DIR "" CACHE PATH "generated float FDI (float_fdi_tables.h, float_fdi.cc)")
set(ANFIS_FW_DOUBLE_DIR "" CACHE PATH "generated double FDI (double_fdi_tables.h, double_fdi.cc)")
set(ANFIS_FW_TRACE_DIR "" CACHE PATH "folder of the generated fdi_trace_data.h")
foreach(v ANFIS_FW_RUNTIME_INCLUDE_DIR ANFIS_FW_FLOAT_DIR ANFIS_FW_DOUBLE_DIR ANFIS_FW_TRACE_DIR)
  if(NOT ${v})
    message(FATAL_ERROR "firmware: ${v} is required (configured by tests/firmware/CMakeLists.txt)")
  endif()
endforeach()

# Stated bounds (BENCHMARKS.md reports the measured values), plain variables so that an edit here
# reaches an existing build. Per function frame: -Wstack-usage.
set(ANFIS_FW_FRAME_LIMIT 1024)  # largest stack frame of any function, bytes
# Stack of FdiSystem::Step() (the C images: of <prefix>step()) and everything it calls, library
# functions included.
set(ANFIS_FW_STEP_STACK_BOUND_float 2048)  # worst-case stack of Step(), float, bytes
set(ANFIS_FW_STEP_STACK_BOUND_double 3072)  # worst-case stack of Step(), double, bytes
# Frames of the library functions Step() calls (newlib's expf/exp, memcpy, libgcc's soft-float
# double), which GCC's call graph does not see; the QEMU run measures the real stack
# (tests/firmware/qemu_trace_test.cc checks it stays within the static bound).
set(ANFIS_FW_LIBRARY_STACK 256)  # allowance for library frames below Step(), bytes
# Footprint image (FDI + start-up): flash and RAM of each variant, regression bounds about 1.5x
# what the default models measure (BENCHMARKS.md), far inside a Cortex-M4F part of 128 kB flash
# and 32 kB RAM.
set(ANFIS_FW_FLASH_BOUND_float 32768)  # flash of the float footprint image, bytes
set(ANFIS_FW_RAM_BOUND_float 8192)  # RAM of the float footprint image, bytes
set(ANFIS_FW_FLASH_BOUND_double 49152)  # flash of the double footprint image, bytes
set(ANFIS_FW_RAM_BOUND_double 16384)  # RAM of the double footprint image, bytes

find_program(ANFIS_FW_NM arm-none-eabi-nm REQUIRED)
find_program(ANFIS_FW_SIZE arm-none-eabi-size REQUIRED)

set(fw_warnings -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Werror
                -Wvla -Wstack-usage=${ANFIS_FW_FRAME_LIMIT})
set(fw_linker_script ${CMAKE_CURRENT_SOURCE_DIR}/mps2_an386.ld)

add_library(fw_startup OBJECT startup.S semihosting.c)
target_compile_options(fw_startup PRIVATE $<$<COMPILE_LANGUAGE:C>:${fw_warnings}>)

foreach(scalar float double)
  string(TOUPPER ${scalar} upper)
  set(gen_dir ${ANFIS_FW_${upper}_DIR})
  set(defs ANFIS_FW_TABLES_HEADER="${scalar}_fdi_tables.h" ANFIS_FW_NAMESPACE=anfis_fw_${scalar})

  # The generated instantiation (the whole FDI runtime, compiled once) and the C interface, with
  # their stack and call graph recorded (-fstack-usage: <object>.su, -fcallgraph-info=su: <object>.ci).
  add_library(fw_fdi_${scalar} OBJECT ${gen_dir}/${scalar}_fdi.cc ${gen_dir}/${scalar}_fdi_c.cc)
  target_include_directories(fw_fdi_${scalar} PUBLIC ${gen_dir} ${ANFIS_FW_RUNTIME_INCLUDE_DIR})
  target_compile_options(fw_fdi_${scalar} PRIVATE ${fw_warnings} -fstack-usage
                                                  -fcallgraph-info=su)

  foreach(image footprint trace c_example)
    set(elf fdi_${image}_${scalar}.elf)
    if(image STREQUAL "c_example")
      set(main c_example.c)
    else()
      set(main ${image}_main.cc)
    endif()
    add_executable(${elf} ${main} $<TARGET_OBJECTS:fw_fdi_${scalar}> $<TARGET_OBJECTS:fw_startup>)
    target_include_directories(${elf} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${gen_dir}
                                              ${ANFIS_FW_RUNTIME_INCLUDE_DIR} ${ANFIS_FW_TRACE_DIR})
    target_compile_definitions(${elf} PRIVATE ${defs} ANFIS_FW_C_HEADER="${scalar}_fdi_c.h"
                                              ANFIS_FW_C_PREFIX=anfis_fw_${scalar}_
                                              ANFIS_FW_C_MACRO=ANFIS_FW_${upper}_)
    target_compile_options(${elf} PRIVATE ${fw_warnings} -fstack-usage)
    target_link_options(${elf} PRIVATE -nostartfiles -T ${fw_linker_script}
                        -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/${elf}.map)
    set_target_properties(${elf} PROPERTIES LINK_DEPENDS ${fw_linker_script})
    # The checks as a script beside the image (<image>.check.cmake): run after every link, and
    # by the host build's tests (tests/firmware/CMakeLists.txt).
    set(bounds)
    if(image STREQUAL "footprint")
      set(bounds "set(FLASH_BOUND ${ANFIS_FW_FLASH_BOUND_${scalar}})\n"
                 "set(RAM_BOUND ${ANFIS_FW_RAM_BOUND_${scalar}})\n")
    endif()
    # Root of the stack analysis: mangled FdiSystem<float|double, ...>::Step, or the C step().
    string(SUBSTRING ${scalar} 0 1 code)
    set(root "^_ZN5anfis7runtime9FdiSystemI${code}.*4StepE")
    if(image STREQUAL "c_example")
      set(root "^anfis_fw_${scalar}_step$")
    endif()
    string(CONCAT check
      "set(ELF \"$<TARGET_FILE:${elf}>\")\n"
      "set(NM \"${ANFIS_FW_NM}\")\n"
      "set(SIZE \"${ANFIS_FW_SIZE}\")\n"
      "set(CI_DIR \"${CMAKE_CURRENT_BINARY_DIR}/CMakeFiles/fw_fdi_${scalar}.dir\")\n"
      "set(STACK_ROOT \"${root}\")\n"
      "set(STACK_BOUND ${ANFIS_FW_STEP_STACK_BOUND_${scalar}})\n"
      "set(LIBRARY_STACK ${ANFIS_FW_LIBRARY_STACK})\n"
      ${bounds}
      "set(REPORT \"$<TARGET_FILE:${elf}>.report\")\n"
      "include(\"${CMAKE_CURRENT_SOURCE_DIR}/check_image.cmake\")\n")
    file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/${elf}.check.cmake CONTENT "${check}")
    add_custom_command(TARGET ${elf} POST_BUILD
      COMMAND ${CMAKE_COMMAND} -P ${CMAKE_CURRENT_BINARY_DIR}/${elf}.check.cmake
      VERBATIM)
  endforeach()
endforeach()

# Probes of the checks (check_probe.c): one image per rule, each with its check script but no
# POST_BUILD check (they are meant to fail it; tests/firmware/CMakeLists.txt runs the scripts).
foreach(probe heap recursion)
  set(elf fdi_probe_${probe}.elf)
  string(TOUPPER ${probe} upper)
  add_library(fw_probe_${probe} OBJECT check_probe.c)
  target_compile_definitions(fw_probe_${probe} PRIVATE ANFIS_FW_PROBE_${upper})
  target_compile_options(fw_probe_${probe} PRIVATE ${fw_warnings} -O0 -fcallgraph-info=su)
  target_include_directories(fw_probe_${probe} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  add_executable(${elf} $<TARGET_OBJECTS:fw_probe_${probe}> $<TARGET_OBJECTS:fw_startup>)
  # newlib's malloc needs _sbrk: libnosys provides it (the probe is never run).
  target_link_options(${elf} PRIVATE -nostartfiles --specs=nosys.specs -Wl,--defsym=end=_ebss
                      -T ${fw_linker_script})
  string(CONCAT check
    "set(ELF \"$<TARGET_FILE:${elf}>\")\n"
    "set(NM \"${ANFIS_FW_NM}\")\n"
    "set(SIZE \"${ANFIS_FW_SIZE}\")\n"
    "set(CI_DIR \"${CMAKE_CURRENT_BINARY_DIR}/CMakeFiles/fw_probe_${probe}.dir\")\n"
    "set(STACK_ROOT \"^anfis_fw_probe_root$\")\n"
    "set(STACK_BOUND 1024)\n"
    "set(LIBRARY_STACK 0)\n"
    "include(\"${CMAKE_CURRENT_SOURCE_DIR}/check_image.cmake\")\n")
  file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/${elf}.check.cmake CONTENT "${check}")
endforeach()
