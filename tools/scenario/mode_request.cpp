#include "scenario/mode_request.hpp"

#include <algorithm>
#include <cstdio>
#include <utility>

#include "delta/runtime/error.hpp"
#include "scenario/scenario_names.hpp"

namespace delta::tools {

// One table for parsing and for the error message.
delta_msg_ModeCommandKind ModeCommandKindOf(const std::string& verb) {
  static const std::vector<std::pair<std::string, delta_msg_ModeCommandKind>> kVerbs = {
      {"arm", delta_msg_CMD_ARM},
      {"disarm", delta_msg_CMD_DISARM},
      {"takeoff", delta_msg_CMD_TAKEOFF},
      {"land", delta_msg_CMD_LAND},
      {"force-land", delta_msg_CMD_FORCE_LAND},
      {"halt", delta_msg_CMD_HALT},
      {"goto", delta_msg_CMD_GOTO},
      {"joints", delta_msg_CMD_JOINTS},
      {"stand", delta_msg_CMD_STAND},
      {"roll", delta_msg_CMD_ROLL},
      {"down", delta_msg_CMD_DOWN},
      {"fly", delta_msg_CMD_FLY},
      {"locomotion", delta_msg_CMD_LOCOMOTION},
      {"manipulation", delta_msg_CMD_MANIPULATION},
      {"grasp", delta_msg_CMD_GRASP},
      {"release", delta_msg_CMD_RELEASE},
      {"magnet", delta_msg_CMD_MAGNET}};
  const auto found =
      std::find_if(kVerbs.begin(), kVerbs.end(), [&](const auto& v) { return v.first == CliName(verb); });
  if (found == kVerbs.end()) {
    std::string names;
    for (const auto& v : kVerbs) names += (names.empty() ? "" : ", ") + v.first;
    throw runtime::ConfigError("unknown command '" + verb + "' (" + names + ")");
  }
  return found->second;
}

msg::ModeCommand MakeModeCommand(delta_msg_ModeCommandKind kind, const std::vector<double>& values,
                                 const std::string& source, uint32_t request_id) {
  msg::ModeCommand c{};
  c.request_id = request_id;
  c.kind = kind;
  c.arg_count = static_cast<uint8_t>(std::min(values.size(), std::size(c.args)));
  std::copy(values.begin(), values.begin() + c.arg_count, c.args);
  std::snprintf(c.source, sizeof c.source, "%s", source.c_str());
  return c;
}

msg::TeleopCommand MakeTeleopCommand(const teleop::TeleopFrame& f, uint32_t buttons, int64_t stamp_ns) {
  msg::TeleopCommand c{};
  c.header.sample_stamp_ns = stamp_ns;
  c.deadman = f.deadman;
  for (int i = 0; i < 3; ++i) c.linear[i] = f.linear[i];
  c.angular[2] = f.yaw;
  c.buttons = buttons;
  return c;
}

}  // namespace delta::tools
