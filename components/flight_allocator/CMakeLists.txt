# Flight allocator component: position/attitude PID and nonlinear allocation.
add_library(delta_flight_allocator STATIC src/flight_allocator_component.cpp)
target_include_directories(delta_flight_allocator PUBLIC include)
target_link_libraries(delta_flight_allocator PUBLIC delta_runtime delta_allocation delta_control delta_model PRIVATE delta_component_support)
target_compile_definitions(delta_flight_allocator PRIVATE DELTA_DEFAULT_ROBOT="${CMAKE_SOURCE_DIR}/config/robot_delta.yaml")

delta_add_gtest(flight_allocator_tests LABEL unit
  SOURCES test/flight_allocator_test.cpp
  LIBS delta_flight_allocator)
