# Linearisation (eqs. (2)-(4)) and state-feedback design by pole placement.
anfis_add_library(anfis_plant_control
  SOURCES
    src/linearization.cc
    src/control_design.cc
  DEPS anfis_plant_model anfis_runtime Eigen3::Eigen)
