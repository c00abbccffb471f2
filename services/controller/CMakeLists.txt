# The controller's decision logic (input validation and freshness, modes, failsafe) is DDS-free so it is unit-tested
# directly; the executable only moves messages.
add_library(pf_controller_core STATIC controller_core.cpp failsafe_config.cpp setpoint_mux.cpp)
target_include_directories(pf_controller_core PUBLIC ${PROJECT_SOURCE_DIR}/services)
target_link_libraries(pf_controller_core PUBLIC pf_control pf_config PRIVATE pf_warnings)

add_executable(pf-controller main.cpp controller_node.cpp)
target_link_libraries(pf-controller PRIVATE pf_controller_core pf_service_support pf_warnings)
