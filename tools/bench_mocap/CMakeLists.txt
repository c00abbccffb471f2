# pf-bench-mocap: pf-mocap's latency and CPU behind an emulated NatNet/VRPN server (tools/bench-mocap).
add_executable(pf-bench-mocap main.cpp ${PROJECT_SOURCE_DIR}/tests/faults/realtime_stack.cpp)
target_include_directories(pf-bench-mocap PRIVATE ${PROJECT_SOURCE_DIR}/tests/faults)
target_link_libraries(pf-bench-mocap PRIVATE pf_dds CLI11::CLI11 nlohmann_json::nlohmann_json pf_warnings)
add_dependencies(pf-bench-mocap pf-mocap pf-mocap-emulator)
