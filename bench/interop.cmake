# Runtime against fuzzylite (bench/interop_bench.cc, issue 5 section 3): fuzzylite 6.0, the
# interpreter, the generated code of the committed 3-input, 20-rule scatter model in double and
# float (emitted here by `anfis emit --model`, compiled the firmware way) and a fused loop.
if(TARGET anfis)
  include(${PROJECT_SOURCE_DIR}/cmake/AnfisGenerated.cmake)
  set(_interop_model ${PROJECT_SOURCE_DIR}/models/examples/mackey_glass_scatter20.json)
  anfis_generated_model(anfis_bench_interop_double SCALAR double NAMESPACE bench_mg PREFIX mg_
    MODEL ${_interop_model})
  anfis_generated_model(anfis_bench_interop_float SCALAR float NAMESPACE bench_mg_float
    PREFIX mg_float_ MODEL ${_interop_model})
  add_executable(anfis_bench_interop ${CMAKE_CURRENT_SOURCE_DIR}/interop_bench.cc)
  target_link_libraries(anfis_bench_interop PRIVATE anfis_bench_interop_double
    anfis_bench_interop_float anfis_core PkgConfig::FUZZYLITE benchmark::benchmark)
  anfis_target_defaults(anfis_bench_interop)
endif()
