# Trainer benchmarks (bench/trainer_bench.cc): Mackey-Glass accuracy and speed, scaling in N.
if(TARGET anfis_trainer)
  add_executable(anfis_bench_trainer ${CMAKE_CURRENT_SOURCE_DIR}/trainer_bench.cc)
  target_link_libraries(anfis_bench_trainer PRIVATE anfis_trainer benchmark::benchmark)
  anfis_target_defaults(anfis_bench_trainer)
endif()
