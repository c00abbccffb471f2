# pf-px4-bridge: the PX4 vehicle backend (common/px4) behind DDS, on PX4's own topics.
add_library(pf_px4_bridge STATIC bridge_config.cpp px4_bridge_node.cpp)
target_include_directories(pf_px4_bridge PUBLIC ${PROJECT_SOURCE_DIR}/services)
target_link_libraries(pf_px4_bridge PUBLIC pf_px4 pf_px4_msgs pf_service_support PRIVATE pf_warnings)

add_executable(pf-px4-bridge main.cpp)
target_link_libraries(pf-px4-bridge PRIVATE pf_px4_bridge pf_warnings)
