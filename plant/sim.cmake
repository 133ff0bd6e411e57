# The simulated rig (valves, faults, sensors, volume ledger) and JSON scenarios run in closed loop.
anfis_add_library(anfis_plant_sim
  SOURCES
    src/simulator.cc
    src/scenario.cc
  DEPS anfis_plant_model anfis_plant_control)
