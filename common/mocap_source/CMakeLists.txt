# What any motion-capture client delivers (frame.hpp); the protocol clients live in subdirectories.
add_library(pf_mocap_frame STATIC frame.cpp)
target_include_directories(pf_mocap_frame PUBLIC ${PROJECT_SOURCE_DIR}/common)
target_link_libraries(pf_mocap_frame PUBLIC Eigen3::Eigen PRIVATE pf_warnings)

add_subdirectory(natnet)
add_subdirectory(vrpn)

# The source interface, axes presets, velocity estimate and frame processing pf-mocap applies to any
# system, and the mock source. No DDS, no sockets.
add_library(pf_mocap_source STATIC axes.cpp velocity_estimator.cpp frame_processor.cpp mock_source.cpp)
target_link_libraries(pf_mocap_source PUBLIC pf_mocap_frame PRIVATE pf_warnings)
