# Fault injection: the real services with one input lost mid-flight, asserted on the recording.
# Each test has its own DDS domain (176..189) so ctest may run them in parallel.
add_executable(pf_fault_tests fault_lockstep_test.cpp ${PROJECT_SOURCE_DIR}/tests/integration/stack_harness.cpp)
target_include_directories(pf_fault_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/integration ${PROJECT_SOURCE_DIR})
target_link_libraries(pf_fault_tests PRIVATE pf_flight_log pf_test_files GTest::gtest_main nlohmann_json::nlohmann_json pf_warnings)
add_dependencies(pf_fault_tests pf-plant pf-mocap pf-setpoint pf-controller pf-logger pf-launch)
gtest_discover_tests(pf_fault_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS integration TIMEOUT 600)

# Realtime fault injection: the test starts the five services itself, kills or stops one mid-flight
# and watches the stack over DDS (domains 190..201). realtime_stack is shared with
# tools/bench_faults, so it needs neither gtest nor the test file helpers.
add_library(pf_realtime_stack STATIC realtime_stack.cpp)
target_include_directories(pf_realtime_stack PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pf_realtime_stack PUBLIC pf_dds PRIVATE pf_warnings)
add_executable(pf_realtime_fault_tests realtime_fault_test.cpp process_harness_test.cpp)
target_link_libraries(pf_realtime_fault_tests PRIVATE pf_realtime_stack pf_test_files GTest::gtest_main
                      nlohmann_json::nlohmann_json pf_warnings)
add_dependencies(pf_realtime_fault_tests pf-plant pf-mocap pf-setpoint pf-controller pf-logger pf-vehicle-ctl pf-bag)
# In the default suite since realtime processes carry user data over UDP (dds::participant_profile_for):
# over shared memory a killed or stopped process left its port mutex held and stalled the others
# ~1 s, which failed these tests' end states. Label realtime-faults selects them alone.
gtest_discover_tests(pf_realtime_fault_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS realtime-faults TIMEOUT 300)

# Malformed datagrams at every UDP port of every realtime service during a hover (domain 225).
add_executable(pf_realtime_fuzz_tests realtime_fuzz_test.cpp)
target_link_libraries(pf_realtime_fuzz_tests PRIVATE pf_realtime_stack pf_test_files GTest::gtest_main
                      nlohmann_json::nlohmann_json pf_warnings)
add_dependencies(pf_realtime_fuzz_tests pf-plant pf-mocap pf-setpoint pf-controller pf-logger pf-vehicle-ctl
                 pf-fuzz-rtps)
gtest_discover_tests(pf_realtime_fuzz_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS realtime-faults TIMEOUT 300 RUN_SERIAL TRUE)
