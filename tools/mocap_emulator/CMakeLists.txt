# Protocol emulators for motion-capture servers (tests and demos; loopback only).
add_library(pf_natnet_emulator STATIC natnet_server.cpp)
target_include_directories(pf_natnet_emulator PUBLIC ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(pf_natnet_emulator PUBLIC pf_mocap_frame PRIVATE pf_warnings)
