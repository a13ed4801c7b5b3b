# adaptarm_report: recordings → time series, metrics, markers, gnuplot figures; replay and info
# (docs/report.md). Vendor-neutral: links adaptarm::transport; executables add transport_all.
add_library(adaptarm_report STATIC
  src/recording_series.cpp
  src/recording_info.cpp
  src/plots.cpp
  src/replayer.cpp
  src/report.cpp
  src/rerun.cpp)
add_library(adaptarm::report ALIAS adaptarm_report)
target_include_directories(adaptarm_report PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(adaptarm_report
  PUBLIC adaptarm::mcap adaptarm::metrics adaptarm::transport adaptarm::nodes adaptarm::sim adaptarm::config Eigen3::Eigen
  PRIVATE adaptarm_warnings)
adaptarm_install_library(adaptarm_report DEPENDS "Eigen3 3.4 NO_MODULE")
