# Trainer tests: the learning engine (trainer/), and the Mackey-Glass accuracy bound.
anfis_add_test(trainer_least_squares_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/least_squares_test.cc
  DEPS anfis_trainer)
anfis_add_test(trainer_initialization_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/initialization_test.cc
  DEPS anfis_trainer)
anfis_add_test(trainer_hybrid_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/hybrid_trainer_test.cc
  DEPS anfis_trainer)
anfis_add_test(trainer_mackey_glass_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/mackey_glass_test.cc
  DEPS anfis_trainer)
include(${CMAKE_CURRENT_SOURCE_DIR}/output_error.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/search.cmake OPTIONAL)
