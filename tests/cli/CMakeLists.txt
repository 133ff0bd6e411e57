# End-to-end tests of the `anfis` binary: exit codes, error messages, files written.
anfis_add_test(cli_test SOURCES cli_test.cc DEPS anfis_core)
target_compile_definitions(cli_test PRIVATE ANFIS_CLI="$<TARGET_FILE:anfis>")
add_dependencies(cli_test anfis)
include(${CMAKE_CURRENT_SOURCE_DIR}/fdi.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/exchange.cmake OPTIONAL)
