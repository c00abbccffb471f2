add_executable(pf_natnet_tests natnet_test.cpp)
target_link_libraries(pf_natnet_tests PRIVATE pf_natnet pf_natnet_emulator GTest::gtest_main pf_warnings)
gtest_discover_tests(pf_natnet_tests PROPERTIES LABELS unit)
add_executable(pf_mocap_source_tests mocap_source_test.cpp)
target_link_libraries(pf_mocap_source_tests PRIVATE pf_mocap_source GTest::gtest_main pf_warnings)
gtest_discover_tests(pf_mocap_source_tests PROPERTIES LABELS unit)
add_executable(pf_mocap_shell_tests mocap_config_test.cpp)
target_link_libraries(pf_mocap_shell_tests PRIVATE pf_mocap_shell pf_test_files GTest::gtest_main pf_warnings)
gtest_discover_tests(pf_mocap_shell_tests PROPERTIES LABELS unit)
add_executable(pf_vrpn_tests vrpn_test.cpp)
target_link_libraries(pf_vrpn_tests PRIVATE pf_vrpn pf_vrpn_emulator GTest::gtest_main pf_warnings)
gtest_discover_tests(pf_vrpn_tests PROPERTIES LABELS unit)

# Realtime flights through the emulated protocols (DDS domains 207..213, TCP/UDP ports 20207..20213
# on 127.0.0.1).
add_executable(pf_mocap_flight_tests emulator_flight_test.cpp)
target_link_libraries(pf_mocap_flight_tests PRIVATE pf_mocap_shell pf_realtime_stack pf_flight_log pf_test_files GTest::gtest_main
                      pf_warnings)
add_dependencies(pf_mocap_flight_tests pf-plant pf-mocap pf-mocap-emulator pf-setpoint pf-controller pf-logger
                 pf-vehicle-ctl)
# RUN_SERIAL: realtime flights compared by IAE to 10 %; one failed once beside the other long tests.
gtest_discover_tests(pf_mocap_flight_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS integration TIMEOUT 400 RUN_SERIAL TRUE)
