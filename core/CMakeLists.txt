anfis_add_library(anfis_core
  SOURCES
    src/atomic_file.cc
    src/error.cc
    src/json_cursor.cc
    src/log.cc
    src/number_format.cc
    src/random.cc
    src/version.cc
  DEPS anfis_runtime nlohmann_json::nlohmann_json)
target_compile_definitions(anfis_core PRIVATE ANFIS_VERSION="${PROJECT_VERSION}")

# Further core sources, one fragment each (ANFIS model format, log sidecar).
include(${CMAKE_CURRENT_SOURCE_DIR}/model.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/sidecar.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/observer.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/progress.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/fdi.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/imex.cmake OPTIONAL)
