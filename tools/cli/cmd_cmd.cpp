// delta cmd arm|disarm|takeoff|land|force-land|halt|goto X Y Z [YAW]|joints Q1 Q2 [...]|stand|roll PITCH_RATE
// [YAW_RATE]|down|fly: a request to
// the mode supervisor, answered through the latched mode state (accepted, or refused with the reason).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include "cli_args.hpp"
#include "commands.hpp"
#include "delta/runtime/error.hpp"
#include "delta/runtime/logging.hpp"
#include "delta/runtime/topic.hpp"

namespace delta::tools {

int CmdCmd(int argc, char** argv) {
  auto flags = kDdsFlags;
  flags.push_back("--timeout");
  Args a(argc, argv, 2, flags, {});
  runtime::ConfigureLogging(a.Get("--log-level", "warn"));
  constexpr const char* kUsage = "usage: delta cmd arm|disarm|takeoff|land|force-land|halt|goto X Y Z [YAW]|joints Q1 Q2 [...]|stand|roll PITCH_RATE [YAW_RATE]|down|fly|locomotion|manipulation";
  if (a.positional().empty()) throw runtime::ConfigError(kUsage);
  const std::string verb = a.positional()[0];
  delta_msg_ModeCommandKind kind;
  if (verb == "arm") kind = delta_msg_CMD_ARM;
  else if (verb == "disarm") kind = delta_msg_CMD_DISARM;
  else if (verb == "takeoff") kind = delta_msg_CMD_TAKEOFF;
  else if (verb == "land") kind = delta_msg_CMD_LAND;
  else if (verb == "force-land") kind = delta_msg_CMD_FORCE_LAND;
  else if (verb == "halt") kind = delta_msg_CMD_HALT;
  else if (verb == "goto") kind = delta_msg_CMD_GOTO;
  else if (verb == "joints") kind = delta_msg_CMD_JOINTS;
  else if (verb == "stand") kind = delta_msg_CMD_STAND;
  else if (verb == "roll") kind = delta_msg_CMD_ROLL;
  else if (verb == "down") kind = delta_msg_CMD_DOWN;
  else if (verb == "fly") kind = delta_msg_CMD_FLY;
  else if (verb == "locomotion") kind = delta_msg_CMD_LOCOMOTION;
  else if (verb == "manipulation") kind = delta_msg_CMD_MANIPULATION;
  else throw runtime::ConfigError("delta cmd: unknown command '" + verb +
                                  "' (arm, disarm, takeoff, land, force-land, halt, goto, joints, stand, roll, down, fly, locomotion, manipulation)");
  // Numbers after the verb; how many a verb needs is the supervisor's to check (it knows the robot).
  std::vector<double> values;
  for (size_t i = 1; i < a.positional().size(); ++i) {
    const std::string& v = a.positional()[i];
    char* end = nullptr;
    const double d = std::strtod(v.c_str(), &end);
    if (v.empty() || *end != '\0') throw runtime::ConfigError("delta cmd " + verb + ": argument " + std::to_string(i) + " '" + v + "' is not a number");
    values.push_back(d);
  }
  if (values.size() > std::size(msg::ModeCommand{}.args)) throw runtime::ConfigError("delta cmd " + verb + ": at most 8 values");
  const bool takes_values = kind == delta_msg_CMD_GOTO || kind == delta_msg_CMD_JOINTS || kind == delta_msg_CMD_ROLL;
  if (takes_values == values.empty()) throw runtime::ConfigError(std::string("delta cmd ") + verb + (takes_values ? ": values missing; " : ": takes no values; ") + kUsage);
  runtime::Participant p(DdsFromArgs(a), {"delta-cli", ""});
  runtime::Writer<msg::ModeCommand> w(p, msg::topic::kModeCommand, msg::QosClass::kRequest);
  runtime::Reader<msg::ModeState> state(p, msg::topic::kModeState, msg::QosClass::kLatched);
  const double timeout = a.GetDouble("--timeout", 3.0);
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  while (w.matched() == 0 && elapsed() < timeout) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  if (w.matched() == 0) {
    std::fprintf(stderr, "delta cmd: no mode supervisor on domain %d\n", p.config().domain_id);
    return 1;
  }
  msg::ModeCommand c{};
  c.request_id = static_cast<uint32_t>(getpid()) * 100u + static_cast<uint32_t>(kind);
  c.kind = kind;
  c.arg_count = static_cast<uint8_t>(values.size());
  std::copy(values.begin(), values.end(), c.args);
  std::snprintf(c.source, sizeof c.source, "cli");
  w.Write(c);
  msg::ModeState s{};
  while (elapsed() < timeout) {
    if (state.TakeLatest(s) && s.last_request_id == c.request_id) {
      if (!s.last_request_accepted) {
        std::fprintf(stderr, "delta cmd %s: refused: %s\n", verb.c_str(), s.last_request_error);
        return 1;
      }
      std::printf("%s accepted; flight state %s, ground mode %s (%s)\n", verb.c_str(), std::string(msg::EnumName(s.flight_state)).c_str(),
                  std::string(msg::EnumName(s.ground_mode)).c_str(), s.last_transition_reason);
      return 0;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::fprintf(stderr, "delta cmd %s: no answer within %.1f s\n", verb.c_str(), timeout);
  return 1;
}

}  // namespace delta::tools
