include(${CMAKE_CURRENT_SOURCE_DIR}/control.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/sugeno.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/gradient.cmake OPTIONAL)
