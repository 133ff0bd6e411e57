anfis_add_test(trainer_output_error_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/output_error_test.cc
  DEPS anfis_trainer)
