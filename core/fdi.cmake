# The FDI configuration (models/fdi.json) and the host interpreter's observer tables
# (fdi_config.h, fdi_observers.h), part of anfis_core.
target_sources(anfis_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/src/fdi_config.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/src/fdi_observers.cc)
