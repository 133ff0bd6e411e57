# FDI step benchmark (bench/fdi_bench.cc): the generated code (double and float, emitted here from
# models/ by the anfis binary), the interpreter and the ideal loop, side by side.
if(TARGET anfis AND TARGET anfis_plant_fdi)
  set(_fdi_gen ${CMAKE_CURRENT_BINARY_DIR}/fdi_generated)
  file(GLOB _fdi_models ${PROJECT_SOURCE_DIR}/models/observers/x*.json)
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
  add_executable(anfis_bench_fdi ${CMAKE_CURRENT_SOURCE_DIR}/fdi_bench.cc
                                 ${_fdi_gen}/fdi.cc ${_fdi_gen}/float_fdi.cc)
  target_include_directories(anfis_bench_fdi PRIVATE ${_fdi_gen})
  target_link_libraries(anfis_bench_fdi PRIVATE anfis_plant_fdi anfis_core benchmark::benchmark)
  anfis_target_defaults(anfis_bench_fdi)
endif()
