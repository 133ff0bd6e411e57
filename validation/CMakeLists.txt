# The FDI in closed loop with the simulated plant (docs/architecture.md): the loop and its trace,
# validation specs, calibration, random fault-free days, the evaluation campaign, the host
# interpreter's factories and the generated code loaded for a campaign.
anfis_add_library(anfis_validation
  SOURCES
    src/fdi_loop.cc
    src/fdi_validation.cc
    src/validation_spec.cc
    src/fdi_calibration.cc
    src/fault_free_day.cc
    src/campaign_spec.cc
    src/campaign_scenario.cc
    src/campaign_run.cc
    src/campaign_results.cc
    src/campaign_report.cc
    src/campaign_html.cc
    src/campaign_worst.cc
    src/noise_bound.cc
    src/identification_bound.cc
    src/generated_fdi.cc
  DEPS anfis_plant_sim anfis_codegen anfis_report anfis_core anfis_runtime)
find_package(Threads REQUIRED)
target_link_libraries(anfis_validation PRIVATE NLopt::nlopt Threads::Threads ${CMAKE_DL_LIBS})
# The generated code of `anfis campaign --generated` is compiled against these runtime headers.
set_source_files_properties(src/generated_fdi.cc PROPERTIES COMPILE_DEFINITIONS
  "ANFIS_RUNTIME_INCLUDE_DIR=\"${PROJECT_SOURCE_DIR}/runtime/include\"")
