# The code generator: observer models + FDI configuration -> C++ data tables (emitter.h), the C
# interface over them (c_interface.h), and one model -> C++ data tables (model_emitter.h).
anfis_add_library(anfis_codegen
  SOURCES src/emitter.cc src/c_interface.cc src/model_emitter.cc
  DEPS anfis_core)
