# pf-px4-emulator's DDS-free core: golden layouts, frames, allocation, commander rules, config.
add_executable(pf_px4_emulator_tests codec_test.cpp frames_test.cpp allocation_test.cpp commander_test.cpp
                                     vehicle_sim_test.cpp config_test.cpp)
target_link_libraries(pf_px4_emulator_tests PRIVATE pf_px4_emulator_core GTest::gtest_main pf_warnings)
target_compile_definitions(pf_px4_emulator_tests PRIVATE
  PF_PX4_EMULATOR_YAML="${PROJECT_SOURCE_DIR}/tools/px4_emulator/px4_emulator.yaml")
gtest_discover_tests(pf_px4_emulator_tests PROPERTIES LABELS unit)

# The emulator process driven over DDS (domain 231, loopback).
add_executable(pf_px4_emulator_dds_tests emulator_dds_test.cpp)
target_link_libraries(pf_px4_emulator_dds_tests PRIVATE pf_px4_emulator_core pf_realtime_stack pf_dds GTest::gtest_main pf_warnings)
target_compile_definitions(pf_px4_emulator_dds_tests PRIVATE PF_PX4_EMULATOR_BIN="$<TARGET_FILE:pf-px4-emulator>")
add_dependencies(pf_px4_emulator_dds_tests pf-px4-emulator)
gtest_discover_tests(pf_px4_emulator_dds_tests PROPERTIES LABELS dds TIMEOUT 120)
