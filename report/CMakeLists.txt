# adaptarm_report: recordings → time series, metrics, markers, gnuplot figures; replay and info
# (docs/report.md). Vendor-neutral: links adaptarm::transport; executables add transport_all.
adaptarm_add_library(report STATIC
  SOURCES src/recording_series.cpp src/recording_info.cpp src/plots.cpp src/replayer.cpp src/report.cpp
          src/rerun.cpp
  PUBLIC adaptarm::mcap adaptarm::recording_metadata adaptarm::metrics adaptarm::transport adaptarm::stack adaptarm::sim
         adaptarm::config
         Eigen3::Eigen
  DEPENDS "Eigen3 3.4 NO_MODULE")
