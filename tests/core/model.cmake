# The ANFIS model type and its JSON file format (core/model.cmake).
anfis_add_test(core_model_json_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/model_json_test.cc
  DEPS anfis_core)
