# The FDI configuration file (core/fdi_config.h) and the host observer set (core/fdi_observers.h):
# round trips, errors with the JSON pointer, observer slot checks.
anfis_add_test(core_fdi_config_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/fdi_config_test.cc
  DEPS anfis_core)
