# Shared build settings and the one-line test registration helper.

set(ANFIS_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(ANFIS_WERROR)
  list(APPEND ANFIS_WARNINGS -Werror)
endif()

if(ANFIS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# anfis_target_defaults(<target>): warnings and the project-wide definitions.
function(anfis_target_defaults target)
  target_compile_options(${target} PRIVATE ${ANFIS_WARNINGS})
endfunction()

# anfis_add_library(<name> SOURCES ... DEPS ...): a module library with its public headers in
# <module>/include and its implementation in <module>/src.
function(anfis_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(${name} PUBLIC ${ARG_DEPS})
  anfis_target_defaults(${name})
endfunction()

# anfis_add_test(<name> SOURCES ... DEPS ...): one GoogleTest suite, registered with CTest.
# Tests run with the source tree as working directory so they can read models/ and data/.
function(anfis_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE ANFIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             ANFIS_BINARY_DIR="${PROJECT_BINARY_DIR}")
  anfis_target_defaults(${name})
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
endfunction()

# anfis_add_freestanding_check(<name> <source>): compiles <source> (explicit instantiations of
# runtime/ templates) the way firmware compiles it: every warning an error, no exceptions, no RTTI.
function(anfis_add_freestanding_check name source)
  add_library(${name} OBJECT ${source})
  target_link_libraries(${name} PRIVATE anfis_runtime)
  target_compile_options(${name} PRIVATE ${ANFIS_WARNINGS} -Werror -fno-exceptions -fno-rtti)
endfunction()
