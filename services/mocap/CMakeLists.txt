# The replay source alone: pf-mocap-emulator serves recordings with it and links no client.
add_library(pf_mocap_replay STATIC replay_source.cpp)
target_include_directories(pf_mocap_replay PUBLIC ${PROJECT_SOURCE_DIR}/services)
target_link_libraries(pf_mocap_replay PUBLIC pf_mocap_source pf_bag_play pf_config pf_clock_mode PRIVATE pf_logger_core pf_warnings)

# The config (with the body map), the source factory and the sources: no DDS participant, unit-tested
# without one (the replay source decodes recorded CDR with the generated types).
add_library(pf_mocap_shell STATIC mocap_config.cpp source_factory.cpp natnet_source.cpp vrpn_source.cpp)
target_include_directories(pf_mocap_shell PUBLIC ${PROJECT_SOURCE_DIR}/services)
target_link_libraries(pf_mocap_shell PUBLIC pf_mocap_replay pf_natnet pf_vrpn pf_config pf_clock_mode PRIVATE pf_warnings)

add_executable(pf-mocap main.cpp backend_factory.cpp sim_backend.cpp source_backend.cpp dds_pose_sink.cpp)
target_link_libraries(pf-mocap PRIVATE pf_mocap_shell pf_service_support pf_warnings)
