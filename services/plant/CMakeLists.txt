add_executable(pf-plant main.cpp plant_config.cpp plant_node.cpp)
target_link_libraries(pf-plant PRIVATE pf_service_support pf_warnings)
