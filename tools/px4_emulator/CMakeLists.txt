# pf-px4-emulator: a PX4 flight controller as seen over DDS, the counterpart pf-px4-bridge is
# tested against. It must stay independent of the bridge: nothing here may include or link
# common/px4, services/px4_bridge or the px4_msgs types generated from idl/px4.

# DDS-free core: XCDR1 codec, frames, quad-X allocation, commander, simulated vehicle, config, report.
add_library(pf_px4_emulator_core STATIC
  px4_codec.cpp
  frames.cpp
  allocation.cpp
  commander.cpp
  vehicle_sim.cpp
  emulator_config.cpp
  report.cpp)
target_include_directories(pf_px4_emulator_core PUBLIC ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(pf_px4_emulator_core
  PUBLIC pf_sim pf_config Eigen3::Eigen nlohmann_json::nlohmann_json spdlog::spdlog
  PRIVATE pf_warnings)

add_executable(pf-px4-emulator main.cpp)
target_link_libraries(pf-px4-emulator PRIVATE pf_px4_emulator_core pf_app CLI11::CLI11 pf_warnings)
