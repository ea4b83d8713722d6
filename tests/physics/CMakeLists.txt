add_subdirectory(corridor)
add_subdirectory(pinball)
add_subdirectory(truck)
