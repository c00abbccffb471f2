# pf-bench-pingpong: a plain Fast DDS round trip on the stack's own QoS, the yardstick that
# tools/bench-stack and tools/bench-latency divide by.
add_executable(pf-bench-pingpong main.cpp)
target_link_libraries(pf-bench-pingpong PRIVATE pf_app CLI11::CLI11 nlohmann_json::nlohmann_json pf_warnings)
