# pf-launch: YAML-declared process launcher/supervisor. No DDS: it only starts programs.
add_library(pf_launch_core STATIC
  launch_file_parser.cpp
  substitution.cpp
  resolved_process.cpp
  child_process.cpp
  supervisor.cpp
  summary_writer.cpp
)
target_include_directories(pf_launch_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pf_launch_core
  PUBLIC yaml-cpp spdlog::spdlog
  PRIVATE nlohmann_json::nlohmann_json pf_warnings)

add_executable(pf-launch main.cpp)
target_link_libraries(pf-launch PRIVATE pf_launch_core CLI11::CLI11 spdlog::spdlog pf_warnings)
# A launch file's `arm:` runs pf-vehicle-ctl from pf-launch's own directory: build it alongside.
add_dependencies(pf-launch pf-vehicle-ctl)
