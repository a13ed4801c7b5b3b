# adaptarm_common: header-only helpers the libraries share in their sources, never in their
# headers (the one bad-input error format: adaptarm/detail/validation.hpp). Link it as
# PRIVATE $<BUILD_INTERFACE:adaptarm::common>, so it is neither installed nor exported.
add_library(adaptarm_common INTERFACE)
add_library(adaptarm::common ALIAS adaptarm_common)
target_include_directories(adaptarm_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(adaptarm_common INTERFACE Eigen3::Eigen)
