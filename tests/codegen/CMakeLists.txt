# The code generator (codegen/, `anfis emit`) and the code it generates, built the way firmware
# builds it (cmake/AnfisGenerated.cmake): a double and a float build of the default models,
# regenerated whenever the models, the FDI configuration or the tool change.

set(_anfis_models ${PROJECT_SOURCE_DIR}/models/observers)
set(_anfis_fdi ${PROJECT_SOURCE_DIR}/models/fdi.json)
# The double build is the golden one (tests/golden/): default namespace, no prefix.
anfis_generated_fdi(codegen_fdi_double SCALAR double NAMESPACE anfis_fdi
  MODELS ${_anfis_models} FDI ${_anfis_fdi})
# The float build: its own namespace and file names, so one test can include both.
anfis_generated_fdi(codegen_fdi_float SCALAR float NAMESPACE anfis_fdi_float PREFIX float_
  MODELS ${_anfis_models} FDI ${_anfis_fdi})

# Text of the generated files: golden files, determinism, banner, hash, round trips, errors.
anfis_add_test(codegen_emitter_test SOURCES emitter_test.cc DEPS anfis_codegen anfis_core)
target_compile_definitions(codegen_emitter_test PRIVATE
  ANFIS_GENERATED_DOUBLE_DIR="${codegen_fdi_double_GENERATED_DIR}")
add_dependencies(codegen_emitter_test codegen_fdi_double)

# `anfis emit` end to end: exit codes, messages, nothing written on errors.
anfis_add_test(codegen_emit_cli_test SOURCES emit_cli_test.cc DEPS anfis_core anfis_test_support)
target_compile_definitions(codegen_emit_cli_test PRIVATE ANFIS_CLI="$<TARGET_FILE:anfis>")
add_dependencies(codegen_emit_cli_test anfis)

# The compiled tables against the JSON models and the interpreter; footprint.
anfis_add_test(codegen_generated_tables_test SOURCES generated_tables_test.cc
  DEPS codegen_fdi_double codegen_fdi_float anfis_codegen anfis_core)

# The generated FDI in closed loop against the host interpreter (double and float).
anfis_add_test(codegen_generated_loop_test SOURCES generated_loop_test.cc
  DEPS codegen_fdi_double codegen_fdi_float anfis_validation anfis_core)

# Heap use of the generated FDI (tests/support/heap_counter.h) and finite outputs for any finite
# input.
anfis_add_test(codegen_generated_heap_test SOURCES generated_heap_test.cc
  DEPS codegen_fdi_double codegen_fdi_float anfis_validation anfis_core anfis_test_heap)

# The validation spec with the generated FDI in the loop (not the interpreter), double and float:
# every pass criterion of models/fdi-validation.json (and of models/fdi-sensor-then-valve.json)
# applies to the compiled firmware code.
add_executable(codegen_validate_generated validate_generated.cc)
target_link_libraries(codegen_validate_generated PRIVATE
  codegen_fdi_double codegen_fdi_float anfis_validation anfis_core)
target_compile_options(codegen_validate_generated PRIVATE ${ANFIS_WARNINGS})
foreach(_anfis_scalar double float)
  add_test(NAME fdi_closed_loop_validation_generated_${_anfis_scalar}
           COMMAND codegen_validate_generated models/fdi-validation.json ${_anfis_scalar}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  add_test(NAME fdi_sensor_then_valve_generated_${_anfis_scalar}
           COMMAND codegen_validate_generated models/fdi-sensor-then-valve.json ${_anfis_scalar}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endforeach()

# One model (`anfis emit --model`), compiled and compared with the interpreter.
# Single-model code generation (codegen/model_emitter.h, `anfis emit --model`): a committed
# observer (x23, scatter, 7 regressors) and a static grid model, each compiled in double and float
# the way firmware compiles it (cmake/AnfisGenerated.cmake: -Werror -fno-exceptions -fno-rtti).
# The double x23 build is the golden one (tests/golden/x23_model.h): namespace anfis_model.
anfis_generated_model(codegen_model_x23_double SCALAR double NAMESPACE anfis_model PREFIX x23_
  MODEL ${PROJECT_SOURCE_DIR}/models/observers/x23.json)
anfis_generated_model(codegen_model_x23_float SCALAR float NAMESPACE gen_x23_float
  PREFIX x23_float_ MODEL ${PROJECT_SOURCE_DIR}/models/observers/x23.json)
anfis_generated_model(codegen_model_static_double SCALAR double NAMESPACE gen_static
  PREFIX static_ MODEL ${PROJECT_SOURCE_DIR}/models/examples/static_grid.json)
anfis_generated_model(codegen_model_static_float SCALAR float NAMESPACE gen_static_float
  PREFIX static_float_ MODEL ${PROJECT_SOURCE_DIR}/models/examples/static_grid.json)

# The text of EmitModel: golden copy, determinism, banner and hash, exact round trips, the
# choice of forward pass, errors of bad options and bad models.
anfis_add_test(codegen_model_emitter_test SOURCES model_emitter_test.cc
  DEPS anfis_codegen anfis_core)

# The compiled code against the interpreter (AnfisModel::Evaluate) on rig-log inputs and random
# ones, double and float; the compiled header is the emitter's text; the footprint.
anfis_add_test(codegen_generated_model_test SOURCES generated_model_test.cc
  DEPS codegen_model_x23_double codegen_model_x23_float codegen_model_static_double
       codegen_model_static_float anfis_codegen anfis_core)
target_compile_definitions(codegen_generated_model_test PRIVATE
  ANFIS_GENERATED_X23_DIR="${codegen_model_x23_double_GENERATED_DIR}"
  ANFIS_GENERATED_X23_FLOAT_DIR="${codegen_model_x23_float_GENERATED_DIR}"
  ANFIS_GENERATED_STATIC_DIR="${codegen_model_static_double_GENERATED_DIR}"
  ANFIS_GENERATED_STATIC_FLOAT_DIR="${codegen_model_static_float_GENERATED_DIR}")

# `anfis emit --model` end to end: exit codes, messages, nothing written on errors.
anfis_add_test(codegen_emit_model_cli_test SOURCES emit_model_cli_test.cc
  DEPS anfis_core anfis_test_support)
target_compile_definitions(codegen_emit_model_cli_test PRIVATE ANFIS_CLI="$<TARGET_FILE:anfis>")
add_dependencies(codegen_emit_model_cli_test anfis)
