add_library(pf_config STATIC yaml_config.cpp data_path.cpp)
target_include_directories(pf_config PUBLIC ${PROJECT_SOURCE_DIR}/common)
target_link_libraries(pf_config PUBLIC yaml-cpp Eigen3::Eigen PRIVATE pf_warnings)
# Shipped data (profiles, missions, launch files) is found relative to the source tree unless PF_DATA_DIR says otherwise.
target_compile_definitions(pf_config PRIVATE PF_SOURCE_DATA_DIR="${PF_DATA_DIR}")
