# pf-joystick-emulate: scripted stick sessions into a FIFO (tests, demos, machines without a pad).
add_library(pf_stick_script STATIC stick_script.cpp fifo_gamepad.cpp)
target_include_directories(pf_stick_script PUBLIC ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(pf_stick_script PUBLIC pf_joystick PRIVATE pf_warnings)

add_executable(pf-joystick-emulate main.cpp)
target_link_libraries(pf-joystick-emulate PRIVATE pf_stick_script CLI11::CLI11 pf_warnings)
