# End-to-end tests of the `anfis` binary: exit codes, error messages, files written.
anfis_add_test(cli_test SOURCES cli_test.cc DEPS anfis_core anfis_test_support)
# The FDI subcommands (validate, emit, calibrate): exit codes, files written, atomicity.
anfis_add_test(cli_fdi_test SOURCES fdi_cli_test.cc DEPS anfis_core anfis_test_support)
# anfis export / import: .fis and .fll out and back, through emit, bad input.
anfis_add_test(cli_exchange_test SOURCES exchange_cli_test.cc DEPS anfis_core anfis_test_support)
# anfis campaign: emit, run, shards and merge, generated code, bad input.
anfis_add_test(cli_campaign_test SOURCES campaign_cli_test.cc DEPS anfis_core anfis_test_support)
foreach(_cli_test cli_test cli_fdi_test cli_exchange_test cli_campaign_test)
  target_compile_definitions(${_cli_test} PRIVATE ANFIS_CLI="$<TARGET_FILE:anfis>")
  add_dependencies(${_cli_test} anfis)
endforeach()
