# The ANFIS model type (anfis_model.h) and its JSON file format (model_json.h).
target_sources(anfis_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/src/anfis_model.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/src/model_json.cc)
