# The learning engine: data sets, initialisation (grid, subtractive clustering), blocked least
# squares, Ceres / Jang premise steps, the hybrid loop, output-error refinement and the NLopt
# structure search. Ceres and NLopt stay in src/.
find_package(Threads REQUIRED)
anfis_add_library(anfis_trainer
  SOURCES
    src/dataset.cc
    src/initialization.cc
    src/least_squares.cc
    src/premise.cc
    src/hybrid_trainer.cc
    src/observer_training.cc
    src/output_error.cc
    src/structure_search.cc
  DEPS anfis_core anfis_runtime Eigen3::Eigen)
target_link_libraries(anfis_trainer PRIVATE Ceres::ceres NLopt::nlopt Threads::Threads)
