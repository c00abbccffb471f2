# pf-vehicle-ctl: ARM / DISARM / KILL and the vehicle's status. Headers are used as "vehicle_ctl/<name>.hpp".
# The decisions (what to send, how a status answers it, what is printed) are a library without DDS,
# unit-tested in tests/vehicle_ctl.
add_library(pf_vehicle_ctl_core STATIC vehicle_ctl.cpp)
target_include_directories(pf_vehicle_ctl_core PUBLIC ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(pf_vehicle_ctl_core PUBLIC pf_idl nlohmann_json::nlohmann_json PRIVATE pf_warnings)

add_executable(pf-vehicle-ctl main.cpp commands.cpp vehicle_link.cpp)
target_link_libraries(pf-vehicle-ctl PRIVATE pf_vehicle_ctl_core pf_app pf_warnings)
