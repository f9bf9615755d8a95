add_library(delta_test_support STATIC support/test_domain.cpp support/child_process.cpp)
target_include_directories(delta_test_support PUBLIC support)
target_compile_definitions(delta_test_support PRIVATE
  DELTA_DEFAULT_BIN_DIR="${CMAKE_BINARY_DIR}/bin" DELTA_DEFAULT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(delta_test_support PUBLIC delta_runtime GTest::gtest GTest::gtest_main GTest::gmock)

add_subdirectory(runtime)
add_subdirectory(component)
