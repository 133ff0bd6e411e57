# Header-only, freestanding C++17: no heap, no exceptions, no RTTI, no iostream, no third-party
# headers. It must later compile for a microcontroller.
add_library(anfis_runtime INTERFACE)
target_include_directories(anfis_runtime INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(anfis_runtime INTERFACE cxx_std_17)
