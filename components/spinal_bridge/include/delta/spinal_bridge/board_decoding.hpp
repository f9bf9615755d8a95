#pragma once
// The board's sensor messages as the stack's samples: units, servo kinds and links, validity.
#include <span>
#include <string>

#include "delta/msg/messages.hpp"

namespace delta::spinal_bridge {

// `variant` is the firmware generation the announced md5 selected ("delta-fork" or master).
msg::ImuSample DecodeImu(const std::string& variant, std::span<const uint8_t> payload);
msg::ServoStates DecodeServoStates(std::span<const uint8_t> payload);

}  // namespace delta::spinal_bridge
