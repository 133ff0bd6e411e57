anfis_add_test(plant_steady_state_test SOURCES steady_state_test.cc DEPS anfis_plant_model)
include(${CMAKE_CURRENT_SOURCE_DIR}/control.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/sim.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/excitation.cmake OPTIONAL)
