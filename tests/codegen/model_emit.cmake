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
anfis_add_test(codegen_emit_model_cli_test SOURCES emit_model_cli_test.cc DEPS anfis_core)
target_compile_definitions(codegen_emit_model_cli_test PRIVATE ANFIS_CLI="$<TARGET_FILE:anfis>")
target_include_directories(codegen_emit_model_cli_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/cli)
add_dependencies(codegen_emit_model_cli_test anfis)
