# Cross-checks with the real tools (issue 5 section 2): fuzzylite 6.0 through its C++ API, GNU
# Octave's fuzzy-logic-toolkit through octave-cli (both found at configure time, CMakeLists.txt),
# the MATLAB-style fixture against MATLAB's formulas, and the observers' round trips on rig data.
# The suites share crosscheck_cases.h and tests/support/random_models.h.
anfis_add_test(interop_fuzzylite_crosscheck_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/fuzzylite_crosscheck_test.cc
  DEPS anfis_core PkgConfig::FUZZYLITE)
anfis_add_test(interop_octave_crosscheck_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/octave_crosscheck_test.cc
  DEPS anfis_core)
target_compile_definitions(interop_octave_crosscheck_test PRIVATE ANFIS_OCTAVE="${ANFIS_OCTAVE}")
anfis_add_test(interop_matlab_fixture_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/matlab_fixture_test.cc
  DEPS anfis_core)
anfis_add_test(interop_round_trip_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/round_trip_test.cc
  DEPS anfis_core)
foreach(t interop_fuzzylite_crosscheck_test interop_octave_crosscheck_test interop_round_trip_test)
  target_link_libraries(${t} PRIVATE anfis_test_support)
endforeach()
