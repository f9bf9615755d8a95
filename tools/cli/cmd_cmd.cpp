// delta cmd arm|disarm|takeoff|land|force-land|halt|goto X Y Z [YAW]|joints Q1 Q2 [...]|joints SHAPE|stand|roll
// PITCH_RATE [YAW_RATE]|down|fly|grasp WIDTH [MASS]|grasp joints Q1 Q2 [...] [MASS]|release|magnet on [MASS]|off
// [handover]: a request to the mode supervisor, answered through the latched mode state (accepted, or refused with the
// reason).
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <utility>
#include <vector>

#include <unistd.h>

#include "cli_args.hpp"
#include "commands.hpp"
#include "delta/model/robot_description.hpp"
#include "delta/runtime/error.hpp"
#include "delta/runtime/logging.hpp"
#include "delta/runtime/topic.hpp"
#include "request_answer.hpp"
#include "scenario/mode_request.hpp"
#include "usage.hpp"

namespace delta::tools {

namespace {

// `joints NAME`: a shape of the robot description (robot.named_shapes_rad).
std::vector<double> NamedShape(const Args& a, const std::string& name) {
  const auto desc = model::LoadRobotDescription(a.Get("--robot", SourceDir() + "/config/robot_delta.yaml"));
  const Eigen::VectorXd* q = desc.NamedShape(name);
  if (!q) {
    std::string names;
    for (const auto& s : desc.named_shapes_rad) names += (names.empty() ? "" : ", ") + s.first;
    throw runtime::ConfigError("delta cmd joints: no shape '" + name + "' in " + desc.source +
                               " (named shapes: " + names + ")");
  }
  return std::vector<double>(q->data(), q->data() + q->size());
}

// magnet on [MASS] | off [handover] (commands.idl, MAGNET_HANDOVER).
std::vector<double> MagnetValues(const Args& a, const std::string& usage) {
  const auto& pos = a.positional();
  const std::string what = pos.size() >= 2 ? pos[1] : "";
  const std::string extra = pos.size() == 3 ? pos[2] : "";
  if (pos.size() > 3 || (what != "on" && what != "off") || (what == "off" && !extra.empty() && extra != "handover"))
    throw runtime::ConfigError("delta cmd magnet: on, off or off handover expected; " + usage);
  if (what == "off")
    return extra.empty() ? std::vector<double>{0.0} : std::vector<double>{0.0, delta_msg_MAGNET_HANDOVER};
  if (extra.empty()) return {1.0};
  char* end = nullptr;
  const double mass = std::strtod(extra.c_str(), &end);
  if (*end != '\0') throw runtime::ConfigError("delta cmd magnet on: the tool's mass '" + extra + "' is not a number");
  return {1.0, mass};
}

// Numbers after the verb; how many a verb needs is the supervisor's to check (it knows the robot).
std::vector<double> ValuesOf(const Args& a, const std::string& verb, delta_msg_ModeCommandKind kind,
                             const std::string& usage) {
  const auto& pos = a.positional();
  std::vector<double> values;
  // grasp WIDTH [MASS] | grasp joints Q1 .. [MASS]: the form first (commands.idl, GRASP_BY_*).
  const bool grasp_by_joints = kind == delta_msg_CMD_GRASP && pos.size() >= 2 && pos[1] == "joints";
  if (kind == delta_msg_CMD_GRASP)
    values.push_back(grasp_by_joints ? delta_msg_GRASP_BY_JOINTS : delta_msg_GRASP_BY_WIDTH);
  if (kind == delta_msg_CMD_JOINTS && pos.size() == 2 && !pos[1].empty() &&
      std::isalpha(static_cast<unsigned char>(pos[1][0])) != 0) {
    values = NamedShape(a, pos[1]);
  } else {
    for (size_t i = grasp_by_joints ? 2 : 1; i < pos.size(); ++i) {
      const std::string& v = pos[i];
      char* end = nullptr;
      const double d = std::strtod(v.c_str(), &end);
      if (v.empty() || *end != '\0')
        throw runtime::ConfigError("delta cmd " + verb + ": argument " + std::to_string(i) + " '" + v +
                                   "' is not a number");
      values.push_back(d);
    }
  }
  if (values.size() > std::size(msg::ModeCommand{}.args))
    throw runtime::ConfigError("delta cmd " + verb + ": at most 8 values");
  const bool takes_values = kind == delta_msg_CMD_GOTO || kind == delta_msg_CMD_JOINTS || kind == delta_msg_CMD_ROLL ||
                            kind == delta_msg_CMD_GRASP;
  if (takes_values == (values.size() <= (kind == delta_msg_CMD_GRASP ? 1u : 0u)))
    throw runtime::ConfigError(std::string("delta cmd ") + verb +
                               (takes_values ? ": values missing; " : ": takes no values; ") + usage);
  return values;
}

// Sends the request and waits for the supervisor's answer in its latched mode state.
int SendAndAwait(const Args& a, const std::string& verb, delta_msg_ModeCommandKind kind,
                 const std::vector<double>& values) {
  runtime::Participant p(DdsFromArgs(a), {"delta-cli", ""});
  runtime::Writer<msg::ModeCommand> w(p, msg::topic::kModeCommand, msg::QosClass::kRequest);
  runtime::Reader<msg::ModeState> state(p, msg::topic::kModeState, msg::QosClass::kLatched);
  const double timeout = a.GetDouble("--timeout", 3.0);
  const Deadline deadline(timeout);
  if (!WaitMatched(w, deadline)) {
    std::fprintf(stderr, "delta cmd: no mode supervisor on domain %d\n", p.config().domain_id);
    return 1;
  }
  AwaitDiscovered(state, deadline);
  const msg::ModeCommand c =
      MakeModeCommand(kind, values, "cli", static_cast<uint32_t>(getpid()) * 100u + static_cast<uint32_t>(kind));
  w.Write(c);
  const auto s =
      AwaitAnswer(state, deadline, [&](const msg::ModeState& m) { return m.last_request_id == c.request_id; });
  if (!s) {
    std::fprintf(stderr, "delta cmd %s: no answer within %.1f s\n", verb.c_str(), timeout);
    return 1;
  }
  if (!s->last_request_accepted) {
    std::fprintf(stderr, "delta cmd %s: refused: %s\n", verb.c_str(), s->last_request_error);
    return 1;
  }
  std::printf("%s accepted; flight state %s, ground mode %s (%s)\n", verb.c_str(),
              std::string(msg::EnumName(s->flight_state)).c_str(), std::string(msg::EnumName(s->ground_mode)).c_str(),
              s->last_transition_reason);
  return 0;
}

}  // namespace

int CmdCmd(int argc, char** argv) {
  auto flags = kDdsFlags;
  flags.insert(flags.end(), {"--timeout", "--robot"});
  Args a(argc, argv, 2, flags, {});
  runtime::ConfigureLogging(a.Get("--log-level", "warn"));
  const std::string usage = Usage("cmd");
  if (a.positional().empty()) throw runtime::ConfigError(usage);
  const std::string verb = a.positional()[0];
  const delta_msg_ModeCommandKind kind = ModeCommandKindOf(verb);
  return SendAndAwait(a, verb, kind,
                      kind == delta_msg_CMD_MAGNET ? MagnetValues(a, usage) : ValuesOf(a, verb, kind, usage));
}

}  // namespace delta::tools
