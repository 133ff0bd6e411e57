# The open-loop excitation generator: random multi-level steps of u1 and u2 through the simulator.
anfis_add_library(anfis_plant_excitation
  SOURCES
    src/excitation.cc
  DEPS anfis_plant_sim)
