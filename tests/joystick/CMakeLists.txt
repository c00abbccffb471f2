# The joystick: the pilot and the emulator's scripts without DDS (unit), and stick sessions flown by
# the realtime stack through a FIFO (DDS domains 202..206).
add_executable(pf_joystick_pilot_tests pilot_test.cpp stick_script_test.cpp)
target_link_libraries(pf_joystick_pilot_tests PRIVATE pf_joystick_pilot pf_stick_script pf_test_files GTest::gtest_main
                      pf_warnings)
gtest_discover_tests(pf_joystick_pilot_tests PROPERTIES LABELS unit)

add_executable(pf_stick_session_tests stick_session_test.cpp)
target_link_libraries(pf_stick_session_tests PRIVATE pf_realtime_stack pf_flight_log pf_test_files GTest::gtest_main
                      pf_warnings)
add_dependencies(pf_stick_session_tests pf-plant pf-mocap pf-setpoint pf-controller pf-logger pf-joystick
                 pf-joystick-emulate pf-topic)
gtest_discover_tests(pf_stick_session_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS integration TIMEOUT 300)
