include(${CMAKE_CURRENT_SOURCE_DIR}/log.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/model.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/observer.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/progress.cmake OPTIONAL)
