add_subdirectory(plot)
add_subdirectory(reproduce)
add_subdirectory(flight_report)
add_subdirectory(launcher)
