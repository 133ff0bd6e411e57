# The learning engine (issue 3): data sets, initialisation (grid, subtractive clustering), blocked
# least squares, Ceres / Jang premise steps and the hybrid loop. Ceres and NLopt stay in src/.
find_package(Threads REQUIRED)
anfis_add_library(anfis_trainer
  SOURCES
    src/dataset.cc
    src/initialization.cc
    src/least_squares.cc
    src/premise.cc
    src/hybrid_trainer.cc
    src/observer_training.cc
  DEPS anfis_core anfis_runtime Eigen3::Eigen)
target_link_libraries(anfis_trainer PRIVATE Ceres::ceres NLopt::nlopt Threads::Threads)
# Per-concern fragments: output-error refinement, structure search (NLopt).
include(${CMAKE_CURRENT_SOURCE_DIR}/output_error.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/search.cmake OPTIONAL)
