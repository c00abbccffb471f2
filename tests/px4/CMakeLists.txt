# pf-px4-bridge: the DDS-free backend (frames, airframe, offboard rules) and the wire layouts.
add_executable(pf_px4_tests frames_airframe_test.cpp offboard_supervisor_test.cpp wire_test.cpp bridge_config_test.cpp)
target_link_libraries(pf_px4_tests PRIVATE pf_px4 pf_px4_bridge pf_test_files GTest::gtest_main pf_warnings)
gtest_discover_tests(pf_px4_tests PROPERTIES LABELS unit)
