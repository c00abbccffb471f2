add_executable(pf-reproduce main.cpp reproduce_report.cpp)
target_link_libraries(pf-reproduce PRIVATE pf_sim pf_plot CLI11::CLI11 nlohmann_json::nlohmann_json spdlog::spdlog pf_warnings)
