# The FDI runtime in closed loop with the simulated rig (fdi_loop.h).
anfis_add_library(anfis_plant_fdi
  SOURCES src/fdi_loop.cc
  DEPS anfis_plant_sim)
anfis_add_library(anfis_plant_validation
  SOURCES src/fdi_validation.cc src/fdi_calibration.cc
  DEPS anfis_plant_fdi)
