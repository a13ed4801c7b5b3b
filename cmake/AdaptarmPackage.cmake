# `cpack --config build/CPackConfig.cmake` (or `cpack` in build/): the install tree as one Debian
# package, adaptarm_<version>_<arch>.deb, installed under /usr. Its Depends are the runtime
# libraries the executables load, found by dpkg-shlibdeps (needs dpkg-dev and file). The static
# libraries and find_package(adaptarm) files ship too; building against them needs the -dev
# packages listed in Suggests (docs/install.md).
# cpack (and `make install`) package what the last build made instead of first building every
# target, tests and benchmarks included: build, then package.
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME adaptarm)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "adaptarm")
set(CPACK_PACKAGE_CONTACT "adaptarm maintainers <adaptarm@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Adaptive RBF-SMC robot-arm control stack over DDS (Fast DDS, Cyclone DDS)")
set(CPACK_PACKAGE_DESCRIPTION "Controller, plant simulator, supervisor and MCAP recorder as DDS processes \
(adaptarm, adaptarm-*), the shipped robot, controller and scenario files in /usr/share/adaptarm/config, \
and the static libraries with find_package(adaptarm) for embedding the controllers.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# `adaptarm report` runs gnuplot for its figures.
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS gnuplot-nox)
set(CPACK_DEBIAN_PACKAGE_SUGGESTS
    "libeigen3-dev, libyaml-cpp-dev, libspdlog-dev, liborocos-kdl-dev, liburdfdom-dev, libmujoco-dev, libqhull-dev, libgl-dev, libfastrtps-dev, cyclonedds-dev, libzstd-dev, liblz4-dev, pkg-config")
set(CPACK_STRIP_FILES ON)
set(CPACK_SOURCE_IGNORE_FILES "/build[^/]*/" "/results/" "/\\\\.git/" "\\\\.mcap$" "/node_modules/")
include(CPack)
