# pf-logger's tests: CSV format units, the recording core driven in-process over DDS, and the
# pf-logger executable itself. Included from tests/integration/CMakeLists.txt with
#   include(${CMAKE_CURRENT_SOURCE_DIR}/logger_tests.cmake)
add_executable(pf_logger_tests
  ${CMAKE_CURRENT_LIST_DIR}/logger_test_main.cpp
  ${CMAKE_CURRENT_LIST_DIR}/logger_csv_format_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/logger_recorder_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/logger_process_test.cpp)
target_link_libraries(pf_logger_tests PRIVATE pf_logger_core GTest::gtest nlohmann_json::nlohmann_json pf_warnings)
target_compile_definitions(pf_logger_tests PRIVATE PF_LOGGER_EXE="$<TARGET_FILE:pf-logger>")
add_dependencies(pf_logger_tests pf-logger pf-bag)
# DDS domains 150..154, 157 and 158 belong to these tests, one per test, so ctest may run them in parallel.
gtest_discover_tests(pf_logger_tests
  DISCOVERY_TIMEOUT 30
  PROPERTIES LABELS integration TIMEOUT 120)
