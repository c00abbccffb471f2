# pf-bag: info / export / recover on pf-logger's MCAP recordings; `play` comes from pf_bag_play.
add_executable(pf-bag main.cpp info.cpp export_csv.cpp)
target_link_libraries(pf-bag PRIVATE pf_mcap pf_logger_core pf_idl CLI11::CLI11 nlohmann_json::nlohmann_json pf_warnings)
if(TARGET pf_bag_play)
  target_link_libraries(pf-bag PRIVATE pf_bag_play)
  target_include_directories(pf-bag PRIVATE ${PROJECT_SOURCE_DIR}/tools)
  target_compile_definitions(pf-bag PRIVATE PF_HAVE_BAG_PLAY)
endif()

# Load generator for tools/bench-logger: publishes at a set rate and reports what it wrote.
add_executable(pf-bench-flood bench_flood.cpp)
target_link_libraries(pf-bench-flood PRIVATE pf_app nlohmann_json::nlohmann_json pf_warnings)
