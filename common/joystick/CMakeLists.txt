add_library(pf_joystick STATIC
  js_event.cpp
  gamepad_state.cpp
  mapping.cpp
  stick_shaping.cpp
  setpoint_integrator.cpp
  js_device.cpp)
target_include_directories(pf_joystick PUBLIC ${PROJECT_SOURCE_DIR}/common)
# Shipped mappings (mappings/NAME.yaml) are found through pf_config's data directory, like missions.
target_link_libraries(pf_joystick PUBLIC pf_control pf_config PRIVATE pf_warnings)
