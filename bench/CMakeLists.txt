# Benchmarks and peer comparisons (BENCHMARKS.md reports them with the command, machine and date).

# The simulated rig: one RK4 step and whole scenarios.
add_executable(anfis_bench_plant plant_bench.cc)
target_link_libraries(anfis_bench_plant PRIVATE anfis_plant_sim benchmark::benchmark)
anfis_target_defaults(anfis_bench_plant)

# Trainer benchmarks (trainer_bench.cc): Mackey-Glass accuracy and speed, scaling in N.
add_executable(anfis_bench_trainer trainer_bench.cc)
target_link_libraries(anfis_bench_trainer PRIVATE anfis_trainer benchmark::benchmark)
anfis_target_defaults(anfis_bench_trainer)

# FDI step benchmark (fdi_bench.cc): the generated code (double and float, emitted here from
# models/ by the anfis binary), the interpreter and the ideal loop, side by side.
set(_fdi_gen ${CMAKE_CURRENT_BINARY_DIR}/fdi_generated)
file(GLOB _fdi_models ${PROJECT_SOURCE_DIR}/models/observers/x*.json
  ${PROJECT_SOURCE_DIR}/models/observers/one-step/x*.json)
add_custom_command(
  OUTPUT ${_fdi_gen}/fdi_tables.h ${_fdi_gen}/fdi.cc ${_fdi_gen}/float_fdi_tables.h
         ${_fdi_gen}/float_fdi.cc
  COMMAND $<TARGET_FILE:anfis> emit --models models/observers --fdi models/fdi.json
          --out ${_fdi_gen} --quiet
  COMMAND $<TARGET_FILE:anfis> emit --models models/observers --fdi models/fdi.json
          --out ${_fdi_gen} --scalar float --namespace anfis_fdi_float --prefix float_ --quiet
  DEPENDS anfis ${_fdi_models} ${PROJECT_SOURCE_DIR}/models/fdi.json
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  COMMENT "anfis emit (benchmark copy)")
# The generated .cc files hold the explicit instantiations their headers declare extern.
add_executable(anfis_bench_fdi fdi_bench.cc ${_fdi_gen}/fdi.cc ${_fdi_gen}/float_fdi.cc)
target_include_directories(anfis_bench_fdi PRIVATE ${_fdi_gen})
target_link_libraries(anfis_bench_fdi PRIVATE anfis_validation anfis_core benchmark::benchmark)
anfis_target_defaults(anfis_bench_fdi)

# Runtime against fuzzylite (interop_bench.cc, issue 5 section 3): fuzzylite 6.0, the interpreter,
# the generated code of the committed 3-input, 20-rule scatter model in double and float (emitted
# here by `anfis emit --model`, compiled the firmware way) and a fused loop.
set(_interop_model ${PROJECT_SOURCE_DIR}/models/examples/mackey_glass_scatter20.json)
anfis_generated_model(anfis_bench_interop_double SCALAR double NAMESPACE bench_mg PREFIX mg_
  MODEL ${_interop_model})
anfis_generated_model(anfis_bench_interop_float SCALAR float NAMESPACE bench_mg_float
  PREFIX mg_float_ MODEL ${_interop_model})
add_executable(anfis_bench_interop interop_bench.cc)
target_link_libraries(anfis_bench_interop PRIVATE anfis_bench_interop_double
  anfis_bench_interop_float anfis_core PkgConfig::FUZZYLITE benchmark::benchmark)
anfis_target_defaults(anfis_bench_interop)
