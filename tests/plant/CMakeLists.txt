# The plant (plant/): steady states, linearisation and control design, the simulated rig,
# scenario files, closed-loop behaviour, the open-loop excitation.
anfis_add_test(plant_steady_state_test SOURCES steady_state_test.cc DEPS anfis_plant_model)
anfis_add_test(plant_linearization_test SOURCES linearization_test.cc DEPS anfis_plant_control)
anfis_add_test(plant_control_design_test SOURCES control_design_test.cc DEPS anfis_plant_control)
anfis_add_test(plant_simulator_test SOURCES simulator_test.cc DEPS anfis_plant_sim)
anfis_add_test(plant_scenario_test SOURCES scenario_test.cc DEPS anfis_plant_sim)
anfis_add_test(plant_scenario_writer_test SOURCES scenario_writer_test.cc
  DEPS anfis_plant_sim anfis_test_support)
anfis_add_test(plant_closed_loop_test SOURCES closed_loop_test.cc DEPS anfis_plant_sim)
anfis_add_test(plant_excitation_test SOURCES excitation_test.cc DEPS anfis_plant_excitation)
