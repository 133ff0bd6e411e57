# The physics (eq. (1), parameters, steady states).
anfis_add_library(anfis_plant_model
  SOURCES
    src/plant_parameters.cc
    src/three_tank_model.cc
  DEPS anfis_core Eigen3::Eigen)

# Further plant libraries, one fragment each (simulation, control design, excitation).
include(${CMAKE_CURRENT_SOURCE_DIR}/control.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/sim.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/excitation.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/fdi.cmake OPTIONAL)
target_sources(anfis_plant_validation PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src/fault_free_day.cc)
