# Spinal bridge: the host side of the board's rosserial link (pure protocol logic here; the
# serial port and DDS adapter come with the bridge component).
add_library(delta_spinal_bridge STATIC src/rosserial_host.cpp src/serial_port.cpp src/spinal_bridge_component.cpp)
target_include_directories(delta_spinal_bridge PUBLIC include)
target_link_libraries(delta_spinal_bridge PUBLIC delta_spinal delta_runtime)

delta_add_gtest(spinal_bridge_tests LABEL unit
  SOURCES test/rosserial_host_test.cpp test/serial_port_test.cpp
  LIBS delta_spinal_bridge)
