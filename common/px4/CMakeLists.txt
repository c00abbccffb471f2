# PX4 as a vehicle backend, free of DDS: frames, airframe normalisation, the offboard rules, the
# firmware-line table and the Vehicle subclass. The DDS shell is services/px4_bridge.
add_library(pf_px4 STATIC
  airframe.cpp
  frames.cpp
  offboard_supervisor.cpp
  px4_vehicle.cpp
  release.cpp
  state_conversion.cpp)
target_include_directories(pf_px4 PUBLIC ${PROJECT_SOURCE_DIR}/common)
target_link_libraries(pf_px4 PUBLIC pf_vehicle Eigen3::Eigen spdlog::spdlog PRIVATE pf_warnings)
