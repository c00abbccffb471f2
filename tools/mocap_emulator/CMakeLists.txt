# Protocol emulators for motion-capture servers (tests and demos; loopback only).
add_library(pf_natnet_emulator STATIC natnet_server.cpp)
target_include_directories(pf_natnet_emulator PUBLIC ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(pf_natnet_emulator PUBLIC pf_mocap_frame PRIVATE pf_warnings)

# VRPN tracker server (encoding written independently of pf_vrpn, which it must not link).
add_library(pf_vrpn_emulator STATIC vrpn_server.cpp)
target_include_directories(pf_vrpn_emulator PUBLIC ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(pf_vrpn_emulator PUBLIC pf_mocap_frame PRIVATE pf_warnings)

# pf-mocap-emulator natnet|vrpn: either server fed with the simulated truth over DDS.
add_executable(pf-mocap-emulator main.cpp)
target_link_libraries(pf-mocap-emulator PRIVATE pf_natnet_emulator pf_vrpn_emulator pf_mocap_replay pf_app CLI11::CLI11
                      pf_warnings)
