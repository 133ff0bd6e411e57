anfis_add_test(trainer_structure_search_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/structure_search_test.cc
  DEPS anfis_trainer)
