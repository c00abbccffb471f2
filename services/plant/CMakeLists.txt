add_executable(pf-plant main.cpp plant_config.cpp plant_node.cpp)
target_link_libraries(pf-plant PRIVATE pf_service_support nlohmann_json::nlohmann_json pf_warnings)
