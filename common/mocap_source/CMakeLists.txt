# What any motion-capture client delivers (frame.hpp); the protocol clients live in subdirectories.
add_library(pf_mocap_frame STATIC frame.cpp)
target_include_directories(pf_mocap_frame PUBLIC ${PROJECT_SOURCE_DIR}/common)
target_link_libraries(pf_mocap_frame PUBLIC Eigen3::Eigen PRIVATE pf_warnings)

add_subdirectory(natnet)
