# Multi-process tests: they start the real binaries (through pf-launch, which stops only what it
# started, by PID) and assert on what the logger recorded, never on timing. Each test has its own
# DDS domain (120..137) so ctest may run them in parallel.
add_executable(pf_stack_tests stack_harness.cpp lockstep_test.cpp startup_order_test.cpp realtime_test.cpp
                              bad_input_test.cpp locator_test.cpp late_join_test.cpp)
target_link_libraries(pf_stack_tests PRIVATE pf_flight_log pf_test_files pf_app GTest::gtest_main nlohmann_json::nlohmann_json pf_warnings)
add_dependencies(pf_stack_tests pf-plant pf-mocap pf-setpoint pf-controller pf-logger pf-launch pf-reproduce pf-flight-report)
gtest_discover_tests(pf_stack_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS integration TIMEOUT 900)
include(${CMAKE_CURRENT_SOURCE_DIR}/logger_tests.cmake)

# pf-vehicle-ctl against realtime stacks (KILL, its latch, refusals); domains 171..173.
add_executable(pf_vehicle_ctl_stack_tests stack_harness.cpp vehicle_ctl_test.cpp)
target_link_libraries(pf_vehicle_ctl_stack_tests PRIVATE pf_flight_log pf_test_files pf_app GTest::gtest_main nlohmann_json::nlohmann_json pf_warnings)
add_dependencies(pf_vehicle_ctl_stack_tests pf-plant pf-mocap pf-setpoint pf-controller pf-logger pf-launch pf-vehicle-ctl)
gtest_discover_tests(pf_vehicle_ctl_stack_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS integration TIMEOUT 900)
