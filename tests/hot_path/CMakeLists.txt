# Its own program: pf_test_allocation_counter replaces the global operator new for everything
# linked here. pf_service_support brings the generated message types (no participant is made).
add_executable(pf_hot_path_tests hot_path_test.cpp)
target_link_libraries(pf_hot_path_tests PRIVATE pf_sim pf_controller_core pf_vehicle pf_service_support
                                                pf_test_allocation_counter GTest::gtest_main pf_warnings)
gtest_discover_tests(pf_hot_path_tests PROPERTIES LABELS unit)
