# Observer specs, series-parallel data, free-run evaluation and numeric tables
# (observer_data.h, observer_eval.h, table.h), part of anfis_core.
target_sources(anfis_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/src/observer_data.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/src/observer_eval.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/src/table.cc)
