# pf-bench-jitter: the machine's own floor under a realtime flight's missed periods; no DDS.
add_executable(pf-bench-jitter main.cpp)
target_link_libraries(pf-bench-jitter PRIVATE pf_app pf_sim CLI11::CLI11 nlohmann_json::nlohmann_json pf_warnings)
