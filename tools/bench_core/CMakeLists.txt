# pf-bench-core: Google Benchmark of the hot DDS-free pieces (tools/bench-core runs it): the PBC's
# two loops, the controller core's step, the plant's step, the recorder's per-message MCAP write and
# the RTPS screen every received UDP datagram passes.
find_package(benchmark REQUIRED)
add_executable(pf-bench-core main.cpp)
target_link_libraries(pf-bench-core PRIVATE pf_controller_core pf_control pf_sim pf_mcap pf_rtps_screen benchmark::benchmark pf_warnings)
