add_subdirectory(inspect)
add_subdirectory(team)
add_subdirectory(perception)
add_subdirectory(keyframe)
