if(NOT ADAPTARM_BUILD_TESTS)
  return()
endif()
# One suite per component: tests/<component>/, built only when the component is.
adaptarm_add_subdirectories(${ADAPTARM_COMPONENTS})

# Real processes over real DDS on loopback (needs the CLI and every library).
if("cli" IN_LIST ADAPTARM_COMPONENTS)
  add_subdirectory(integration)
endif()

# Deployment (compose, secure mode, rogue publishers) and the libFuzzer harnesses.
add_subdirectory(deploy)
# The installed prefix and a project built against it (examples/embed_controller).
add_subdirectory(install)
add_subdirectory(fuzz)
# Two hosts in two network namespaces joined by a veth pair (SPEC §9).
add_subdirectory(netns)
