# pf_test_files: paths and scratch files for the tests that start the project's programs.
add_library(pf_test_files STATIC test_files.cpp)
target_include_directories(pf_test_files PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(pf_test_files PRIVATE
  PF_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  PF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(pf_test_files PUBLIC GTest::gtest PRIVATE pf_warnings)

# pf_test_allocation_counter: replaces the global operator new of the program that links it, to
# count each thread's allocations; only for programs whose every test may run under it.
add_library(pf_test_allocation_counter STATIC allocation_counter.cpp)
target_include_directories(pf_test_allocation_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pf_test_allocation_counter PRIVATE pf_warnings)
