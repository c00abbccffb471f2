add_library(pf_control STATIC pbc_controller.cpp pbc_config.cpp)
target_include_directories(pf_control PUBLIC ${PROJECT_SOURCE_DIR}/common)
target_link_libraries(pf_control PUBLIC pf_math pf_config PRIVATE pf_warnings)
