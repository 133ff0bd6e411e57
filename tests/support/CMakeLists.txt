# What the test suites share (docs/architecture.md): `anfis_test_support`, the header-only fixtures
# (error expectations, scratch folders, the CLI runner, random models), and `anfis_test_heap`, the
# heap counter (heap_counter.h), an object library so that its replaced operator new is always
# linked, with the link options that wrap malloc, calloc and realloc.
add_library(anfis_test_support INTERFACE)
target_include_directories(anfis_test_support INTERFACE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(anfis_test_support INTERFACE anfis_core GTest::gtest)

add_library(anfis_test_heap OBJECT heap_counter.cc)
target_include_directories(anfis_test_heap PUBLIC ${PROJECT_SOURCE_DIR}/tests)
target_compile_options(anfis_test_heap PRIVATE ${ANFIS_WARNINGS})
target_link_options(anfis_test_heap INTERFACE
  -Wl,--wrap=malloc -Wl,--wrap=calloc -Wl,--wrap=realloc)
