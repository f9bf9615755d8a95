add_library(delta_cli_common STATIC cli_args.cpp dds_flags.cpp tool_paths.cpp)
target_include_directories(delta_cli_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(delta_cli_common PRIVATE DELTA_SOURCE_DIR_DEFAULT="${CMAKE_SOURCE_DIR}")
# CLI11 (Debian libcli11-dev): typed flags, generated help and precise errors for the verbs that
# use it, instead of growing the hand-written Args parser.
target_link_libraries(delta_cli_common PUBLIC delta_runtime CLI11::CLI11)

add_executable(delta_host main.cpp)
target_link_libraries(delta_host PRIVATE delta_cli_common delta_components delta_demo_components)
