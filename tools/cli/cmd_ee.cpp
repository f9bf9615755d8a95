// delta ee X Y Z [--world] [--velocity] [--yaw RAD] [--timeout S]: an end-effector target for the
// IK/teleop component (delta/ee_target), answered on delta/ik/status (accepted, or refused with
// the reason). Contact-plane frame by default on the ground (x forward, z up, origin at the
// contact when manipulation began, y = 0); --world for world coordinates (in flight the only
// frame). --velocity: X Y Z is a velocity in m/s, held for the component's velocity timeout.
#include <chrono>
#include <cstdio>
#include <thread>

#include <unistd.h>

#include "cli_args.hpp"
#include "commands.hpp"
#include "delta/runtime/error.hpp"
#include "delta/runtime/logging.hpp"
#include "delta/runtime/topic.hpp"
#include "request_answer.hpp"
#include "usage.hpp"

namespace delta::tools {

int CmdEe(int argc, char** argv) {
  auto flags = kDdsFlags;
  flags.insert(flags.end(), {"--yaw", "--timeout"});
  Args a(argc, argv, 2, flags, {"--world", "--velocity"});
  runtime::ConfigureLogging(a.Get("--log-level", "warn"));
  if (a.positional().size() != 3) throw runtime::ConfigError(Usage("ee"));
  msg::EndEffectorTarget t{};
  for (int i = 0; i < 3; ++i) {
    const std::string& v = a.positional()[static_cast<size_t>(i)];
    char* end = nullptr;
    const double d = std::strtod(v.c_str(), &end);
    if (v.empty() || *end != '\0') throw runtime::ConfigError("delta ee: '" + v + "' is not a number");
    (a.Has("--velocity") ? t.v_mps : t.p_m)[i] = d;
  }
  t.target_id = static_cast<uint32_t>(getpid());
  t.kind = a.Has("--velocity") ? delta_msg_EE_VELOCITY : delta_msg_EE_POSITION;
  t.frame = a.Has("--world") ? delta_msg_EE_FRAME_WORLD : delta_msg_EE_FRAME_CONTACT;
  t.yaw_valid = a.Has("--yaw");
  t.yaw_rad = a.GetDouble("--yaw", 0.0);
  runtime::Participant p(DdsFromArgs(a), {"delta-cli", ""});
  runtime::Writer<msg::EndEffectorTarget> w(p, msg::topic::kEndEffectorTarget, msg::QosClass::kRequest);
  runtime::Reader<msg::IkStatus> status(p, msg::topic::kIkStatus, msg::QosClass::kLatched);
  const double timeout = a.GetDouble("--timeout", 3.0);
  const Deadline deadline(timeout);
  if (!WaitMatched(w, deadline)) {
    std::fprintf(stderr, "delta ee: no IK/teleop component on domain %d\n", p.config().domain_id);
    return 1;
  }
  AwaitDiscovered(status, deadline);
  w.Write(t);
  const auto s = AwaitAnswer(status, deadline, [&](const msg::IkStatus& m) { return m.target_id == t.target_id; });
  if (!s) {
    std::fprintf(stderr, "delta ee: no answer within %.1f s\n", timeout);
    return 1;
  }
  if (!s->target_accepted) {
    std::fprintf(stderr, "delta ee: refused: %s\n", s->reason);
    return 1;
  }
  std::printf("accepted: %s\n", s->reason);
  return 0;
}

}  // namespace delta::tools
