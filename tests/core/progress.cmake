# Progress output and summary tables; gnuplot pictures (core/progress.cmake).
anfis_add_test(core_progress_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/progress_test.cc
  DEPS anfis_core)
anfis_add_test(core_plot_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/plot_test.cc
  DEPS anfis_core)
