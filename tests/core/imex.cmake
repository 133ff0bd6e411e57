# Exchange formats (core/imex.cmake): MATLAB .fis and fuzzylite FLL import and export.
anfis_add_test(core_imex_fll_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/imex_fll_test.cc
  DEPS anfis_core)
anfis_add_test(core_imex_fis_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/imex_fis_test.cc
  DEPS anfis_core)
anfis_add_test(core_imex_static_model_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/imex_static_model_test.cc
  DEPS anfis_core)
