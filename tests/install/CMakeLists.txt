# The installed package (SPEC §12): `cmake --install` of this build tree into a prefix, then
# examples/embed_controller configured and built against that prefix only, and the installed
# adaptarm run from a directory that is neither the sources nor the build tree.
if(NOT TARGET adaptarm)
  return()
endif()
set(prefix ${CMAKE_CURRENT_BINARY_DIR}/prefix)
add_test(NAME install_prefix
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_prefix_test.sh ${CMAKE_COMMAND} ${PROJECT_BINARY_DIR} ${prefix})
set_tests_properties(install_prefix PROPERTIES FIXTURES_SETUP adaptarm_installed TIMEOUT 120)
add_test(NAME install_prefix_cleanup COMMAND ${CMAKE_COMMAND} -E rm -rf ${prefix} ${prefix}.log)
set_tests_properties(install_prefix_cleanup PROPERTIES FIXTURES_CLEANUP adaptarm_installed)

add_test(NAME install_embed_controller
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/embed_controller_test.sh ${CMAKE_COMMAND} ${prefix} ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CXX_COMPILER} "${CMAKE_CXX_COMPILER_LAUNCHER}")
set_tests_properties(install_embed_controller PROPERTIES FIXTURES_REQUIRED adaptarm_installed TIMEOUT 300
                     RESOURCE_LOCK cpu_heavy)

set(backends "")
foreach(vendor fastdds cyclonedds)
  if(TARGET adaptarm_transport_${vendor})
    list(APPEND backends ${vendor})
  endif()
endforeach()
add_test(NAME install_all_components
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/all_components_test.sh ${CMAKE_COMMAND} ${prefix} ${CMAKE_CXX_COMPILER}
                 "${CMAKE_CXX_COMPILER_LAUNCHER}" ${backends})
set_tests_properties(install_all_components PROPERTIES FIXTURES_REQUIRED adaptarm_installed TIMEOUT 300
                     RESOURCE_LOCK cpu_heavy)

# One demo run (recorder, supervisor, plant, controller over DDS, domain 55) from an empty
# directory: it must find <prefix>/share/adaptarm/config.
add_test(NAME install_runs_from_any_directory
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/installed_adaptarm_test.sh ${prefix} ${PROJECT_VERSION} 55)
set_tests_properties(install_runs_from_any_directory PROPERTIES FIXTURES_REQUIRED adaptarm_installed TIMEOUT 180
                     RESOURCE_LOCK cpu_heavy RUN_SERIAL TRUE)

# The Debian package (cmake/AdaptarmPackage.cmake) from this build tree, in a temporary directory.
find_program(ADAPTARM_DPKG_DEB dpkg-deb)
if(ADAPTARM_DPKG_DEB)
  add_test(NAME install_deb_package
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/deb_package_test.sh ${CMAKE_CPACK_COMMAND} ${PROJECT_BINARY_DIR} ${PROJECT_VERSION})
  set_tests_properties(install_deb_package PROPERTIES TIMEOUT 300 RESOURCE_LOCK cpu_heavy SKIP_RETURN_CODE 77)
endif()
