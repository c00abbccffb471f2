add_library(pf_flight_log STATIC flight_log.cpp csv_table.cpp)
target_include_directories(pf_flight_log PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pf_flight_log PUBLIC pf_sim PRIVATE pf_warnings)

add_executable(pf-flight-report main.cpp)
target_link_libraries(pf-flight-report PRIVATE pf_flight_log pf_report pf_plot CLI11::CLI11 spdlog::spdlog pf_warnings)
