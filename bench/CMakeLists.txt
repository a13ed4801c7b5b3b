if(NOT ADAPTARM_BUILD_BENCH)
  return()
endif()
find_package(benchmark REQUIRED)
# One benchmark source per component, built only when the component is.
adaptarm_add_subdirectories(${ADAPTARM_COMPONENTS})
