# The Spinal flight controller's wire protocol: ROS 1 serialization of the spinal messages,
# md5sums computed as genmsg does, rosserial v2 framing. Shared by the bridge and the emulated
# board; no I/O.
add_library(delta_spinal STATIC src/md5.cpp src/frame.cpp src/board_link.cpp)
target_include_directories(delta_spinal PUBLIC include)
# OpenSSL's libcrypto for MD5 (the ROS 1 md5sum of message definitions): a well-kept
# implementation instead of hand-written crypto.
target_link_libraries(delta_spinal PUBLIC delta_core PRIVATE OpenSSL::Crypto)

delta_add_gtest(spinal_tests LABEL unit
  SOURCES test/messages_test.cpp test/frame_test.cpp
  LIBS delta_spinal)
