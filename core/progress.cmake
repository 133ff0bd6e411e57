# Progress output and summary tables (progress.h), pictures with gnuplot (plot.h).
target_sources(anfis_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/src/progress.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/src/plot.cc)
