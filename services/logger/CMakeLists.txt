# pf-logger: the recording core is a library so tests drive it in-process, without main().
add_library(pf_logger_core STATIC
  csv_format.cpp
  csv_sink.cpp
  recorder.cpp
  mcap_sink.cpp)
target_include_directories(pf_logger_core PUBLIC ${PROJECT_SOURCE_DIR}/services)
target_link_libraries(pf_logger_core
  PUBLIC pf_app pf_mcap pf_lockstep
  PRIVATE pf_idl_source nlohmann_json::nlohmann_json spdlog::spdlog pf_warnings)

add_executable(pf-logger main.cpp)
target_link_libraries(pf-logger PRIVATE pf_logger_core pf_app pf_warnings)

# Tests: tests/integration/logger_tests.cmake (pf_logger_tests).
