#pragma once
// ROS 1 md5sums, computed as genmsg does (not copied): the definition with constants first, each
// nested message type (array brackets included) replaced by that type's own md5sum, "Header"
// meaning std_msgs/Header, lines joined by '\n'; then MD5, lowercase hex.
#include <string>
#include <string_view>
#include <vector>

#include "delta/spinal/ros1_codec.hpp"

namespace delta::spinal {

struct MessageTypeInfo {
  std::string_view type;
  std::string_view variant;  // "" or the firmware generation (Imu, DesireCoord)
  std::string_view definition;
};

// Every message type the bridge speaks, in a fixed order.
const std::vector<MessageTypeInfo>& AllMessageTypes();

std::string Md5Hex(std::string_view text);
// Throws std::invalid_argument naming a nested type that is not known.
std::string Ros1Md5(std::string_view definition);

template <Ros1Message T>
const std::string& Md5Of() {
  static const std::string kMd5 = Ros1Md5(T::kDefinition);
  return kMd5;
}

}  // namespace delta::spinal
