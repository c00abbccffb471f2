# pf-vehicle-ctl's decisions (no DDS). The vehicle base is linked so that the refusal texts the
# tool recognises are the ones the vehicle really produces.
add_executable(pf_vehicle_ctl_tests vehicle_ctl_test.cpp)
target_link_libraries(pf_vehicle_ctl_tests PRIVATE pf_vehicle_ctl_core pf_vehicle GTest::gtest_main pf_warnings)
gtest_discover_tests(pf_vehicle_ctl_tests PROPERTIES LABELS unit)
