target_sources(anfis_trainer PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src/structure_search.cc)
