add_library(pf_mission STATIC mission.cpp)
target_include_directories(pf_mission PUBLIC ${PROJECT_SOURCE_DIR}/common)
target_link_libraries(pf_mission PUBLIC pf_control pf_config PRIVATE pf_warnings)
