# Multi-host tests in network namespaces this suite creates itself (tools/labnet; needs root).
# Domains 226..228.
add_executable(pf_lab_network_tests lab_network_test.cpp)
target_include_directories(pf_lab_network_tests PRIVATE ${PROJECT_SOURCE_DIR}/tools/flight_report)
target_link_libraries(pf_lab_network_tests PRIVATE pf_realtime_stack pf_flight_log pf_test_files GTest::gtest_main
                      pf_warnings)
add_dependencies(pf_lab_network_tests pf-plant pf-mocap pf-setpoint pf-controller pf-logger pf-vehicle-ctl pf-launch
                 pf-discovery)
# RUN_SERIAL: eight realtime processes per flight; beside another realtime flight on 2 cores, the
# other one is what suffers (the realtime IAE comparisons).
gtest_discover_tests(pf_lab_network_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS labnet TIMEOUT 400 RUN_SERIAL TRUE)
