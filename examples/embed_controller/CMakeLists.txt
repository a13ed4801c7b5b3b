# A program of your own that embeds adaptarm's RBF-SMC controller, built against an installed
# adaptarm (cmake --install, or the .deb):
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/path/to/prefix   # not needed for /usr (the .deb)
#   cmake --build build && build/embed_controller
cmake_minimum_required(VERSION 3.22)
project(embed_controller LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

# config: the robot/controller YAML loader; controller and plant come with it.
find_package(adaptarm 0.1 REQUIRED COMPONENTS config controller plant)

add_executable(embed_controller main.cpp)
target_link_libraries(embed_controller PRIVATE adaptarm::config adaptarm::controller adaptarm::plant)
# The installed robot and controller files (share/adaptarm/config).
target_compile_definitions(embed_controller PRIVATE ADAPTARM_CONFIG_DIR="${adaptarm_CONFIG_DIR}")
