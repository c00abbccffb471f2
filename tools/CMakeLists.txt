add_subdirectory(plot)
add_subdirectory(reproduce)
add_subdirectory(launcher)
