# Replay and inspection tools against real processes (fork/exec, stopped by PID). DDS domains
# 147..149, 155, 156, 164 and 165 belong to these tests.
# Paths are spelled from PROJECT_SOURCE_DIR so this file also works when include()d.
set(PF_REPLAY_TEST_DIR ${PROJECT_SOURCE_DIR}/tests/replay)
add_executable(pf_replay_tests
  ${PF_REPLAY_TEST_DIR}/child_process.cpp
  ${PF_REPLAY_TEST_DIR}/csv_recording.cpp
  ${PF_REPLAY_TEST_DIR}/lockstep_replay_test.cpp
  ${PF_REPLAY_TEST_DIR}/play_rate_test.cpp
  ${PF_REPLAY_TEST_DIR}/topic_tool_test.cpp)
target_include_directories(pf_replay_tests PRIVATE ${PF_REPLAY_TEST_DIR})
target_link_libraries(pf_replay_tests PRIVATE pf_app pf_test_files pf_mcap pf_logger_core GTest::gtest_main nlohmann_json::nlohmann_json pf_warnings)
add_dependencies(pf_replay_tests pf-bag-play pf-topic pf-plant pf-mocap pf-setpoint pf-controller pf-logger pf-launch)
gtest_discover_tests(pf_replay_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS integration TIMEOUT 900)
