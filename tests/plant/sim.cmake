# The simulated rig, scenario files and closed-loop behaviour (plant/sim.cmake).
anfis_add_test(plant_simulator_test SOURCES simulator_test.cc DEPS anfis_plant_sim)
anfis_add_test(plant_scenario_test SOURCES scenario_test.cc DEPS anfis_plant_sim)
anfis_add_test(plant_closed_loop_test SOURCES closed_loop_test.cc DEPS anfis_plant_sim)
