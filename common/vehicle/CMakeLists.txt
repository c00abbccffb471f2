# The vehicle seam (no DDS): the safety every backend inherits. Backends: sim/ (the simulator).
add_library(pf_vehicle STATIC vehicle.cpp)
target_include_directories(pf_vehicle PUBLIC ${PROJECT_SOURCE_DIR}/common)
target_link_libraries(pf_vehicle PUBLIC Eigen3::Eigen spdlog::spdlog PRIVATE pf_warnings)
