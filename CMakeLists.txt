cmake_minimum_required(VERSION 3.22)
project(adaptarm VERSION 0.1.0 LANGUAGES C CXX)   # C: Cyclone's idlc emits C sources

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()

option(ADAPTARM_BUILD_TESTS "Build the GoogleTest suites" ON)
option(ADAPTARM_BUILD_BENCH "Build the Google Benchmark executables" ON)
option(ADAPTARM_WITH_FASTDDS "Build the Fast DDS transport backend" ON)
option(ADAPTARM_WITH_CYCLONEDDS "Build the Cyclone DDS transport backend" ON)

# Every adaptarm target links this for one warning policy.
add_library(adaptarm_warnings INTERFACE)
target_compile_options(adaptarm_warnings INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wno-deprecated-copy>)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
# node and npm: the live page (web/) and the JavaScript tests (Foxglove's client, the MCAP
# validator) need both; where either is missing, those are left out (each says so).
find_program(ADAPTARM_NODE node)
find_program(ADAPTARM_NPM npm)

include(cmake/AdaptarmInstall.cmake)  # adaptarm_install_library(): install rules, find_package(adaptarm)
include(cmake/AdaptarmLibrary.cmake)  # adaptarm_add_library(): one library of a component folder
include(cmake/AdaptarmVersion.cmake)  # adaptarm::version: --version, git describe
adaptarm_install_library(adaptarm_warnings)
adaptarm_install_library(adaptarm_version)

if(ADAPTARM_BUILD_TESTS)
  enable_testing()
  configure_file(cmake/CTestCustom.cmake ${CMAKE_BINARY_DIR}/CTestCustom.cmake COPYONLY)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

add_subdirectory(common)  # header-only helpers of the libraries' sources (not a component)

# Libraries and processes, one folder per concept (see docs/design.md). ADAPTARM_COMPONENTS
# restricts the build to some of them (developers working on one library); default: all.
set(ADAPTARM_ALL_COMPONENTS plant controller config frames metrics sim transport stack recorder supervisor nodes bridge report launch cli)
set(ADAPTARM_COMPONENTS "${ADAPTARM_ALL_COMPONENTS}" CACHE STRING "Components to build")
# The CLI serves the bridge verb (a build directory configured before bridge/ existed lacks it).
if("cli" IN_LIST ADAPTARM_COMPONENTS AND NOT "bridge" IN_LIST ADAPTARM_COMPONENTS)
  list(FIND ADAPTARM_COMPONENTS cli cli_at)
  list(INSERT ADAPTARM_COMPONENTS ${cli_at} bridge)
endif()
# The recorder and the bridge write the arm's frames (frames/, newer than some build directories).
if(("nodes" IN_LIST ADAPTARM_COMPONENTS OR "bridge" IN_LIST ADAPTARM_COMPONENTS) AND NOT "frames" IN_LIST ADAPTARM_COMPONENTS)
  list(FIND ADAPTARM_COMPONENTS config config_at)
  math(EXPR frames_at "${config_at} + 1")
  list(INSERT ADAPTARM_COMPONENTS ${frames_at} frames)
endif()
# The stack policy under nodes, report and bridge (a build directory configured before stack/
# existed lacks it).
if("transport" IN_LIST ADAPTARM_COMPONENTS AND NOT "stack" IN_LIST ADAPTARM_COMPONENTS)
  list(FIND ADAPTARM_COMPONENTS transport transport_at)
  math(EXPR stack_at "${transport_at} + 1")
  list(INSERT ADAPTARM_COMPONENTS ${stack_at} stack)
endif()
if("bridge" IN_LIST ADAPTARM_COMPONENTS)
  add_subdirectory(web)  # the page the bridge serves (npm + esbuild at build time; tests/bridge drive it)
endif()
adaptarm_add_subdirectories(${ADAPTARM_COMPONENTS} bench tests)

adaptarm_install_package()            # adaptarmConfig.cmake, config/ and docs/ (docs/install.md)
include(cmake/AdaptarmPackage.cmake)  # `cpack` → adaptarm_<version>_<arch>.deb
