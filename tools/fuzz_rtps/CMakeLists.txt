# pf-fuzz-rtps: malformed datagrams at the stack's UDP ports (issue 12's fuzz test and by hand).
add_library(pf_fuzz_rtps STATIC rtps_mutator.cpp udp_ports.cpp)
target_include_directories(pf_fuzz_rtps PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pf_fuzz_rtps PRIVATE pf_warnings)
add_executable(pf-fuzz-rtps main.cpp)
target_link_libraries(pf-fuzz-rtps PRIVATE pf_fuzz_rtps CLI11::CLI11 nlohmann_json::nlohmann_json pf_warnings)
