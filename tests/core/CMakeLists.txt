# The one number formatter (core/include/anfis/core/number_format.h).
anfis_add_test(core_number_format_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/number_format_test.cc
  DEPS anfis_core)
include(${CMAKE_CURRENT_SOURCE_DIR}/log.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/model.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/observer.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/progress.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/fdi.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/imex.cmake OPTIONAL)
