# What the service shells share beyond pf_app: message <-> Eigen conversion, the event queue that
# moves DDS callbacks onto the service's own thread, and the lockstep vocabulary.
# The clock modes alone, for DDS-free libraries that read them from a config.
add_library(pf_clock_mode STATIC clock_mode.cpp)
target_include_directories(pf_clock_mode PUBLIC ${PROJECT_SOURCE_DIR}/services)
target_link_libraries(pf_clock_mode PRIVATE pf_warnings)

add_library(pf_service_support STATIC msg_convert.cpp peer_tracker.cpp fault.cpp vehicle_status_message.cpp)
target_include_directories(pf_service_support PUBLIC ${PROJECT_SOURCE_DIR}/services)
target_link_libraries(pf_service_support PUBLIC pf_app pf_sim pf_config pf_clock_mode pf_lockstep PRIVATE pf_warnings)
