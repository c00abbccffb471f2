# OptiTrack NatNet: packet parser and unicast UDP client (POSIX sockets), written from NATNET.md.
add_library(pf_natnet STATIC natnet_parser.cpp natnet_client.cpp)
target_include_directories(pf_natnet PUBLIC ${PROJECT_SOURCE_DIR}/common)
target_link_libraries(pf_natnet PUBLIC pf_mocap_frame PRIVATE pf_warnings)
