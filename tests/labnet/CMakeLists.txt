# Multi-host tests in network namespaces this suite creates itself (tools/labnet; needs root).
# Domains 223 and 226..228.
add_executable(pf_lab_network_tests lab_network_test.cpp)
target_include_directories(pf_lab_network_tests PRIVATE ${PROJECT_SOURCE_DIR}/tools/flight_report)
target_link_libraries(pf_lab_network_tests PRIVATE pf_realtime_stack pf_flight_log pf_test_files GTest::gtest_main
                      pf_warnings)
add_dependencies(pf_lab_network_tests pf-plant pf-mocap pf-setpoint pf-controller pf-logger pf-vehicle-ctl pf-launch
                 pf-discovery pf-linkem)
# RUN_SERIAL: eight realtime processes per flight; beside another realtime flight on 2 cores, the
# other one is what suffers (the realtime IAE comparisons).
gtest_discover_tests(pf_lab_network_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS labnet TIMEOUT 400 RUN_SERIAL TRUE)

# pf-linkem: its delay line alone, then the emulated link between two namespaces.
add_executable(pf_link_model_tests link_model_test.cpp)
target_link_libraries(pf_link_model_tests PRIVATE pf_linkem GTest::gtest_main pf_warnings)
gtest_discover_tests(pf_link_model_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
add_executable(pf_link_emulator_tests link_emulator_test.cpp)
target_link_libraries(pf_link_emulator_tests PRIVATE pf_realtime_stack pf_test_files GTest::gtest_main pf_warnings)
add_dependencies(pf_link_emulator_tests pf-linkem)
gtest_discover_tests(pf_link_emulator_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS labnet TIMEOUT 120)
