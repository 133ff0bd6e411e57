# The FDI in closed loop with the simulated rig (validation/): the loop, the validator and the
# calibration over the committed observers; the random fault-free days and the validator's
# random_days campaign.
anfis_add_test(validation_fdi_loop_test SOURCES fdi_loop_test.cc
  DEPS anfis_validation anfis_test_support)
anfis_add_test(validation_fault_free_day_test SOURCES fault_free_day_test.cc
  DEPS anfis_validation anfis_test_support)
