# DDS-Security, multi-process (tools/security; domains 229 and 230).
add_executable(pf_security_tests security_test.cpp)
target_include_directories(pf_security_tests PRIVATE ${PROJECT_SOURCE_DIR}/tools/flight_report)
target_link_libraries(pf_security_tests PRIVATE pf_realtime_stack pf_flight_log pf_test_files GTest::gtest_main
                      pf_warnings)
add_dependencies(pf_security_tests pf-plant pf-mocap pf-setpoint pf-controller pf-logger pf-vehicle-ctl pf-launch pf-topic
                 pf-bag-play pf-bag-bench-synth)
# RUN_SERIAL: a realtime flight with encryption, heavy on 2 cores (see tests/labnet).
gtest_discover_tests(pf_security_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS security TIMEOUT 300 RUN_SERIAL TRUE)
