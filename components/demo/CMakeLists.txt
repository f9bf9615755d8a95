add_library(delta_demo_components STATIC pose_source.cpp pose_echo.cpp bench_ping_pong.cpp)
target_include_directories(delta_demo_components PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(delta_demo_components PUBLIC delta_runtime)
