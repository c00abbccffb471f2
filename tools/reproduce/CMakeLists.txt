# The report (seed statistics, table, JSON) is shared with pf-flight-report, which analyses a
# distributed flight: both must print the same numbers the same way.
add_library(pf_report STATIC reproduce_report.cpp)
target_include_directories(pf_report PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pf_report PUBLIC pf_sim nlohmann_json::nlohmann_json PRIVATE spdlog::spdlog pf_warnings)

add_executable(pf-reproduce main.cpp)
target_link_libraries(pf-reproduce PRIVATE pf_report pf_plot CLI11::CLI11 spdlog::spdlog pf_warnings)
