// delta cmd arm|disarm|takeoff|land|force-land|halt: a request to the mode supervisor, answered
// through the latched mode state (accepted, or refused with the reason).
#include <unistd.h>

#include <chrono>
#include <cstdio>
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
  if (a.positional().empty()) throw runtime::ConfigError("usage: delta cmd arm|disarm|takeoff|land|force-land|halt");
  const std::string verb = a.positional()[0];
  delta_msg_ModeCommandKind kind;
  if (verb == "arm") kind = delta_msg_CMD_ARM;
  else if (verb == "disarm") kind = delta_msg_CMD_DISARM;
  else if (verb == "takeoff") kind = delta_msg_CMD_TAKEOFF;
  else if (verb == "land") kind = delta_msg_CMD_LAND;
  else if (verb == "force-land") kind = delta_msg_CMD_FORCE_LAND;
  else if (verb == "halt") kind = delta_msg_CMD_HALT;
  else throw runtime::ConfigError("delta cmd: unknown command '" + verb + "' (arm, disarm, takeoff, land, force-land, halt)");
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
  std::snprintf(c.source, sizeof c.source, "cli");
  w.Write(c);
  msg::ModeState s{};
  while (elapsed() < timeout) {
    if (state.TakeLatest(s) && s.last_request_id == c.request_id) {
      if (!s.last_request_accepted) {
        std::fprintf(stderr, "delta cmd %s: refused: %s\n", verb.c_str(), s.last_request_error);
        return 1;
      }
      std::printf("%s accepted; flight state %s (%s)\n", verb.c_str(), std::string(msg::EnumName(s.flight_state)).c_str(), s.last_transition_reason);
      return 0;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::fprintf(stderr, "delta cmd %s: no answer within %.1f s\n", verb.c_str(), timeout);
  return 1;
}

}  // namespace delta::tools
