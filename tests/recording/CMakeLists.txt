# pf_recording_tests: the MCAP recording end to end (independent reader, nothing lost, damaged
# files, killed logger). Multi-process; DDS domains 140..146.
add_executable(pf_recording_tests
  recording_tests.cpp
  csv_table.cpp
  ${PROJECT_SOURCE_DIR}/tests/integration/stack_harness.cpp)
target_include_directories(pf_recording_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/integration)
target_link_libraries(pf_recording_tests PRIVATE pf_mcap pf_test_files GTest::gtest_main nlohmann_json::nlohmann_json pf_warnings)
target_compile_definitions(pf_recording_tests PRIVATE
  PF_RECORDING_NODE_DEPS="${CMAKE_BINARY_DIR}/recording_node_deps")
# The programs the tests run.
add_dependencies(pf_recording_tests pf-launch pf-logger pf-plant pf-mocap pf-setpoint pf-controller pf-bag)
# Parallel with the other tests is fine: these flights run with the plant's recorder window
# (--end-ack-from logger), so a logger starved of CPU slows the run instead of losing samples.
gtest_discover_tests(pf_recording_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS integration TIMEOUT 900)
