# Exchange formats (issue 5): the static model the formats share, MATLAB .fis, fuzzylite FLL.
target_sources(anfis_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/src/imex/static_model.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/src/imex/fll_format.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/src/imex/fis_format.cc)
