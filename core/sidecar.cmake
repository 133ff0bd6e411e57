# The JSON sidecar of rig logs (core/include/anfis/core/log_sidecar.h), part of anfis_core.
target_sources(anfis_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src/log_sidecar.cc)
