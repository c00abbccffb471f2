add_executable(pf_core_tests
  quaternion_test.cpp
  pbc_law_test.cpp
  dynamics_test.cpp
  passivity_test.cpp
  closed_loop_test.cpp
  config_test.cpp
  mission_test.cpp
  controller_core_test.cpp
  plant_test.cpp
  vehicle_test.cpp
  setpoint_mux_test.cpp
  lockstep_test.cpp
  command_latency_test.cpp
  frame_schedule_test.cpp
  inline_dispatch_test.cpp
  wake_batcher_test.cpp
  periodic_schedule_test.cpp
  frame_nap_test.cpp)
target_link_libraries(pf_core_tests PRIVATE pf_sim pf_controller_core pf_vehicle pf_lockstep GTest::gtest_main pf_warnings)
# support/inline_dispatch.hpp and logger/wake_batcher.hpp are header-only and DDS-free; the rest of
# services/ is not.
target_include_directories(pf_core_tests PRIVATE ${PROJECT_SOURCE_DIR}/services)
gtest_discover_tests(pf_core_tests PROPERTIES LABELS unit)

add_executable(pf_joystick_tests
  joystick_test.cpp
  joystick_integrator_test.cpp
  joystick_device_test.cpp)
target_link_libraries(pf_joystick_tests PRIVATE pf_joystick GTest::gtest_main pf_warnings)
gtest_discover_tests(pf_joystick_tests PROPERTIES LABELS unit)
