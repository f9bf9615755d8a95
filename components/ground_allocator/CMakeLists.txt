# Ground allocator component: attitude control on the contact frames and ground allocation.
add_library(delta_ground_allocator STATIC src/ground_allocator_component.cpp)
target_include_directories(delta_ground_allocator PUBLIC include)
target_link_libraries(delta_ground_allocator PUBLIC delta_runtime delta_allocation delta_control delta_model PRIVATE delta_component_support)
target_compile_definitions(delta_ground_allocator PRIVATE DELTA_DEFAULT_ROBOT="${CMAKE_SOURCE_DIR}/config/robot_delta.yaml")

delta_add_gtest(ground_allocator_tests LABEL unit
  SOURCES test/ground_allocator_test.cpp
  LIBS delta_ground_allocator)
