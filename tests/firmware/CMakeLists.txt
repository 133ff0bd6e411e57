# Issue 6: the generated FDI as firmware for a Cortex-M4F (firmware/), built and checked on every
# build and run on an emulated MCU in `make test`.
#   1. the float and the double FDI with its C interface generated for the firmware (their own
#      namespaces and file prefixes), also compiled for the host, where the QEMU runs are compared
#   2. firmware_record_traces: the recorded closed-loop fault scenarios as table headers (C++, C)
#   3. the cross build (external project firmware/, toolchain cmake/arm-none-eabi-cortex-m4f.cmake):
#      images, their checks at link time (firmware/check_image.cmake), `make firmware`
#   4. tests: the image checks again, the probes that must fail them, and the QEMU runs of the
#      trace and C example images against the host build (qemu_trace_test.cc)
#   5. firmware_host_trace_loop: the host build over the traces, for callgrind (BENCHMARKS.md)
find_program(ANFIS_ARM_GCC arm-none-eabi-gcc REQUIRED)
find_program(ANFIS_QEMU_ARM qemu-system-arm REQUIRED)
include(ExternalProject)

# The generated FDI with its C interface (`anfis emit --c-interface`), per scalar in
# firmware_fdi_<scalar>/: <scalar>_fdi_tables.h, <scalar>_fdi.cc, <scalar>_fdi_c.h, <scalar>_fdi_c.cc
# in namespace anfis_fw_<scalar> (C prefix anfis_fw_<scalar>_). The firmware build compiles these
# files; the host library of the same name compiles them as cmake/AnfisGenerated.cmake does (every
# warning an error, no exceptions, no RTTI) for the comparison with the QEMU run.
set(_fw_models ${PROJECT_SOURCE_DIR}/models/observers)
# The configuration the firmware is built from (another one measures a variant's footprint and
# step cost: BENCHMARKS.md).
set(ANFIS_FIRMWARE_FDI ${PROJECT_SOURCE_DIR}/models/fdi.json CACHE FILEPATH
    "FDI configuration of the firmware build")
set(_fw_fdi ${ANFIS_FIRMWARE_FDI})
set(_fw_model_files)
foreach(_fw_observer x12 x13 x21 x23 x31 x32)
  list(APPEND _fw_model_files ${_fw_models}/${_fw_observer}.json)
endforeach()
file(GLOB _fw_predictors CONFIGURE_DEPENDS ${_fw_models}/one-step/x*.json)
list(APPEND _fw_model_files ${_fw_predictors})
foreach(_fw_scalar float double)
  set(_fw_dir ${CMAKE_CURRENT_BINARY_DIR}/firmware_fdi_${_fw_scalar})
  set(_fw_p ${_fw_dir}/${_fw_scalar}_)
  add_custom_command(
    OUTPUT ${_fw_p}fdi_tables.h ${_fw_p}fdi.cc ${_fw_p}fdi_c.h ${_fw_p}fdi_c.cc
    COMMAND $<TARGET_FILE:anfis> emit --models ${_fw_models} --fdi ${_fw_fdi} --out ${_fw_dir}
            --scalar ${_fw_scalar} --namespace anfis_fw_${_fw_scalar} --prefix ${_fw_scalar}_
            --c-interface --quiet
    DEPENDS anfis ${_fw_model_files} ${_fw_fdi}
    COMMENT "Generating the ${_fw_scalar} FDI and its C interface for the firmware"
    VERBATIM)
  add_library(firmware_fdi_${_fw_scalar} STATIC ${_fw_p}fdi.cc ${_fw_p}fdi_c.cc)
  target_include_directories(firmware_fdi_${_fw_scalar} PUBLIC ${_fw_dir})
  target_link_libraries(firmware_fdi_${_fw_scalar} PUBLIC anfis_runtime)
  target_compile_options(firmware_fdi_${_fw_scalar} PRIVATE
    ${ANFIS_WARNINGS} -Werror -fno-exceptions -fno-rtti)
  set(firmware_fdi_${_fw_scalar}_GENERATED_DIR ${_fw_dir})
endforeach()

# The traces: the fault scenarios of the validation spec with the generated double FDI in the loop.
add_executable(firmware_record_traces record_traces.cc)
target_link_libraries(firmware_record_traces PRIVATE
  firmware_fdi_double anfis_validation anfis_core)
