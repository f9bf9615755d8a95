#include "safe_stop.hpp"

#include <cstdio>

namespace delta::tools {

namespace {

bool Flying(delta_msg_FlightState s) { return s == delta_msg_FS_TAKEOFF || s == delta_msg_FS_HOVER; }

}  // namespace

SafeStop::SafeStop(runtime::Participant& p, SafeStopOptions o)
    : o_(o),
      mode_in_(p, msg::topic::kModeState, msg::QosClass::kLatched),
      status_in_(p, msg::topic::kBoardStatus, msg::QosClass::kLatched),
      request_out_(p, msg::topic::kModeCommand, msg::QosClass::kRequest) {}

void SafeStop::Poll() {
  msg::ModeState m{};
  if (mode_in_.TakeLatest(m)) mode_ = m;
  msg::BoardStatus s{};
  if (status_in_.TakeLatest(s)) status_ = s;
}

bool SafeStop::NeedsSafeStop() const {
  if (!mode_) return false;  // no supervisor ever ran: nothing was armed through this stack
  // Without a bridge (no status ever) the supervisor's ARM_OFF is all there is to know.
  return !(mode_->flight_state == delta_msg_FS_ARM_OFF && (mode_->board_arm == delta_msg_BOARD_DISARMED || !status_));
}

void SafeStop::Request(delta_msg_ModeCommandKind k) {
  msg::ModeCommand c{};
  c.request_id = ++request_id_;
  c.kind = k;
  std::snprintf(c.source, sizeof c.source, "launch (safe stop)");
  request_out_.Write(c);
  if (log_)
    log_->warn("safe stop: {} requested (supervisor in {}, board {})", msg::EnumName(k),
               msg::EnumName(mode_->flight_state), msg::EnumName(mode_->board_arm));
}

void SafeStop::Begin(double now_s, bool supervisor_alive, const std::shared_ptr<spdlog::logger>& log) {
  log_ = log;
  Poll();
  phase_since_s_ = now_s;
  if (!supervisor_alive) {
    phase_ = Phase::kNoSupervisor;
    if (log_)
      log_->error(
          "safe stop: the supervisor is not running; nobody can disarm the board: the bridge's FORCE_LANDING and the "
          "board's failsafe act, waiting {:.0f} s with the bridge up",
          o_.no_supervisor_wait_s);
    return;
  }
  phase_ = Phase::kLanding;
  const auto fs = mode_->flight_state;
  if (Flying(fs))
    Request(delta_msg_CMD_LAND);
  else if (fs == delta_msg_FS_ARM_ON || fs == delta_msg_FS_START)
    Request(delta_msg_CMD_HALT);
  else if (log_)
    log_->warn("safe stop: waiting for the supervisor ({}, board {}) to end disarmed", msg::EnumName(fs),
               msg::EnumName(mode_->board_arm));
}

bool SafeStop::Step(double now_s, bool supervisor_alive) {
  Poll();
  const double in_phase = now_s - phase_since_s_;
  auto finish = [&](bool safe, std::string why) {
    phase_ = Phase::kDone;
    safe_ = safe;
    outcome_ = std::move(why);
    return true;
  };
  if (phase_ == Phase::kDone) return true;
  if (!NeedsSafeStop()) return finish(true, "supervisor in ARM_OFF, board disarmed (acknowledged)");
  // No link to the board (it, or the simulator behind it, is gone): nothing can be commanded.
  if (status_ && !status_->link_up) {
    if (link_down_since_s_ < 0) link_down_since_s_ = now_s;
    if (now_s - link_down_since_s_ > kLinkDownGiveUpS)
      return finish(false, "board link down: the board is left to its own failsafe");
  } else {
    link_down_since_s_ = -1;
  }
  const auto fs = mode_->flight_state;
  char b[200];
  switch (phase_) {
    case Phase::kIdle:
    case Phase::kDone:
      return true;
    case Phase::kNoSupervisor:
      if (supervisor_alive) {
        Begin(now_s, true, log_);  // restarted by its policy meanwhile
        return false;
      }
      if (in_phase < o_.no_supervisor_wait_s) return false;
      return finish(false,
                    "supervisor not running: the board was left to the bridge's FORCE_LANDING and its own failsafe");
    case Phase::kLanding:
      if (!supervisor_alive) {
        phase_ = Phase::kNoSupervisor;
        phase_since_s_ = now_s;
        return false;
      }
      if (in_phase < o_.land_timeout_s) return false;
      if (Flying(fs) || fs == delta_msg_FS_LAND) {
        Request(delta_msg_CMD_FORCE_LAND);
        phase_ = Phase::kForceLanding;
        phase_since_s_ = now_s;
        return false;
      }
      std::snprintf(b, sizeof b, "not confirmed safe after %.0f s: supervisor in %s, board %s", in_phase,
                    std::string(msg::EnumName(fs)).c_str(), std::string(msg::EnumName(mode_->board_arm)).c_str());
      return finish(false, b);
    case Phase::kForceLanding:
      if (in_phase < o_.force_land_timeout_s) return false;
      std::snprintf(b, sizeof b, "not confirmed safe %.0f s after FORCE_LAND: supervisor in %s, board %s", in_phase,
                    std::string(msg::EnumName(fs)).c_str(), std::string(msg::EnumName(mode_->board_arm)).c_str());
      return finish(false, b);
  }
  return true;
}

}  // namespace delta::tools
