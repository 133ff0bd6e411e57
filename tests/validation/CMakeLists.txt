# The FDI in closed loop with the simulated rig (validation/): the loop, the validator and the
# calibration over the committed observers; the random fault-free days and the validator's
# random_days campaign.
anfis_add_test(validation_fdi_loop_test SOURCES fdi_loop_test.cc
  DEPS anfis_validation anfis_test_support)
anfis_add_test(validation_fault_free_day_test SOURCES fault_free_day_test.cc
  DEPS anfis_validation anfis_test_support)
# The evaluation campaign: spec, draws, runs, threads and shards, results and merge, report.
anfis_add_test(validation_campaign_test SOURCES campaign_test.cc
  DEPS anfis_validation anfis_test_support)

# The CI campaign (models/campaigns/ci.json) against its regression bounds, and the same campaign
# in two shards on two local GNU parallel workers, merged: the report must be the unsharded one's
# byte for byte (scripts/campaign-shards.sh).
set(_campaign_out ${PROJECT_BINARY_DIR}/campaign-ci)
add_test(NAME campaign_ci
  COMMAND ${CMAKE_COMMAND} -E env CI=true $<TARGET_FILE:anfis> campaign
          --spec models/campaigns/ci.json -j 2 -o ${_campaign_out}/ci.jsonl
          --report ${_campaign_out}/ci.md --html ${_campaign_out}/ci.html
          --junit ${_campaign_out}/ci.xml
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
add_test(NAME campaign_ci_output_dir COMMAND ${CMAKE_COMMAND} -E make_directory ${_campaign_out})
set_tests_properties(campaign_ci_output_dir PROPERTIES FIXTURES_SETUP campaign_ci_dir)
set_tests_properties(campaign_ci PROPERTIES FIXTURES_REQUIRED campaign_ci_dir
  FIXTURES_SETUP campaign_ci_report RUN_SERIAL TRUE)
add_test(NAME campaign_ci_sharded_gnu_parallel
  COMMAND scripts/campaign-shards.sh $<TARGET_FILE:anfis> models/campaigns/ci.json 2
          ${_campaign_out}/shards ${_campaign_out}/ci.md
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(campaign_ci_sharded_gnu_parallel PROPERTIES
  FIXTURES_REQUIRED campaign_ci_report RUN_SERIAL TRUE)
# The noise limit of detection: quantile, sigma, the signature's first crossing, campaign runs.
anfis_add_test(validation_noise_bound_test SOURCES noise_bound_test.cc
  DEPS anfis_validation anfis_test_support)
# The disturbance limit of identification: the largest drain, the separation from a bounded step,
# the paper's scenarios (campaign runs: validation_noise_bound_test).
anfis_add_test(validation_identification_bound_test SOURCES identification_bound_test.cc
  DEPS anfis_validation anfis_test_support)
