# adaptarm::version: the project version and the `git describe` of the sources, for --version
# and recordings. The describe string is regenerated on every build (cmake/git_describe.cmake
# rewrites the file only when it changes, so an unchanged tree recompiles nothing). Outside a git
# checkout (a source tarball) it is ADAPTARM_GIT_DESCRIBE, empty by default.
set(ADAPTARM_GIT_DESCRIBE "" CACHE STRING "git describe to embed when the sources are not a git checkout")

set(adaptarm_version_dir ${PROJECT_BINARY_DIR}/generated/version)
configure_file(${CMAKE_CURRENT_LIST_DIR}/version.hpp.in ${adaptarm_version_dir}/include/adaptarm/version.hpp @ONLY)
add_custom_target(adaptarm_git_describe
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${adaptarm_version_dir}/git_describe.cpp
          -DVERSION=${PROJECT_VERSION} "-DFALLBACK=${ADAPTARM_GIT_DESCRIBE}"
          -P ${CMAKE_CURRENT_LIST_DIR}/git_describe.cmake
  BYPRODUCTS ${adaptarm_version_dir}/git_describe.cpp
  COMMENT "git describe → adaptarm::version"
  VERBATIM)
add_library(adaptarm_version STATIC ${adaptarm_version_dir}/git_describe.cpp)
add_library(adaptarm::version ALIAS adaptarm_version)
add_dependencies(adaptarm_version adaptarm_git_describe)
target_include_directories(adaptarm_version PUBLIC
  $<BUILD_INTERFACE:${adaptarm_version_dir}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
install(FILES ${adaptarm_version_dir}/include/adaptarm/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/adaptarm)
