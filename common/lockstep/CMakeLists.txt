add_library(pf_lockstep STATIC lookahead.cpp ack_ledger.cpp sensor_counts.cpp recording_progress.cpp)
target_include_directories(pf_lockstep PUBLIC ${PROJECT_SOURCE_DIR}/common)
target_link_libraries(pf_lockstep PRIVATE pf_warnings)
