# adaptarm_mcap: MCAP writer/reader/info and the DDS-free recording core (docs/recording.md).
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)

# Embed idl/adaptarm.idl as the omgidl schema text, so recordings need no file at run time.
set(ADAPTARM_IDL_FILE ${PROJECT_SOURCE_DIR}/idl/adaptarm.idl)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${ADAPTARM_IDL_FILE})
file(READ ${ADAPTARM_IDL_FILE} ADAPTARM_IDL_TEXT)
string(FIND "${ADAPTARM_IDL_TEXT}" ")adaptarm_idl\"" idl_delimiter_at)
if(NOT idl_delimiter_at EQUAL -1)
  message(FATAL_ERROR "${ADAPTARM_IDL_FILE} contains the raw-string delimiter )adaptarm_idl\"")
endif()
configure_file(src/adaptarm_idl_text.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/adaptarm_idl_text.cpp @ONLY)

adaptarm_add_library(mcap
  SOURCES src/build_info.cpp src/byte_io.cpp src/compression.cpp src/crc32.cpp src/mcap_info.cpp
          src/mcap_reader.cpp src/mcap_sink.cpp src/mcap_types.cpp src/mcap_writer.cpp src/records.cpp
          src/recording.cpp src/topic_schemas.cpp ${CMAKE_CURRENT_BINARY_DIR}/generated/adaptarm_idl_text.cpp
  PUBLIC Threads::Threads
  PRIVATE PkgConfig::ZSTD PkgConfig::LZ4
  DEPENDS Threads PKG_CONFIG "ZSTD libzstd" "LZ4 liblz4")
target_include_directories(adaptarm_mcap PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)

# The version and source revision a recording names (Header.library, the run metadata).
execute_process(COMMAND git describe --always --dirty WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE ADAPTARM_GIT_DESCRIBE OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE git_rc)
if(NOT git_rc EQUAL 0)
  set(ADAPTARM_GIT_DESCRIBE "")
endif()
set_source_files_properties(src/build_info.cpp PROPERTIES COMPILE_DEFINITIONS
  "ADAPTARM_VERSION=\"${PROJECT_VERSION}\";ADAPTARM_GIT_DESCRIBE=\"${ADAPTARM_GIT_DESCRIBE}\"")

# What a recording says about its run beside the messages (docs/recording.md): the writers'
# offered QoS per channel, the run's files as attachments, the stack settings. Vendor-neutral.
if(TARGET adaptarm_transport AND TARGET adaptarm_config)
  adaptarm_add_library(recording_metadata STATIC SOURCES src/recording_metadata.cpp
    PUBLIC adaptarm::mcap adaptarm::transport PRIVATE adaptarm::config INSTALL)
endif()
