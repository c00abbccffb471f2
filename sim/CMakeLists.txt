add_library(pf_sim STATIC quadrotor.cpp measurement.cpp loop_timing.cpp frame_schedule.cpp closed_loop.cpp plant.cpp sim_vehicle.cpp flight_metrics.cpp flight_csv.cpp command_latency.cpp wakeup_tally.cpp periodic_schedule.cpp frame_nap.cpp)
target_include_directories(pf_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pf_sim PUBLIC pf_control pf_mission pf_math pf_vehicle PRIVATE pf_lockstep pf_warnings)
