# The pilot (sticks and buttons -> set-points and arming actions, who commands) is DDS-free and
# unit-tested; the executable only moves events and messages.
add_library(pf_joystick_pilot STATIC pilot.cpp joystick_config.cpp)
target_include_directories(pf_joystick_pilot PUBLIC ${PROJECT_SOURCE_DIR}/services)
target_link_libraries(pf_joystick_pilot PUBLIC pf_joystick pf_vehicle pf_config PRIVATE pf_warnings)

add_executable(pf-joystick main.cpp joystick_node.cpp)
target_link_libraries(pf-joystick PRIVATE pf_joystick_pilot pf_service_support pf_warnings)
