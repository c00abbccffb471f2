# pf-bench-faults: detection and rejoin times of the realtime stack (tools/bench-faults runs it).
# It drives the stack through the realtime fault tests' harness, compiled in here so that the
# benchmark builds without the test suite.
add_executable(pf-bench-faults main.cpp ${PROJECT_SOURCE_DIR}/tests/faults/realtime_stack.cpp)
target_include_directories(pf-bench-faults PRIVATE ${PROJECT_SOURCE_DIR}/tests/faults)
target_link_libraries(pf-bench-faults PRIVATE pf_dds CLI11::CLI11 nlohmann_json::nlohmann_json pf_warnings)
add_dependencies(pf-bench-faults pf-plant pf-mocap pf-setpoint pf-controller pf-logger pf-vehicle-ctl pf-bag)
