anfis_add_library(anfis_plant
  SOURCES
    src/plant_parameters.cc
    src/three_tank_model.cc
  DEPS anfis_core Eigen3::Eigen)
