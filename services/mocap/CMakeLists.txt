add_executable(pf-mocap main.cpp mocap_config.cpp backend_factory.cpp sim_backend.cpp dds_pose_sink.cpp)
target_link_libraries(pf-mocap PRIVATE pf_service_support pf_warnings)
