cmake_minimum_required(VERSION 3.25)
project(anfis VERSION 0.1.0 LANGUAGES CXX)

option(ANFIS_WERROR "Treat warnings as errors" OFF)
option(ANFIS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ANFIS_BUILD_BENCH "Build the benchmarks in bench/" ON)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# Every dependency is a Debian 12 package (scripts/install-deps.sh); nothing is downloaded.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Ceres REQUIRED)
find_package(NLopt REQUIRED)
find_package(GTest REQUIRED)
# The exchange-format cross-checks and the benchmark against fuzzylite (issue 5): fuzzylite 6.0
# (libfuzzylite-dev ships a pkg-config file, no CMake package) and Octave with the
# fuzzy-logic-toolkit.
find_package(PkgConfig REQUIRED)
pkg_check_modules(FUZZYLITE REQUIRED IMPORTED_TARGET fuzzylite)
find_program(ANFIS_OCTAVE octave-cli REQUIRED)
if(ANFIS_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(AnfisHelpers)
include(AnfisGenerated)

enable_testing()

add_subdirectory(runtime)
add_subdirectory(core)
add_subdirectory(plant)
add_subdirectory(trainer)
add_subdirectory(codegen)
add_subdirectory(report)
add_subdirectory(validation)
add_subdirectory(cli)
add_subdirectory(tests)
if(ANFIS_BUILD_BENCH)
  add_subdirectory(bench)
endif()
