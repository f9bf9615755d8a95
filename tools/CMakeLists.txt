add_subdirectory(host)
add_subdirectory(launch)
add_subdirectory(analysis)
add_subdirectory(cli)
