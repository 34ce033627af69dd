# Unit tests sit in a folder named after their module; process-level tests,
# which start the real programs, in process/.
add_subdirectory(core)
add_subdirectory(shm)
add_subdirectory(process)
