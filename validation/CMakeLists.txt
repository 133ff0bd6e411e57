# The FDI in closed loop with the simulated plant (docs/architecture.md): the loop and its trace,
# validation specs, calibration, random fault-free days, the host interpreter's factories.
anfis_add_library(anfis_validation
  SOURCES
    src/fdi_loop.cc
    src/fdi_validation.cc
    src/validation_spec.cc
    src/fdi_calibration.cc
    src/fault_free_day.cc
  DEPS anfis_plant_sim anfis_report anfis_core anfis_runtime)
