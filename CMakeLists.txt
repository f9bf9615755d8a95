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

# Sanitizer builds (./delta sanitize): DELTA_SANITIZE=address,undefined or thread. Every report
# is an error (no recovery), so that a test run is clean or fails. -O1 -g1 as the sanitizers'
# documentation advises (line tables are enough for their stacks). UBSan's alignment, null and
# vptr checks are left out: on this Eigen-heavy code they made a translation unit compile 6x
# slower (115 s against 19 s for ground_fast.cpp), and ASan reports null dereferences itself.
set(DELTA_SANITIZE "" CACHE STRING "sanitizers for the whole build: address,undefined | thread | empty")
if(DELTA_SANITIZE)
  add_compile_options(-fsanitize=${DELTA_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer -O1 -g1)
  if(DELTA_SANITIZE MATCHES "undefined")
    add_compile_options(-fno-sanitize=alignment,null,vptr)
  endif()
  add_link_options(-fsanitize=${DELTA_SANITIZE})
endif()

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
# JSON for metrics and summaries (written with escaping, read back in tests): nlohmann-json,
# Debian's nlohmann-json3-dev, instead of hand-made writers that did not escape strings.
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 2.1 REQUIRED)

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
