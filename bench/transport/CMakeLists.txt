# bench_pingpong: JointState -> JointCommand ping-pong through adaptarm::transport, one process per
# role (run_pingpong.sh runs every vendor pairing and ddsperf beside it).
add_executable(bench_pingpong bench_pingpong.cpp)
target_link_libraries(bench_pingpong PRIVATE adaptarm::transport_all adaptarm::nodes adaptarm_warnings)
