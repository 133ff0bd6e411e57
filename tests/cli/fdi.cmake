# The FDI subcommands end to end (validate, emit, calibrate): exit codes, files written, atomicity.
anfis_add_test(cli_fdi_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/fdi_cli_test.cc DEPS anfis_core)
target_compile_definitions(cli_fdi_test PRIVATE ANFIS_CLI="$<TARGET_FILE:anfis>")
add_dependencies(cli_fdi_test anfis)
