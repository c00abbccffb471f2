# Tests for pf-launch: black-box runs of the real binary plus unit tests of its core library.
add_executable(pf_launch_tests
  launcher_harness.cpp
  launcher_run_test.cpp
  launcher_refusal_test.cpp
  launcher_dry_run_test.cpp
  substitution_test.cpp
  launcher_arm_test.cpp
  launcher_network_test.cpp
)
target_link_libraries(pf_launch_tests PRIVATE pf_launch_core nlohmann_json::nlohmann_json GTest::gtest_main pf_warnings)
target_compile_definitions(pf_launch_tests PRIVATE PF_LAUNCH_BINARY="$<TARGET_FILE:pf-launch>")
# pf-vehicle-ctl: what a launch file's `arm:` runs, from pf-launch's directory.
add_dependencies(pf_launch_tests pf-launch pf-vehicle-ctl)
gtest_discover_tests(pf_launch_tests PROPERTIES LABELS launcher TIMEOUT 120)
