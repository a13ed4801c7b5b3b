# Every installed component at once (find_package without COMPONENTS): the exported link
# dependencies of the DDS backends, mcap (pkg-config zstd/lz4), nodes and report resolve.
cmake_minimum_required(VERSION 3.22)
project(adaptarm_all_components LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(adaptarm REQUIRED)
add_executable(all_components main.cpp)
target_link_libraries(all_components PRIVATE adaptarm::report adaptarm::nodes adaptarm::transport_all adaptarm::launch
                                             adaptarm::version)
