# The joystick teleop client's library (delta teleop): the Linux joystick device, pad layouts
# (config/joystick/), the mapping of sticks and chords to teleop commands and requests.
add_library(delta_teleop STATIC joystick_device.cpp js_recording.cpp pad.cpp recorded_pad.cpp teleop_mapper.cpp)
target_include_directories(delta_teleop PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(delta_teleop PUBLIC delta_core Eigen3::Eigen yaml-cpp)

delta_add_gtest(teleop_tests LABEL unit
  SOURCES test/teleop_test.cpp
  LIBS delta_teleop)
