# pf-topic: list / echo / hz on a running system. Headers are used as "topic/<name>.hpp".
add_executable(pf-topic
  main.cpp
  topic_list.cpp
  topic_echo.cpp
  topic_hz.cpp)
target_include_directories(pf-topic PRIVATE ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(pf-topic PRIVATE pf_dds_raw pf_app pf_logger_core pf_warnings)
