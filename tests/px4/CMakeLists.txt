# pf-px4-bridge: the DDS-free backend (frames, airframe, offboard rules) and the wire layouts.
add_executable(pf_px4_tests frames_airframe_test.cpp offboard_supervisor_test.cpp wire_test.cpp bridge_config_test.cpp)
target_link_libraries(pf_px4_tests PRIVATE pf_px4 pf_px4_bridge pf_test_files GTest::gtest_main pf_warnings)
gtest_discover_tests(pf_px4_tests PROPERTIES LABELS unit)

# Realtime flights and offboard rules through pf-px4-bridge and pf-px4-emulator (DDS domains 214..220).
set(PF_PX4_FLIGHT_DEPS pf-px4-bridge pf-px4-emulator pf-mocap pf-setpoint pf-controller pf-logger pf-plant pf-vehicle-ctl
    pf-topic)
add_executable(pf_px4_flight_tests px4_flight_test.cpp)
target_link_libraries(pf_px4_flight_tests PRIVATE pf_realtime_stack pf_flight_log pf_test_files nlohmann_json::nlohmann_json
                      GTest::gtest_main pf_warnings)
add_dependencies(pf_px4_flight_tests ${PF_PX4_FLIGHT_DEPS})
gtest_discover_tests(pf_px4_flight_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS integration TIMEOUT 400)

# The square against the direct simulation (domains 221..222): alone, because a 5 % comparison of two
# realtime flights must not share the two cores with other realtime tests.
add_executable(pf_px4_square_tests px4_square_test.cpp)
target_link_libraries(pf_px4_square_tests PRIVATE pf_realtime_stack pf_flight_log pf_test_files nlohmann_json::nlohmann_json
                      GTest::gtest_main pf_warnings)
add_dependencies(pf_px4_square_tests ${PF_PX4_FLIGHT_DEPS})
gtest_discover_tests(pf_px4_square_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS integration TIMEOUT 400 RUN_SERIAL TRUE)
