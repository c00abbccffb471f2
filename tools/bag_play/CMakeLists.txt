# `play` subcommand of pf-bag; headers are used as "bag_play/<name>.hpp".
add_library(pf_bag_play STATIC
  recorded_channels.cpp
  timed_play.cpp
  lockstep_replay.cpp
  play_command.cpp)
target_include_directories(pf_bag_play PUBLIC ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(pf_bag_play
  PUBLIC pf_dds_raw pf_mcap pf_app CLI11::CLI11
  PRIVATE pf_logger_core pf_service_support spdlog::spdlog pf_warnings)

add_executable(pf-bag-play main.cpp)
target_link_libraries(pf-bag-play PRIVATE pf_bag_play pf_warnings)

# Bench helper for tools/bench-play (synthetic recording at real-time flight rates).
add_executable(pf-bag-bench-synth bench_synth.cpp)
target_link_libraries(pf-bag-bench-synth PRIVATE pf_mcap pf_logger_core pf_app pf_warnings)
