#pragma once
// Requests to the mode supervisor, as `delta cmd` and the joystick client send them: one table
// of request names (kebab-case; snake_case aliases) and the ModeCommand they make; and the
// client's teleop sample.
#include <cstdint>
#include <string>
#include <vector>

#include "delta/msg/messages.hpp"
#include "teleop_mapper.hpp"

namespace delta::tools {

// "takeoff" -> CMD_TAKEOFF; runtime::ConfigError listing the names for an unknown one.
delta_msg_ModeCommandKind ModeCommandKindOf(const std::string& name);

msg::ModeCommand MakeModeCommand(delta_msg_ModeCommandKind kind, const std::vector<double>& values,
                                 const std::string& source, uint32_t request_id);

// The teleop sample the joystick client publishes for one mapped pad frame.
msg::TeleopCommand MakeTeleopCommand(const teleop::TeleopFrame& f, uint32_t buttons, int64_t stamp_ns);

}  // namespace delta::tools
