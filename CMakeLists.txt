cmake_minimum_required(VERSION 3.22)
project(delta VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

add_compile_options(-Wall -Wextra -Wpedantic $<$<COMPILE_LANGUAGE:CXX>:-Wno-missing-field-initializers>)

find_package(CycloneDDS REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(NLopt REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(GTest REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
find_package(mujoco REQUIRED)

# Source-tree locations baked into binaries so that they find the project's
# default configuration without depending on the working directory.
set(DELTA_SOURCE_DIR ${CMAKE_SOURCE_DIR})
set(DELTA_BINARY_DIR ${CMAKE_BINARY_DIR})

enable_testing()
include(cmake/DeltaTesting.cmake)

add_subdirectory(idl)
add_subdirectory(runtime)
add_subdirectory(components)
add_subdirectory(tools)
add_subdirectory(tests)

# Benchmarks print figures (ratios against baselines measured in the same run); never tests.
add_custom_target(bench
  COMMAND $<TARGET_FILE:delta> bench dds
  DEPENDS delta delta_host
  USES_TERMINAL)
