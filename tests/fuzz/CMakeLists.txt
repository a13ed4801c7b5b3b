# libFuzzer targets for the parsers that take outside input (SPEC §11): YAML configs, URDF, MCAP,
# param_request bytes into a controller, the Foxglove bridge's client texts and param_events, and
# the CDR codec with a recording's schema text. They need clang (-fsanitize=fuzzer) while the main
# build uses gcc, so this file has two roles:
#  - configured on its own with clang (run_fuzz.sh, or the ExternalProject below): builds the
#    libraries it needs and the four fuzz_* executables with ASan + UBSan;
#  - included from tests/CMakeLists.txt in the main build: builds that clang configuration as an
#    ExternalProject and registers one reproducible ctest check per target (run_fuzz.sh --runs).
set(fuzz_targets fuzz_config fuzz_urdf fuzz_mcap fuzz_param_request fuzz_bridge fuzz_cdr)

if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  cmake_minimum_required(VERSION 3.22)
  project(adaptarm_fuzz LANGUAGES C CXX)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "tests/fuzz needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang")
  endif()
  set(CMAKE_CXX_STANDARD 17)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  get_filename_component(repo ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
  # Every library the targets reach is instrumented (coverage + sanitizers); only the fuzz_*
  # executables link libFuzzer's main.
  set(sanitize -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_compile_options(-fsanitize=fuzzer-no-link ${sanitize} -g -O1)
  add_link_options(${sanitize})
  # bridge (for its protocol library) is configured with what it names; only what the targets
  # link is built.
  set(ADAPTARM_COMPONENTS plant controller config metrics sim transport recorder supervisor nodes bridge
      CACHE STRING "" FORCE)
  set(ADAPTARM_BUILD_TESTS OFF CACHE BOOL "" FORCE)
  set(ADAPTARM_BUILD_BENCH OFF CACHE BOOL "" FORCE)
  set(ADAPTARM_WITH_FASTDDS OFF CACHE BOOL "" FORCE)     # the parsers need no middleware
  set(ADAPTARM_WITH_CYCLONEDDS OFF CACHE BOOL "" FORCE)
  add_subdirectory(${repo} adaptarm EXCLUDE_FROM_ALL)

  foreach(target ${fuzz_targets})
    add_executable(${target} ${target}.cpp)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
    target_compile_definitions(${target} PRIVATE ADAPTARM_CONFIG_DIR="${repo}/config")
  endforeach()
  target_link_libraries(fuzz_config PRIVATE adaptarm::config)
  target_link_libraries(fuzz_urdf PRIVATE adaptarm_plant_urdf)
  target_link_libraries(fuzz_mcap PRIVATE adaptarm::mcap)
  target_link_libraries(fuzz_param_request PRIVATE adaptarm::config adaptarm::controller adaptarm::transport)
  find_package(nlohmann_json 3 REQUIRED)
  target_link_libraries(fuzz_bridge PRIVATE adaptarm_bridge_protocol nlohmann_json::nlohmann_json)
  # Regenerates corpus/fuzz_mcap/ (small files written by our own writer).
  add_executable(make_mcap_seeds make_mcap_seeds.cpp)
  target_link_libraries(make_mcap_seeds PRIVATE adaptarm::mcap adaptarm::transport)
  target_include_directories(make_mcap_seeds PRIVATE ${repo}/tests/support)
  # Regenerates corpus/fuzz_bridge/ (conversations in fuzz_bridge's record layout).
  add_executable(make_bridge_seeds make_bridge_seeds.cpp)
  target_link_libraries(make_bridge_seeds PRIVATE adaptarm::transport)
  target_include_directories(make_bridge_seeds PRIVATE ${repo}/tests/support)
  target_link_libraries(fuzz_cdr PRIVATE adaptarm::transport)
  # Regenerates corpus/fuzz_cdr/ (make_cdr_seeds idl/adaptarm.idl corpus/fuzz_cdr).
  add_executable(make_cdr_seeds make_cdr_seeds.cpp)
  target_link_libraries(make_cdr_seeds PRIVATE adaptarm::transport)
  return()
endif()

# ---- inside the main build ----------------------------------------------------------------------
find_program(ADAPTARM_CLANG clang)
find_program(ADAPTARM_CLANGXX clang++)
option(ADAPTARM_BUILD_FUZZ "Build the libFuzzer targets with clang (tests/fuzz)" ON)
if(ADAPTARM_CLANG)
  # libFuzzer's runtime is a separate Debian package (libclang-rt-14-dev, only recommended by clang).
  execute_process(COMMAND ${ADAPTARM_CLANG} -print-file-name=libclang_rt.fuzzer-x86_64.a
                  OUTPUT_VARIABLE libfuzzer_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
endif()
if(NOT ADAPTARM_BUILD_FUZZ OR NOT ADAPTARM_CLANGXX OR NOT IS_ABSOLUTE "${libfuzzer_runtime}")
  message(STATUS "tests/fuzz: clang or its libFuzzer runtime (libclang-rt-14-dev) missing, or "
                 "ADAPTARM_BUILD_FUZZ=OFF: fuzz targets not built, fuzz tests not registered")
  return()
endif()
include(ExternalProject)
set(fuzz_bin ${CMAKE_CURRENT_BINARY_DIR}/clang)
ExternalProject_Add(adaptarm_fuzzers
  SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}
  BINARY_DIR ${fuzz_bin}
  CMAKE_ARGS -DCMAKE_C_COMPILER=${ADAPTARM_CLANG} -DCMAKE_CXX_COMPILER=${ADAPTARM_CLANGXX}
             -DCMAKE_BUILD_TYPE=RelWithDebInfo
  BUILD_ALWAYS ON            # its own dependency tracking decides what to rebuild
  INSTALL_COMMAND ""
  BUILD_BYPRODUCTS ${fuzz_bin}/fuzz_config)
# A reproducible check per target: the seeds, then a fixed count of inputs mutated from a fixed
# seed (run_fuzz.sh --runs), so a ctest run passes or fails the same way on every machine. The
# counts take 5-25 s each on the 2-core CI machine. Exploring from random seeds is the soak:
# tests/fuzz/run_fuzz.sh --seconds N (docs/design.md).
set(fuzz_runs_fuzz_config 20000)
set(fuzz_runs_fuzz_urdf 15000)
set(fuzz_runs_fuzz_mcap 100000)
set(fuzz_runs_fuzz_param_request 12000)
set(fuzz_runs_fuzz_bridge 40000)
set(fuzz_runs_fuzz_cdr 100000)
foreach(target ${fuzz_targets})
  add_test(NAME ${target}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh --bin-dir ${fuzz_bin} --runs ${fuzz_runs_${target}} ${target})
  set_tests_properties(${target} PROPERTIES TIMEOUT 120 LABELS fuzz RESOURCE_LOCK cpu_heavy)
endforeach()
