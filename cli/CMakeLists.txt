add_executable(anfis
  main.cc
  operating_point_options.cc
  steady_state.cc
  linearize.cc
  simulate.cc
  excite.cc
  plot.cc
  fit.cc
  train.cc
  search.cc
  observer_job.cc
  accept.cc
  validate.cc
  campaign.cc
  emit.cc
  calibrate.cc
  eval.cc
  exchange.cc)
target_include_directories(anfis PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(anfis PRIVATE anfis_trainer anfis_codegen anfis_plant_excitation anfis_validation
                                     anfis_report anfis_plant_sim anfis_plant_control
                                     anfis_plant_model anfis_core CLI11::CLI11)
anfis_target_defaults(anfis)
