# Spinal bridge: the host side of the board's rosserial link (RosserialHost: pure protocol logic;
# SpinalLink: the serial device and its I/O) and the component that puts it on DDS.
add_library(delta_spinal_bridge STATIC
  src/board_decoding.cpp
  src/command_frames.cpp
  src/link_report.cpp
  src/rosserial_host.cpp
  src/serial_port.cpp
  src/spinal_bridge_component.cpp
  src/spinal_link.cpp
  src/spinal_link_io_thread.cpp)
target_include_directories(delta_spinal_bridge PUBLIC include)
target_link_libraries(delta_spinal_bridge PUBLIC delta_spinal delta_runtime)

delta_add_gtest(spinal_bridge_tests LABEL unit
  SOURCES test/link_rate_test.cpp test/rosserial_host_test.cpp test/serial_port_test.cpp
  LIBS delta_spinal_bridge)
