add_subdirectory(host)
add_subdirectory(launch)
add_subdirectory(cli)
