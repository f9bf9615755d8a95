# The component runtime: DDS layer, QoS registry, component model, executors, parameters,
# host process, lockstep, bringup parsing, logging.
file(READ ${CMAKE_SOURCE_DIR}/config/cyclonedds.xml DELTA_DEFAULT_CYCLONE_XML)
configure_file(src/default_config.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/default_config.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/config/cyclonedds.xml)

add_library(delta_runtime STATIC
  src/bringup.cpp
  src/command_claims.cpp
  src/lockstep_parties.cpp
  src/dds_config.cpp
  src/host_dds_config.cpp
  src/security_config.cpp
  src/executor.cpp
  src/host.cpp
  src/liveness_monitor.cpp
  src/lockstep.cpp
  src/logging.cpp
  src/parameters.cpp
  src/participant.cpp
  src/qos.cpp
  src/thread_policy.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/default_config.cpp)
target_include_directories(delta_runtime PUBLIC include)
target_link_libraries(delta_runtime PUBLIC delta_core delta_msgs CycloneDDS::ddsc yaml-cpp spdlog::spdlog Threads::Threads)
