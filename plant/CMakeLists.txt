# The three-tank plant (docs/architecture.md), four libraries from the physics up.
# The physics: eq. (1), parameters, steady states.
anfis_add_library(anfis_plant_model
  SOURCES
    src/plant_parameters.cc
    src/three_tank_model.cc
  DEPS anfis_core Eigen3::Eigen)
# Linearisation (eqs. (2)-(4)) and state-feedback design by pole placement.
anfis_add_library(anfis_plant_control
  SOURCES
    src/linearization.cc
    src/control_design.cc
  DEPS anfis_plant_model anfis_runtime Eigen3::Eigen)
# The simulated rig (valves, faults, sensors, volume ledger) and JSON scenarios (read, written,
# run in closed loop).
anfis_add_library(anfis_plant_sim
  SOURCES
    src/simulator.cc
    src/scenario.cc
    src/scenario_writer.cc
  DEPS anfis_plant_model anfis_plant_control)
# The open-loop excitation generator: random multi-level steps of u1 and u2 through the simulator.
anfis_add_library(anfis_plant_excitation
  SOURCES
    src/excitation.cc
  DEPS anfis_plant_sim)
