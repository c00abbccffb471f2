add_executable(pf-setpoint main.cpp setpoint_source.cpp setpoint_node.cpp)
target_link_libraries(pf-setpoint PRIVATE pf_service_support pf_warnings)
