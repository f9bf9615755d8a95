#pragma once
// What `delta launch` does before it stops an onboard stack whose supervisor may be armed (a
// required process lost, SIGINT/SIGTERM, --duration reached): the robot is brought down through
// the supervisor and the bridge, never abandoned in the air by stopping the processes under it.
//   flying (TAKEOFF, HOVER)            -> LAND; not down within land_timeout_s -> FORCE_LAND
//   armed on the ground (START, ARM_ON) -> HALT (the frames carry the robot, as the ground failsafes)
//   LAND, STOP, FORCE_LANDING           -> wait for the supervisor's own ending
// Done when the supervisor is in ARM_OFF and the bridge reports the board's ARM_OFF acknowledged,
// or when the bound runs out (reported as not confirmed safe). Without a live supervisor nobody
// can disarm the board: the bridge's stale-command FORCE_LANDING and the board's failsafe act,
// and the stop waits no_supervisor_wait_s with the bridge up for the descent. With the board's
// link down for 3 s nothing can be commanded and the stop goes on.
#include <optional>
#include <string>

#include "delta/msg/messages.hpp"
#include "delta/runtime/logging.hpp"
#include "delta/runtime/participant.hpp"
#include "delta/runtime/topic.hpp"

namespace delta::tools {

struct SafeStopOptions {
  double land_timeout_s = 40.0;        // LAND: 0.8 m at 0.3 m/s plus the supervisor's own 8 s, twice over
  double force_land_timeout_s = 15.0;  // then FORCE_LAND: the board's ramp to its floor takes ~4 s
  double no_supervisor_wait_s = 8.0;
};

class SafeStop {
 public:
  SafeStop(runtime::Participant& p, SafeStopOptions o = {});
  // Reads the latest mode state and board status (call often; the readers are latched).
  void Poll();
  // True when stopping now could leave the board armed (the supervisor is not in ARM_OFF with
  // the board confirmed disarmed).
  bool NeedsSafeStop() const;
  // Starts the sequence at `now_s` (monotonic seconds); `supervisor_alive` from its heartbeats.
  void Begin(double now_s, bool supervisor_alive, const std::shared_ptr<spdlog::logger>& log);
  // Advances; true once the stack may be stopped (safe, or the bound ran out: see safe()).
  bool Step(double now_s, bool supervisor_alive);
  bool safe() const { return safe_; }
  const std::string& outcome() const { return outcome_; }

 private:
  void Request(delta_msg_ModeCommandKind k);
  SafeStopOptions o_;
  runtime::Reader<msg::ModeState> mode_in_;
  runtime::Reader<msg::BoardStatus> status_in_;
  runtime::Writer<msg::ModeCommand> request_out_;
  std::optional<msg::ModeState> mode_;
  std::optional<msg::BoardStatus> status_;
  std::shared_ptr<spdlog::logger> log_;
  enum class Phase { kIdle, kLanding, kForceLanding, kNoSupervisor, kDone } phase_ = Phase::kIdle;
  double phase_since_s_ = 0.0;
  double link_down_since_s_ = -1.0;
  static constexpr double kLinkDownGiveUpS = 3.0;
  bool safe_ = false;
  std::string outcome_;
  uint32_t request_id_ = 0x4c000000;  // distinct from the CLI's ids in the supervisor's log
};

}  // namespace delta::tools
