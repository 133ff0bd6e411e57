# anfis export / import end to end: .fis and .fll out and back, through emit, bad input.
anfis_add_test(cli_exchange_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/exchange_cli_test.cc
  DEPS anfis_core)
target_compile_definitions(cli_exchange_test PRIVATE ANFIS_CLI="$<TARGET_FILE:anfis>")
add_dependencies(cli_exchange_test anfis)
