# The code generator: observer models + FDI configuration -> C++ data tables (emitter.h).
anfis_add_library(anfis_codegen
  SOURCES src/emitter.cc
  DEPS anfis_core)
