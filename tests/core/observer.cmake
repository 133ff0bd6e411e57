# Observer specs, series-parallel data and free-run evaluation (core/observer.cmake), and tables.
anfis_add_test(core_observer_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/observer_test.cc
  DEPS anfis_core)
anfis_add_test(core_table_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/table_test.cc
  DEPS anfis_core)
