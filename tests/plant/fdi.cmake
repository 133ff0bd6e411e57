# The FDI in closed loop with the simulated rig, the validator and the calibration
# (plant/fdi_loop.h, fdi_validation.h, fdi_calibration.h) over the committed observers.
anfis_add_test(plant_fdi_loop_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/fdi_loop_test.cc
  DEPS anfis_plant_validation)
