add_executable(pf_dds_tests
  main.cpp
  dds_test_support.cpp
  app_test.cpp
  environment_test.cpp
  idl_test.cpp
  locators_test.cpp
  profiles_test.cpp
  realtime_qos_test.cpp
  rtps_screen_test.cpp
  pubsub_test.cpp
  spdp_capture_test.cpp
  stop_signal_test.cpp
  shm_startup_warning_test.cpp
  thread_id_cache_test.cpp
  network_setup_test.cpp
  discovery_restart_test.cpp)
target_link_libraries(pf_dds_tests PRIVATE pf_app pf_dds pf_fuzz_rtps GTest::gtest pf_warnings)
# Each test picks its own DDS domain (100..119, and 129), so ctest may run them in parallel.
gtest_discover_tests(pf_dds_tests
  DISCOVERY_TIMEOUT 30
  PROPERTIES LABELS dds TIMEOUT 120)

# Its own program: pf_test_allocation_counter replaces the global operator new (domain 138).
add_executable(pf_dds_hot_path_tests main.cpp dds_test_support.cpp dds_hot_path_test.cpp)
target_link_libraries(pf_dds_hot_path_tests PRIVATE pf_app pf_dds pf_test_allocation_counter GTest::gtest pf_warnings)
gtest_discover_tests(pf_dds_hot_path_tests DISCOVERY_TIMEOUT 30 PROPERTIES LABELS dds TIMEOUT 120)
