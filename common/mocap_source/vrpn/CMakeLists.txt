# pf_vrpn: VRPN tracker client over TCP (stream decoder + client); layout in vrpn_protocol.hpp.
add_library(pf_vrpn STATIC vrpn_protocol.cpp vrpn_client.cpp)
target_link_libraries(pf_vrpn PUBLIC pf_mocap_frame PRIVATE pf_warnings)
