#include "scenario/pad_player.hpp"

#include <cstdio>

#include "scenario/mode_request.hpp"
#include "tool_paths.hpp"

namespace delta::tools {

namespace {

constexpr double kClientPeriodS = 0.02;  // the client's 50 Hz

}  // namespace

std::string DescribeRequests(const std::vector<PadRequestLog>& log, int* refused) {
  std::string out;
  *refused = 0;
  for (const auto& r : log) {
    char b[64];
    std::snprintf(b, sizeof b, "%s@%.1fs ", r.name.c_str(), r.t_s);
    out += (out.empty() ? "" : "; ") + std::string(b) +
           (!r.answered  ? "unanswered"
            : r.accepted ? "accepted"
                         : "refused: " + r.error);
    *refused += r.answered && r.accepted ? 0 : 1;
  }
  return out;
}

PadPlayer::PadPlayer(ScenarioSession& s, const std::string& stream)
    : s_(s),
      pad_(teleop::LoadJsRecording(stream), teleop::LoadPadLayouts(SourceDir() + "/config/joystick")),
      t0_(s.Since()) {}

void PadPlayer::Tick(double t) {
  const teleop::TeleopFrame f = pad_.Tick(t - t0_);
  if (t - last_sent_ >= kClientPeriodS - 1e-6) {
    s_.SendTeleop(MakeTeleopCommand(f, pad_.buttons(), 0));
    last_sent_ = t;
    for (teleop::PadRequest r : f.requests) {
      const std::string name = teleop::RequestName(r);
      log_.push_back({s_.SendRequest(ModeCommandKindOf(name), {}, "teleop"), name, t - t0_});
    }
  }
  const auto& md = s_.mode();
  armed_ = armed_ || md.flight_state == delta_msg_FS_ARM_ON;
  dropped_ = dropped_ || (armed_ && md.flight_state != delta_msg_FS_ARM_ON);
  if (dropped_ && drop_reason_.empty()) drop_reason_ = md.last_transition_reason;
  for (auto& r : log_) {
    if (r.answered || md.last_request_id != r.id) continue;
    r.answered = true;
    r.accepted = md.last_request_accepted;
    r.error = md.last_request_error;
  }
}

std::string PadPlayer::Problem(bool ik_took_over, std::string* requests, int* refused) const {
  *requests = DescribeRequests(log_, refused);
  if (dropped_) return "left ARM_ON: " + drop_reason_;
  if (*refused > 0) return "a request of the stream was refused or unanswered: " + *requests;
  if (!ik_took_over) return "the IK never took over (" + std::string(s_.ik_status().reason) + ")";
  return "";
}

}  // namespace delta::tools
