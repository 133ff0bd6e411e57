# The host-side model (core/): one suite per concept.
# util/: the one number formatter (locale-independent, round trips); the JSON cursor (errors
# with the JSON pointer).
anfis_add_test(core_number_format_test SOURCES number_format_test.cc DEPS anfis_core)
anfis_add_test(core_json_cursor_test SOURCES json_cursor_test.cc DEPS anfis_core anfis_test_support)
# model/: the ANFIS model type and its JSON format; observer specs, series-parallel data and
# free-run evaluation.
anfis_add_test(core_model_json_test SOURCES model_json_test.cc DEPS anfis_core anfis_test_support)
anfis_add_test(core_observer_test SOURCES observer_test.cc DEPS anfis_core)
# log/: rig logs, their JSON sidecar, numeric tables.
anfis_add_test(core_log_test SOURCES log_test.cc DEPS anfis_core)
anfis_add_test(core_sidecar_test SOURCES sidecar_test.cc DEPS anfis_core)
anfis_add_test(core_table_test SOURCES table_test.cc DEPS anfis_core)
# fdi/: the FDI configuration (fdi_config.h) and the host observer set (fdi_observers.h): round
# trips, errors with the JSON pointer, observer slot checks.
anfis_add_test(core_fdi_config_test SOURCES fdi_config_test.cc DEPS anfis_core)
# imex/: MATLAB .fis and fuzzylite FLL import and export, the static model they share.
anfis_add_test(core_imex_fll_test SOURCES imex_fll_test.cc DEPS anfis_core anfis_test_support)
anfis_add_test(core_imex_fis_test SOURCES imex_fis_test.cc DEPS anfis_core anfis_test_support)
anfis_add_test(core_imex_static_model_test SOURCES imex_static_model_test.cc
  DEPS anfis_core anfis_test_support)
