anfis_add_test(core_log_test SOURCES log_test.cc DEPS anfis_core)
anfis_add_test(core_json_cursor_test SOURCES json_cursor_test.cc DEPS anfis_core)
anfis_add_test(core_sidecar_test SOURCES sidecar_test.cc DEPS anfis_core)
