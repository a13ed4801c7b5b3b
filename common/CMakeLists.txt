# adaptarm_common: header-only helpers the libraries share in their sources, never in their
# headers (the one bad-input error format: adaptarm/detail/validation.hpp; the XCDR1
# reader/writer of the messages we encode by hand: adaptarm/detail/xcdr1.hpp). Link it as
# PRIVATE $<BUILD_INTERFACE:adaptarm::common>, so it is neither installed nor exported.
add_library(adaptarm_common INTERFACE)
add_library(adaptarm::common ALIAS adaptarm_common)
target_include_directories(adaptarm_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(adaptarm_common INTERFACE Eigen3::Eigen)

# adaptarm_parameters: parameters declared once (adaptarm/common/parameters.hpp): the spec and
# constraint every table entry has, and the live registry the controller, the plant and the
# supervisor expose to `adaptarm param`. Installed: the controller's public headers use it.
adaptarm_add_library(parameters SOURCES src/parameters.cpp
  PUBLIC Eigen3::Eigen
  PRIVATE $<BUILD_INTERFACE:adaptarm::common>
  DEPENDS "Eigen3 3.4 NO_MODULE")