target_include_directories(firmware_record_traces PRIVATE ${PROJECT_SOURCE_DIR}/firmware)
target_compile_options(firmware_record_traces PRIVATE ${ANFIS_WARNINGS})
set(_fw_trace_dir ${CMAKE_CURRENT_BINARY_DIR}/trace)
set(_fw_trace ${_fw_trace_dir}/fdi_trace_data.h)
set(_fw_trace_c ${_fw_trace_dir}/fdi_trace_data_c.h)
file(GLOB _fw_scenarios CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/models/scenarios/fdi/*.json)
add_custom_command(
  OUTPUT ${_fw_trace} ${_fw_trace_c}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_fw_trace_dir}
  COMMAND firmware_record_traces models/fdi-validation.json ${_fw_trace} ${_fw_trace_c}
  DEPENDS firmware_record_traces ${PROJECT_SOURCE_DIR}/models/fdi-validation.json ${_fw_scenarios}
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  COMMENT "Recording the closed-loop fault traces for the firmware"
  VERBATIM)
add_custom_target(firmware_trace_data DEPENDS ${_fw_trace} ${_fw_trace_c})

# The cross build. BUILD_ALWAYS: its own Ninja decides what the generated files changed.
set(_fw_build ${CMAKE_CURRENT_BINARY_DIR}/arm)
set(_fw_images)
foreach(_fw_scalar float double)
  foreach(_fw_image footprint trace c_example)
    list(APPEND _fw_images ${_fw_build}/fdi_${_fw_image}_${_fw_scalar}.elf)
  endforeach()
endforeach()
ExternalProject_Add(anfis_firmware
  SOURCE_DIR ${PROJECT_SOURCE_DIR}/firmware
  BINARY_DIR ${_fw_build}
  CMAKE_ARGS
    -DCMAKE_TOOLCHAIN_FILE=${PROJECT_SOURCE_DIR}/cmake/arm-none-eabi-cortex-m4f.cmake
    -DCMAKE_BUILD_TYPE=MinSizeRel
    -DANFIS_FW_RUNTIME_INCLUDE_DIR=${PROJECT_SOURCE_DIR}/runtime/include
    -DANFIS_FW_FLOAT_DIR=${firmware_fdi_float_GENERATED_DIR}
    -DANFIS_FW_DOUBLE_DIR=${firmware_fdi_double_GENERATED_DIR}
    -DANFIS_FW_TRACE_DIR=${_fw_trace_dir}
  BUILD_ALWAYS ON
  INSTALL_COMMAND ""
  BUILD_BYPRODUCTS ${_fw_images}
  DEPENDS firmware_fdi_float firmware_fdi_double firmware_trace_data)

# The link-time checks as tests too (the scripts the firmware build wrote beside each image).
foreach(_fw_elf IN LISTS _fw_images)
  get_filename_component(_fw_name ${_fw_elf} NAME_WE)
  add_test(NAME firmware_image_check_${_fw_name}
           COMMAND ${CMAKE_COMMAND} -P ${_fw_elf}.check.cmake)
endforeach()

# The QEMU run of the trace images against the host build of the same generated code.
anfis_add_test(firmware_qemu_trace_test SOURCES qemu_trace_test.cc
  DEPS firmware_fdi_float firmware_fdi_double)
target_include_directories(firmware_qemu_trace_test PRIVATE
  ${PROJECT_SOURCE_DIR}/firmware ${_fw_trace_dir})
target_compile_definitions(firmware_qemu_trace_test PRIVATE
  ANFIS_QEMU_ARM="${ANFIS_QEMU_ARM}" ANFIS_FW_BUILD_DIR="${_fw_build}")
add_dependencies(firmware_qemu_trace_test anfis_firmware firmware_trace_data)

# The host build over the same traces, for instruction counts of Step() (BENCHMARKS.md).
add_executable(firmware_host_trace_loop host_trace_loop.cc)
target_link_libraries(firmware_host_trace_loop PRIVATE firmware_fdi_float firmware_fdi_double)
target_include_directories(firmware_host_trace_loop PRIVATE
  ${PROJECT_SOURCE_DIR}/firmware ${_fw_trace_dir})
target_compile_options(firmware_host_trace_loop PRIVATE ${ANFIS_WARNINGS})
add_dependencies(firmware_host_trace_loop firmware_trace_data)

# The checks catch what they claim to: the probes of firmware/check_probe.c must fail them with
# the rule's message.
add_test(NAME firmware_image_check_rejects_heap
         COMMAND ${CMAKE_COMMAND} -P ${_fw_build}/fdi_probe_heap.elf.check.cmake)
set_tests_properties(firmware_image_check_rejects_heap PROPERTIES
  PASS_REGULAR_EXPRESSION "links forbidden symbols: .*malloc")
add_test(NAME firmware_image_check_rejects_recursion
         COMMAND ${CMAKE_COMMAND} -P ${_fw_build}/fdi_probe_recursion.elf.check.cmake)
set_tests_properties(firmware_image_check_rejects_recursion PROPERTIES
  PASS_REGULAR_EXPRESSION "recursion through anfis_fw_probe_root")
